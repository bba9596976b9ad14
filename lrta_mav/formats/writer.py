"""Writing a mission (items + home) as QGC WPL 110 or a QGroundControl ``.plan``.

Both formats always carry the home separately from the mission items (WPL: the home row at
row 0, for every vehicle; ``.plan``: ``plannedHomePosition``), so that
:func:`lrta_mav.formats.reader.read_mission_file` gives back exactly the items written: a file
lrta-mav writes round-trips to the same mission on ArduPilot, PX4 and generic vehicles.
"""

from __future__ import annotations

import os

from lrta_mav.autopilots import GENERIC, Profile, by_name
from lrta_mav.formats.plan import plan_text
from lrta_mav.formats.reader import MissionFile, suffix_hint
from lrta_mav.formats.wpl import format_wpl
from lrta_mav.fsutil import write_atomic


def mission_text(mission: MissionFile, fmt: str, *, profile: Profile | None = None,
                 cruise_speed_m_s: float = 15.0) -> str:
    """Text of ``mission`` as ``waypoints`` or ``plan`` (``firmwareType`` from ``profile``)."""
    if fmt == "plan":
        prof = profile or (by_name(mission.autopilot) if mission.autopilot else GENERIC)
        home = mission.home if mission.home is not None else (0.0, 0.0, 0.0)
        return plan_text(mission.items, home, profile=prof, cruise_speed_m_s=cruise_speed_m_s)
    return format_wpl(mission.rows())


def write_mission_file(path: str | os.PathLike[str], mission: MissionFile, *, profile: Profile | None = None) -> str:
    """Write ``mission`` atomically in the format ``path``'s name asks for (``.plan`` or WPL); returns
    the format written."""
    fmt = suffix_hint(path)
    write_atomic(path, mission_text(mission, fmt, profile=profile))
    return fmt


__all__ = ["mission_text", "write_mission_file"]
