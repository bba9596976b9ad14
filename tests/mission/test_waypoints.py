"""Loiter-free turn spacing: merged straight legs, arc waypoints on the arc, acceptance radii."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.planner.scenario import Footprint, Pose, Scenario
from lrta_mav.planner.tree import replay_moves
from lrta_mav.waypoints import acceptance_radii_m, build_waypoints, spacing_rule

R = 180.0


def _poses(moves: str, step: float = 0.2) -> np.ndarray:
    sc = Scenario(targets=((5.0, 5.0),), start=Pose(0.0, 0.0, 0.3), step=step, footprint=Footprint(1.2, 0.5))
    p = replay_moves(sc, moves).poses.copy()
    p[:, :2] *= R
    return p


def _build(moves: str, spacing_deg: float = 15.0, first: tuple[int | None, ...] = (None,),
           step: float = 0.2):  # type: ignore[no-untyped-def]
    return build_waypoints(_poses(moves, step), moves, R, math.radians(spacing_deg), first, lead_in_m=200.0,
                           exit_m=50.0, l1_m=80.0, acceptance_cap_m=90.0)


def test_straight_runs_merge_into_one_leg() -> None:
    wps = _build("SSSSSSSS")
    assert [w.role for w in wps] == ["lead_in", "start", "leg_end", "exit"]
    assert wps[2].depth == 8


def test_arc_waypoints_on_the_arc_at_the_spacing() -> None:
    moves = "S" + "R" * 10 + "SS"
    wps = _build(moves)
    poses = _poses(moves)
    x, y, psi = poses[1]
    cx, cy = x + R * math.cos(psi), y - R * math.sin(psi)  # right-turn centre
    arc = [w for w in wps if w.depth is not None and 1 < w.depth <= 11]
    total = 10 * 0.2
    assert len(arc) == math.ceil(total / math.radians(15.0))  # 8 chords, the last at the arc's end
    for w in arc:
        assert math.hypot(w.x_m - cx, w.y_m - cy) == pytest.approx(R, abs=1e-6)
    pts = [(poses[1, 0], poses[1, 1])] + [(w.x_m, w.y_m) for w in arc]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        chord_angle = 2 * math.asin(math.dist(a, b) / (2 * R))
        assert chord_angle <= math.radians(15.0) + 1e-9
    assert arc[-1].x_m == poses[11, 0] and arc[-1].y_m == poses[11, 1]


def test_left_arc_centre_on_the_left() -> None:
    moves = "LLLLLL"
    wps = _build(moves)
    poses = _poses(moves)
    x, y, psi = poses[0]
    cx, cy = x - R * math.cos(psi), y + R * math.sin(psi)
    for w in wps:
        if w.role == "arc":
            assert math.hypot(w.x_m - cx, w.y_m - cy) == pytest.approx(R, abs=1e-6)


def test_sagitta_limited_spacing() -> None:
    rule = spacing_rule(R, 0.5, 15.0)
    assert rule.spacing_rad < math.radians(15.0)
    assert rule.sagitta_m == pytest.approx(0.5)
    assert spacing_rule(R, 50.0, 15.0).spacing_deg == pytest.approx(15.0)


def test_sensing_nodes_are_waypoints() -> None:
    moves = "R" * 12
    wps = _build(moves, first=(5,))
    sense = [w for w in wps if w.role == "sense"]
    assert len(sense) == 1 and sense[0].depth == 5 and sense[0].sees == (0,)


def test_acceptance_radii_never_swallow_the_next_waypoint() -> None:
    moves = "SS" + "R" * 14 + "SS" + "L" * 8 + "SSS"
    wps = _build(moves, spacing_deg=15.0)
    xy = [(w.x_m, w.y_m) for w in wps]
    for i, w in enumerate(wps):
        assert w.acceptance_radius_m >= 1.0 and float(w.acceptance_radius_m).is_integer()
        assert w.acceptance_radius_m <= 80.0  # min(cap 90, L1 80)
        legs = [math.dist(xy[i], xy[j]) for j in (i - 1, i + 1) if 0 <= j < len(xy)]
        assert w.acceptance_radius_m <= max(1.0, round(0.5 * min(legs)))
    # ArduPlane's own anticipation min(WP_RADIUS, L1) * turn / 90 for a 15-deg arc waypoint
    arc = [w for w in wps if w.role == "arc"]
    assert arc and all(w.acceptance_radius_m == round(80.0 * w.turn_deg / 90.0) for w in arc)


def test_large_turns_capped_by_leg_length() -> None:
    xy = [(0.0, 0.0), (0.0, 100.0), (30.0, 100.0), (30.0, 0.0)]
    acc = acceptance_radii_m(xy, 80.0, 90.0)
    assert acc == [1.0, 15.0, 15.0, 1.0]


@pytest.mark.parametrize("moves", ["SSRRRRSSLL", "LLLLSSSS", "RRRRRRRR"])
def test_in_wind_the_lead_in_and_exit_run_on_the_ground_course(moves: str) -> None:
    # 10 m/s from the north against 22 m/s airspeed: the aircraft crabs by up to about 27 deg, so the
    # ground course at the path's ends is not the air heading of its end nodes
    from lrta_mav.waypoints import ground_track_at

    sc = Scenario(targets=((5.0, 5.0),), start=Pose(0.0, 0.0, 1.2), step=0.2, footprint=Footprint(1.2, 0.5),
                  wind=(0.0, -10.0 / 22.0))
    poses = replay_moves(sc, moves).poses.copy()
    poses[:, :2] *= R
    at = ground_track_at(sc, moves, R)
    wps = build_waypoints(poses, moves, R, math.radians(15.0), (None,), lead_in_m=200.0, exit_m=50.0, l1_m=80.0,
                          acceptance_cap_m=90.0, track_at=at)
    lead, start, *_, last, exit_w = wps
    assert (lead.role, start.role, exit_w.role) == ("lead_in", "start", "exit")

    def bearing(a: tuple[float, float], b: tuple[float, float]) -> float:
        return math.atan2(b[0] - a[0], b[1] - a[1])

    k = len(moves)
    course_start = bearing(at(0.0), at(1e-3))
    course_end = bearing(at(k - 1e-3), at(float(k)))
    assert abs(math.remainder(course_start - poses[0, 2], math.tau)) > math.radians(5.0)  # it crabs
    assert abs(math.remainder(course_end - poses[-1, 2], math.tau)) > math.radians(5.0)
    got_start = bearing((lead.x_m, lead.y_m), (start.x_m, start.y_m))
    got_end = bearing((last.x_m, last.y_m), (exit_w.x_m, exit_w.y_m))
    assert (last.x_m, last.y_m) == (poses[-1, 0], poses[-1, 1])
    assert abs(math.remainder(got_start - course_start, math.tau)) < math.radians(1.0)
    assert abs(math.remainder(got_end - course_end, math.tau)) < math.radians(1.0)
    assert math.dist((lead.x_m, lead.y_m), (start.x_m, start.y_m)) == pytest.approx(200.0)
    assert math.dist((last.x_m, last.y_m), (exit_w.x_m, exit_w.y_m)) == pytest.approx(50.0)
