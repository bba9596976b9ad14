"""Loiter items and RTL: circle radius, number of turns, time, and the end of the flight."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.geo import LocalFrame
from lrta_mav.guidance import Guidance
from lrta_mav.items import MAV_CMD_NAV_LOITER_UNLIM, MAV_CMD_NAV_WAYPOINT, MissionItem
from lrta_mav.sim.autopilot import MAV_CMD_NAV_LOITER_TIME, MAV_CMD_NAV_LOITER_TURNS
from lrta_mav.sim.config import SimConfig
from lrta_mav.sim.run import simulate
from tests.sim.helpers import HOME, square_mission


def _at(e: float, n: float, seq: int, command: int, **kw: float) -> MissionItem:
    lat, lon = LocalFrame(HOME[0], HOME[1]).to_geodetic(e, n)
    return MissionItem(seq, command, lat_deg=float(lat), lon_deg=float(lon), alt_m=100.0, **kw)


def _with(extra: list[MissionItem]) -> list[MissionItem]:
    base = square_mission()[:3]  # home, takeoff, first waypoint (0, 400)
    items = base + extra + [square_mission()[-1]]
    return [it.with_seq(i) for i, it in enumerate(items)]


def test_loiter_turns_circles_the_point_at_its_radius_then_continues() -> None:
    items = _with([_at(0.0, 1200.0, 0, MAV_CMD_NAV_LOITER_TURNS, param1=2.0, param3=150.0),
                   _at(500.0, 1200.0, 0, MAV_CMD_NAV_WAYPOINT)])
    # coordinated turns (the sideslip controller on), as in the SITL loiters this is checked against
    cfg = SimConfig().with_guidance(Guidance(yaw2srv_damp=0.5, yaw2srv_int=1.0, yaw2srv_slip=2.0))
    log = simulate(items, cfg)
    t = dict((s, tt) for tt, s in log.reached())
    assert list(t) == [1, 2, 3, 4]  # RTL (seq 5) never completes
    # samples well inside the loiter (after the first half turn): on the circle, clockwise, at
    # ArduPlane's radius x EAS2TAS^2 (AP_L1_Control::loiter_radius): the SITL plane flew its
    # 100 / 150 m loiters at 106.6 / 160.2 m (docs/FLIGHT_MODEL.md)
    v = cfg.aircraft.airspeed_m_s
    lap = 2 * math.pi * 150.0 / v
    sel = [s for s in log.samples if t[2] + 60.0 < s.t_s < t[3] - 5.0]
    d = np.array([math.hypot(s.north_m - 1200.0, s.east_m) for s in sel])
    assert np.median(d) == pytest.approx(160.2, rel=0.01)
    assert t[3] - t[2] > 1.8 * lap  # two turns, counted from reaching the circle
    assert t[3] - t[2] < 3.0 * lap


def test_loiter_time_and_unlimited_loiter_end() -> None:
    items = _with([_at(0.0, 1200.0, 0, MAV_CMD_NAV_LOITER_TIME, param1=60.0)])
    log = simulate(items)
    t = dict((s, tt) for tt, s in log.reached())
    assert 60.0 < t[3] - t[2] < 60.0 + 40.0  # includes flying to the circle
    unlim = simulate(_with([_at(0.0, 1200.0, 0, MAV_CMD_NAV_LOITER_UNLIM)]))
    assert unlim.end_reason == "loiter"
    assert [s for _t, s in unlim.reached()] == [1, 2]
