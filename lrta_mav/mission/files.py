"""Any mission file a command takes: QGC WPL / ``.plan`` (read as they are) or a mission YAML (planned).

The format is detected from the file's content by :mod:`lrta_mav.formats.reader`; a mission YAML
is planned here with :func:`lrta_mav.mission.plan_mission_file` and becomes the same
:class:`~lrta_mav.formats.reader.MissionFile` (mission items proper + home) as a ``.waypoints``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from lrta_mav.autopilots import by_name
from lrta_mav.formats.reader import MissionFile, parse_mission_text, read_mission_text
from lrta_mav.items import renumber
from lrta_mav.mission.pipeline import PlannedMission, plan_mission_file


@dataclass(frozen=True)
class LoadedMission:
    """A mission file, read or planned.

    Attributes
    ----------
    mission : MissionFile
        Items (no home row), home, the autopilot it is for when known.
    planned : PlannedMission or None
        The planned mission when the file was a mission YAML.
    """

    mission: MissionFile
    planned: PlannedMission | None = None

    @property
    def kind(self) -> str:
        return self.mission.kind


def mission_of_planned(pm: PlannedMission) -> MissionFile:
    """The :class:`MissionFile` of a planned mission (home row split off for ArduPilot)."""
    prof = by_name(pm.mission.mission.autopilot)
    items = pm.items
    home_row = None
    if prof.home_at_seq0 and items:
        home_row = items[0]
        items = renumber(list(items[1:]))
    return MissionFile(tuple(items), pm.home, "mission", str(pm.mission.source), autopilot=prof.name,
                       notes=("planned from the mission YAML",), home_row=home_row)


def load_any_mission(path: str | os.PathLike[str], *, home_row: bool | None = None, algorithm: str | None = None,
                     time_limit_s: float | None = None) -> LoadedMission:
    """Read a ``.waypoints``/``.plan`` file or plan a mission YAML, by content.

    Raises
    ------
    InputError
        A bad file (file, field and value named), or a file that is not a mission.
    PlanningError
        The YAML's mission cannot be planned.
    """
    kind, text = read_mission_text(path)
    if kind == "mission":
        pm = plan_mission_file(path, algorithm=algorithm, time_limit_s=time_limit_s)
        return LoadedMission(mission_of_planned(pm), pm)
    return LoadedMission(parse_mission_text(text, str(path), home_row=home_row))


__all__ = ["LoadedMission", "load_any_mission", "mission_of_planned"]
