"""Mission files as the flight model takes them: a mission YAML (planned first) or a ``.waypoints``.

The mission layer knows the flight model (it places waypoints against it); the flight model
(:mod:`lrta_mav.sim`) knows nothing of mission files.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from lrta_mav.items import MissionItem
from lrta_mav.mission.schema import Mission
from lrta_mav.mission.turnradius import mission_guidance
from lrta_mav.sim.config import SimConfig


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


def mission_config(mission: Mission, base: SimConfig | None = None) -> SimConfig:
    """The model configuration for a mission file: its autopilot settings
    (:func:`lrta_mav.mission.turnradius.mission_guidance`) and its ``wind`` on top of ``base``;
    a mission planned with track-following waypoints (``planner.turn_radius`` not ``guidance``)
    is launched along its start heading, as its approach assumes."""
    from dataclasses import replace

    from lrta_mav.sim.config import Wind

    base = base or SimConfig()
    cfg = base.with_guidance(mission_guidance(mission, base.guidance))
    if mission.wind.speed_m_s > 0:
        cfg = replace(cfg, wind=Wind(mission.wind.speed_m_s, mission.wind.from_deg))
    if mission.planner.turn_radius != "guidance":
        cfg = replace(cfg, start_heading_deg=mission.start.heading_deg)
    return cfg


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
    from lrta_mav.mission.files import load_any_mission

    loaded = load_any_mission(p)  # the format is read from the content (lrta_mav/formats/reader.py)
    if loaded.planned is not None:
        pm = loaded.planned
        return SimMission(tuple(pm.items), mission_config(pm.mission, base), "mission")
    mf = loaded.mission
    # the flight model takes the QGC WPL layout: a home row first when the file gives a home
    items = mf.rows() if mf.home is not None else mf.items
    return SimMission(tuple(items), base, "waypoints")
