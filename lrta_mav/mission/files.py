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
from lrta_mav.items import MissionItem, renumber
from lrta_mav.mission.flightmodel import mission_config
from lrta_mav.mission.pipeline import PlannedMission, plan_mission_file
from lrta_mav.sim.config import SimConfig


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


@dataclass(frozen=True)
class SimMission:
    """Items to fly and the settings that go with them.

    Attributes
    ----------
    items : tuple of MissionItem
        The autopilot mission.
    config : SimConfig
        Airframe and guidance from the mission file (defaults for a ``.waypoints``).
    kind : str
        ``mission`` (YAML, planned here) or ``waypoints``.
    """

    items: tuple[MissionItem, ...]
    config: SimConfig
    kind: str


def load_sim_mission(path: str | os.PathLike[str], base: SimConfig | None = None) -> SimMission:
    """Read ``path`` and build the items and the configuration to fly them.

    A mission YAML is planned with :func:`lrta_mav.mission.plan_mission_file`; its vehicle
    (airspeed, bank limit), guidance (NAVL1_PERIOD, NAVL1_DAMPING, WP_RADIUS) and wind set the model;
    a tight (track-following) mission is launched along its start heading, as its approach assumes.
    A ``.waypoints`` file keeps ``base`` (ArduPlane's firmware defaults unless given).

    Raises
    ------
    InputError
        Unknown file type or a bad file.
    """
    p = str(path)
    base = base or SimConfig()
    loaded = load_any_mission(p)  # the format is read from the content (lrta_mav/formats/reader.py)
    if loaded.planned is not None:
        pm = loaded.planned
        return SimMission(tuple(pm.items), mission_config(pm.mission, base, pm.guidance), "mission")
    mf = loaded.mission
    # the flight model takes the QGC WPL layout: a home row first when the file gives a home
    items = mf.rows() if mf.home is not None else mf.items
    return SimMission(tuple(items), base, "waypoints")


__all__ = ["LoadedMission", "SimMission", "load_any_mission", "load_sim_mission", "mission_of_planned"]
