"""Mission files as the flight model takes them: a mission YAML (planned first) or a ``.waypoints``."""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path

from lrta_mav.errors import InputError
from lrta_mav.items import MissionItem
from lrta_mav.sim.config import AircraftParams, GuidanceParams, SimConfig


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
    (airspeed, bank limit) and guidance (NAVL1_PERIOD, NAVL1_DAMPING, WP_RADIUS) set the model.
    A ``.waypoints`` file keeps ``base`` (ArduPlane's firmware defaults unless given).

    Raises
    ------
    InputError
        Unknown file type or a bad file.
    """
    p = str(path)
    base = base or SimConfig()
    if not Path(p).is_file():
        raise InputError("no such file", source=p)
    suffix = Path(p).suffix.lower()
    if suffix in (".yaml", ".yml"):
        from lrta_mav.mission import plan_mission_file

        pm = plan_mission_file(p)
        v, g = pm.mission.vehicle, pm.mission.guidance
        ac: AircraftParams = replace(base.aircraft, airspeed_m_s=v.airspeed_m_s)
        if v.bank_limit_deg is not None:
            ac = replace(ac, roll_limit_deg=v.bank_limit_deg)
        gp: GuidanceParams = replace(base.guidance, navl1_period_s=g.navl1_period_s,
                                     navl1_damping=g.navl1_damping, wp_radius_m=g.wp_radius_m)
        return SimMission(tuple(pm.items), replace(base, aircraft=ac, guidance=gp), "mission")
    from lrta_mav.formats.wpl import read_wpl

    try:
        items = read_wpl(p)
    except InputError:
        if suffix in (".waypoints", ".txt", ".wpl"):
            raise
        raise InputError("unknown mission type: expected a mission .yaml or a QGC .waypoints file",
                         source=p, value=suffix) from None
    return SimMission(items, base, "waypoints")
