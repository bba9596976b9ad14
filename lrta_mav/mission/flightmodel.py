"""A mission file's settings as the flight model takes them (:class:`lrta_mav.sim.config.SimConfig`).

The mission layer knows the flight model (it places waypoints against it); the flight model
(:mod:`lrta_mav.sim`) knows nothing of mission files. :func:`lrta_mav.mission.files.load_sim_mission`
reads any mission file to fly.
"""

from __future__ import annotations

import os

from lrta_mav.guidance import Guidance
from lrta_mav.mission.schema import Mission
from lrta_mav.mission.turnradius import mission_guidance
from lrta_mav.sim.config import SimConfig


def mission_config(mission: Mission, base: SimConfig | None = None, guidance: Guidance | None = None) -> SimConfig:
    """The model configuration for a mission file: its autopilot settings
    (:func:`lrta_mav.mission.turnradius.mission_guidance`, or ``guidance``: a planned mission's
    :attr:`~lrta_mav.mission.pipeline.PlannedMission.guidance`) and its ``wind`` on top of ``base``;
    a mission planned with track-following waypoints (``planner.turn_radius`` not ``guidance``)
    is launched along its start heading, as its approach assumes."""
    from dataclasses import replace

    from lrta_mav.sim.config import Wind

    base = base or SimConfig()
    cfg = base.with_guidance(guidance if guidance is not None else mission_guidance(mission, base.guidance))
    if mission.wind.speed_m_s > 0:
        cfg = replace(cfg, wind=Wind(mission.wind.speed_m_s, mission.wind.from_deg))
    if mission.planner.turn_radius != "guidance":
        cfg = replace(cfg, start_heading_deg=mission.start.heading_deg)
    return cfg


def mission_file_config(path: str | os.PathLike[str], base: SimConfig | None = None) -> SimConfig:
    """The model configuration a mission YAML asks for, read with the mission layer's loader and
    not planned (:func:`mission_config`); for a vehicle flown with a file's settings (``lrta-mav
    mock-autopilot --fly``).

    Raises
    ------
    InputError
        The file is not a mission YAML (``vehicle:``, ``guidance:``), or a bad one (naming the field).
    """
    from lrta_mav.errors import InputError
    from lrta_mav.formats.reader import sniff
    from lrta_mav.mission.loader import load_mission

    p = str(path)
    if sniff(p) != "mission":
        raise InputError("flight settings come from a mission YAML (vehicle:, guidance:)", source=p)
    return mission_config(load_mission(p), base)
