"""Track-following waypoints at the tight radius (issue 12 part 1): the flight model's track,
measured independently of the placement's own check, follows the planned path within 0.1 R."""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.errors import InputError, PlanningError
from lrta_mav.guidance import bank_limited_radius_m
from lrta_mav.mission import plan_mission_file
from lrta_mav.mission.flightmodel import mission_config
from lrta_mav.replay.analysis import distance_to_polyline
from lrta_mav.sim.run import simulate

ROOT = Path(__file__).resolve().parents[2]
THREE = ROOT / "missions" / "three_targets.yaml"


@pytest.fixture(scope="module")
def tight():  # type: ignore[no-untyped-def]
    return plan_mission_file(THREE, turn_radius="tight")


def test_tight_radius_is_far_below_the_guidance_floor(tight) -> None:  # type: ignore[no-untyped-def]
    m = tight.mission
    rb = bank_limited_radius_m(m.vehicle.airspeed_m_s, m.vehicle.bank_limit_deg)
    assert tight.turn.track_following
    assert 1.5 * rb <= tight.turn_radius_m <= 2.4 * rb  # 2.3 x here; the guidance rule gives 3.7 x
    assert tight.turn_radius_m < 0.7 * tight.turn.guidance_floor_m


def test_flight_model_track_stays_within_a_tenth_of_the_radius(tight) -> None:  # type: ignore[no-untyped-def]
    cfg = replace(mission_config(tight.mission), start_heading_deg=tight.mission.start.heading_deg)
    log = simulate(tight.items, cfg)
    seq_start = tight.waypoint_seqs[next(i for i, w in enumerate(tight.waypoints) if w.depth == 0.0)]
    seq_end = tight.waypoint_seqs[max(i for i, w in enumerate(tight.waypoints) if w.depth is not None)]
    t = np.array([s.t_s for s in log.samples])
    t0 = next(e.t_s for e in log.events if e.kind == "reached" and e.seq == seq_start)
    t1 = next(e.t_s for e in log.events if e.kind == "reached" and e.seq == seq_end)
    win = [s for s, ts in zip(log.samples, t, strict=True) if t0 <= ts <= t1]
    assert len(win) > 100
    # start-form mission: home is the start, so the model's frame is the plan's frame
    x = np.array([s.east_m for s in win])
    y = np.array([s.north_m for s in win])
    d = distance_to_polyline(x, y, tight.dense_path_m(1.0))
    r = tight.turn_radius_m
    assert float(np.max(d)) < 0.1 * r
    # the start pose is met: the pose's heading is the body heading (the footprint is body-fixed),
    # within 5 deg where the track crosses the start pose's line (as tests/sitl and
    # benchmarks/sitl_flights.py measure it on ATTITUDE.yaw). The course over ground there can be
    # a few degrees further off: the autopilot rolls into the first turn ~0.7 s early.
    x0, y0, psi0 = (float(v) for v in tight.poses_m[0])
    s0 = next(s for s in win if (s.east_m - x0) * math.sin(psi0) + (s.north_m - y0) * math.cos(psi0) >= 0.0)
    assert abs(math.degrees(math.remainder(s0.yaw_rad - psi0, 2 * math.pi))) < 5.0
    # and every target is seen by the model's track with a positive margin
    assert all(c.margin_m > 0 for c in tight.flown_coverage)


def test_a_radius_below_one_and_a_half_bank_radii_is_refused() -> None:
    with pytest.raises(InputError, match="below the airframe floor"):
        plan_mission_file(THREE, turn_radius=30.0)


def test_a_tiny_cross_track_tolerance_is_floored_not_a_hang() -> None:
    """Issue 10: ``cross_track_tolerance_m: 1e-9`` ran past 240 s (millions of arc waypoints)."""
    import time

    from lrta_mav.mission import load_mission, plan_mission
    from lrta_mav.waypoints import MIN_SPACING_DEG, spacing_rule

    rule = spacing_rule(184.8, 1e-9, 15.0)
    assert rule.spacing_deg == pytest.approx(MIN_SPACING_DEG) and "floor" in rule.reason
    m = load_mission(THREE)
    m = replace(m, waypoints=replace(m.waypoints, cross_track_tolerance_m=1e-9))
    t0 = time.process_time()
    pm = plan_mission(m)
    assert time.process_time() - t0 < 60.0
    assert len(pm.waypoints) < 1000


def test_no_placement_flight_nor_planning_attempt_past_the_deadline(monkeypatch: pytest.MonkeyPatch) -> None:
    # camera_survey's first tight attempt (49.6 m) strays; with no time left plan_mission must
    # neither fly the placement again nor plan again at other margins and radii (without these
    # checks it ran 20+ CPU s past a 10 s budget: tests/fuzz/test_fuzz_cli.py, and eight_targets
    # 10.4 s of a 6 s budget: tests/mission/test_ranges.py)
    from lrta_mav.mission import placement

    flights: list[int] = []
    fly = placement.simulate

    def counted(*a, **k):  # type: ignore[no-untyped-def]
        flights.append(1)
        return fly(*a, **k)

    monkeypatch.setattr(placement, "simulate", counted)
    try:
        pm = plan_mission_file(ROOT / "missions" / "camera_survey.yaml", deadline=time.monotonic() + 0.1)
    except PlanningError as exc:
        assert "misses" in str(exc)
    else:
        assert any("time budget" in n for n in pm.notes)
    assert len(flights) == 1
