"""A mission file's settings as the flight model takes them (:class:`lrta_mav.sim.config.SimConfig`).

The mission layer knows the flight model (it places waypoints against it); the flight model
(:mod:`lrta_mav.sim`) knows nothing of mission files. :func:`lrta_mav.mission.files.load_sim_mission`
reads any mission file to fly.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import replace

from lrta_mav.errors import EnvelopeError
from lrta_mav.guidance import Guidance
from lrta_mav.items import MissionItem
from lrta_mav.mission.schema import Mission
from lrta_mav.mission.turnradius import mission_guidance
from lrta_mav.sim.config import DYNAMICS, Dynamics, SimConfig

#: The vehicle models the mission layer's own flights can fly (track placement, the planned
#: mission's margins, cross-track, roll and start heading, the wind-range flights):
#: every model :attr:`lrta_mav.sim.config.AircraftParams.dynamics` can name.
CheckDynamics = Dynamics
CHECK_DYNAMICS: tuple[CheckDynamics, ...] = DYNAMICS
#: The model they fly unless told otherwise (``plan --check-dynamics``): the point mass, a
#: fraction of the port's CPU per flight. The port (``sitl_plane``, what ``lrta-mav simulate``
#: flies by default) predicts ArduPlane SITL's cross-track excess at the tight radius, which the
#: point mass does not (``benchmarks/results/sitl_dynamics.md``); waypoints placed against it kept
#: SITL within 0.1 R in 14 of 15 tight flights (point-mass-placed: 13 and 12) for about 40 times the
#: planning CPU, and widened the three still-air plans (``benchmarks/results/sitl_flights_port_placement.md``).
DEFAULT_CHECK_DYNAMICS: CheckDynamics = "point_mass"
#: How the printed report and the notes name each model.
DYNAMICS_LABELS: dict[str, str] = {"point_mass": "point-mass model", "sitl_plane": "SITL-plane port"}


def mission_config(mission: Mission, base: SimConfig | None = None, guidance: Guidance | None = None,
                   dynamics: CheckDynamics | None = None) -> SimConfig:
    """The model configuration for a mission file: its autopilot settings
    (:func:`lrta_mav.mission.turnradius.mission_guidance`, or ``guidance``: a planned mission's
    :attr:`~lrta_mav.mission.pipeline.PlannedMission.guidance`) and its ``wind`` on top of ``base``;
    a mission planned with track-following waypoints (``planner.turn_radius`` not ``guidance``)
    is launched along its start heading, as its approach assumes. ``dynamics`` replaces the
    vehicle model (default ``base``'s, the point mass)."""
    from lrta_mav.sim.config import Wind

    base = base or SimConfig()
    if dynamics is not None:
        base = replace(base, aircraft=replace(base.aircraft, dynamics=dynamics))
    cfg = base.with_guidance(guidance if guidance is not None else mission_guidance(mission, base.guidance))
    if mission.wind.speed_m_s > 0:
        cfg = replace(cfg, wind=Wind(mission.wind.speed_m_s, mission.wind.from_deg))
    if mission.planner.turn_radius != "guidance":
        cfg = replace(cfg, start_heading_deg=mission.start.heading_deg)
    return cfg


def flyable_config(items: Sequence[MissionItem], config: SimConfig, source: str = "<mission>"
                    ) -> tuple[SimConfig, EnvelopeError | None]:
    """``config``, or, when its vehicle model cannot fly it (the SITL plane port has no trim at the
    airspeed and altitude: :class:`lrta_mav.errors.EnvelopeError`, raised before any flight), the
    same with the point mass, and that error (``None`` when ``config`` flies as it is).

    Only the vehicle is built (the trim solved), nothing is flown: the fallback of ``lrta-mav
    simulate`` (its default model) and of the mission layer's flights (``plan --check-dynamics``).
    """
    from lrta_mav.sim.run import Simulator

    if config.aircraft.dynamics == "point_mass":
        return config, None
    try:
        Simulator(items, config, source=source)
    except EnvelopeError as exc:
        return replace(config, aircraft=replace(config.aircraft, dynamics="point_mass")), exc
    return config, None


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
