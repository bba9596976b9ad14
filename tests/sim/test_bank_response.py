"""The flight model's bank law options (lrta_mav/sim/config.py AircraftParams: the second-order
bank response, its dead time, and the per-side turn-rate factors fitted by benchmarks/sitl_dynamics.py)."""

from __future__ import annotations

import math
from dataclasses import replace

from lrta_mav.geo import LocalFrame
from lrta_mav.guidance import GRAVITY_M_S2
from lrta_mav.items import MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, MissionItem
from lrta_mav.sim.autopilot import Simulator
from lrta_mav.sim.config import AircraftParams, SimConfig
from tests.sim.helpers import HOME

SITL_FIT = {"roll_natural_freq_rad_s": 6.0, "roll_damping": 0.4, "roll_rate_limit_deg_s": 80.0}


def _hard_left(aircraft: AircraftParams, seconds: float = 3.0) -> list[tuple[float, float, float, float]]:
    """Fly 2 km north from a start pointing east: the first navigation update asks for the bank
    limit to the left. Returns (t, roll, yaw rate, airspeed) per 50 Hz step."""
    fr = LocalFrame(HOME[0], HOME[1])
    lat, lon = fr.to_geodetic(0.0, 2000.0)
    items = [MissionItem(0, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, lat_deg=HOME[0], lon_deg=HOME[1],
                         alt_m=HOME[2], current=1),
             MissionItem(1, MAV_CMD_NAV_WAYPOINT, lat_deg=float(lat), lon_deg=float(lon), alt_m=100.0)]
    sim = Simulator(items, SimConfig(aircraft=aircraft, start_heading_deg=90.0))
    out = []
    while sim.t_s < seconds:
        sim.step()
        s = sim.state()
        out.append((s.t_s, s.roll_rad, s.yaw_rate_rad_s, s.airspeed_m_s))
    return out


def test_defaults_keep_the_first_order_bank_law_inside_the_limit() -> None:
    run = _hard_left(AircraftParams())
    assert min(r for _, r, _, _ in run) >= -math.radians(45.0) - 1e-9
    # 60 deg/s from the first step: about 6 deg after 0.1 s
    roll_01 = next(r for t, r, _, _ in run if t >= 0.1 - 1e-9)
    assert math.degrees(roll_01) < -4.0


def test_second_order_law_overshoots_the_bank_limit_as_the_sitl_plane_does() -> None:
    run = _hard_left(AircraftParams(**SITL_FIT))
    peak = -math.degrees(min(r for _, r, _, _ in run))
    assert 46.0 < peak < 55.0  # SITL: 49-50 deg at ROLL_LIMIT_DEG 45
    # the roll rate limit holds
    rates = [abs(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(run, run[1:], strict=False)]
    assert max(rates) <= math.radians(80.0) + 1e-9


def test_dead_time_holds_the_bank_until_it_has_passed() -> None:
    run = _hard_left(AircraftParams(**SITL_FIT, roll_delay_s=0.2))
    before = [r for t, r, _, _ in run if t < 0.2 - 1e-9]
    after = next(r for t, r, _, _ in run if t >= 0.3 - 1e-9)
    assert before and all(r == 0.0 for r in before)
    assert math.degrees(after) < -1.0
    no_delay = _hard_left(AircraftParams(**SITL_FIT))
    assert math.degrees(no_delay[len(before) - 1][1]) < -1.0


def test_turn_rate_factor_applies_to_its_side_only() -> None:
    ac = AircraftParams()
    cfg = SimConfig(aircraft=ac)
    for scale_left, scale_right, expect in ((0.9, 1.0, 0.9), (1.0, 0.8, 1.0)):
        run = _hard_left(replace(ac, turn_rate_scale_left=scale_left, turn_rate_scale_right=scale_right))
        _, roll, yaw_rate, v = run[-1]
        assert roll < -math.radians(30.0)  # a left turn
        coordinated = GRAVITY_M_S2 * math.tan(roll) / v
        assert math.isclose(yaw_rate / coordinated, cfg.turn_efficiency * expect, rel_tol=1e-9)
