"""L1 guidance primitives and closed-loop behaviour of the flight model on simple geometry."""

from __future__ import annotations

import math

import pytest

from lrta_mav.guidance import Guidance
from lrta_mav.sim.l1 import L1Controller, past_finish_line, turn_distance


def test_turn_distance_scales_with_turn_angle_and_caps_at_l1() -> None:
    assert turn_distance(90.0, 85.0, 90.0) == pytest.approx(85.0)   # min(WP_RADIUS, L1)
    assert turn_distance(30.0, 85.0, 180.0) == pytest.approx(30.0)
    assert turn_distance(30.0, 85.0, 15.0) == pytest.approx(5.0)    # 30 * 15 / 90
    assert turn_distance(30.0, 85.0, -45.0) == pytest.approx(15.0)


def test_finish_line_is_perpendicular_through_the_waypoint() -> None:
    a, b = (0.0, 0.0), (100.0, 0.0)
    assert not past_finish_line(a, b, (99.0, 50.0))
    assert past_finish_line(a, b, (100.5, -40.0))


def test_lateral_demand_turns_towards_the_leg() -> None:
    l1 = L1Controller(Guidance(navl1_period_s=15.0))
    # leg due north, aircraft 20 m east of it flying north: must turn left (negative)
    acc = l1.waypoint((0.0, 0.0), (1000.0, 0.0), (100.0, 20.0), (23.0, 0.0), 0.0, 0.1)
    assert acc < 0
    assert l1.crosstrack_m == pytest.approx(-20.0)
    # small offset: a = K V^2 / L1 * sin(asin(e / L1)) = K V^2 e / L1^2
    l1.reset()
    acc = l1.waypoint((0.0, 0.0), (1000.0, 0.0), (100.0, -2.0), (23.0, 0.0), 0.0, 0.0)
    dist = Guidance(navl1_period_s=15.0).l1_distance_m(23.0)
    assert acc == pytest.approx(2.25 * 23.0 ** 2 * 2.0 / dist ** 2, rel=1e-6)


def test_loiter_demand_is_centripetal_on_the_circle() -> None:
    l1 = L1Controller(Guidance())
    # on a clockwise circle of 100 m at the north point flying east
    acc = l1.loiter((0.0, 0.0), 100.0, 1, (100.0, 0.0), (0.0, 23.0), math.pi / 2)
    assert acc == pytest.approx(23.0 ** 2 / 100.0, rel=1e-6)
