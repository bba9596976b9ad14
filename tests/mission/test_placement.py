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
        # a deadline long past: the preparation it took (a table build, slow on a cold or busy
        # machine) moves the deadline on by that much, and must not reopen the budget
        pm = plan_mission_file(ROOT / "missions" / "camera_survey.yaml", deadline=time.monotonic() - 3600.0)
    except PlanningError as exc:
        assert "misses" in str(exc)
    else:
        assert any("time budget" in n for n in pm.notes)
    assert len(flights) == 1


def _scripted_placement(monkeypatch: pytest.MonkeyPatch, offsets: list[float]) -> tuple[int, float]:
    """Run :func:`place_waypoints` on a straight path where the flight model's largest offsets
    are ``offsets`` in turn; return the flights flown and the best offset kept."""
    from lrta_mav.mission import placement as P
    from lrta_mav.sim.config import SimConfig
    from lrta_mav.waypoints import Waypoint

    script = iter(offsets)
    flights: list[int] = []
    st = np.linspace(0.0, 300.0, 31)

    def check(*_a, **_k):  # type: ignore[no-untyped-def]
        m = next(script)
        return P.TrackCheck(m, m, 0.0, 20.0, 0.0, 300.0, st.size, len(flights)), st, np.full(st.size, 1.0)

    monkeypatch.setattr(P, "simulate", lambda *_a, **_k: flights.append(1))
    monkeypatch.setattr(P, "check_track", check)
    monkeypatch.setattr(P, "window_poses", lambda *_a, **_k: np.zeros((0, 3)))
    geom = P.PathGeometry.from_polyline(np.array([[0.0, 0.0], [0.0, 300.0]]))
    wps = [Waypoint(0.0, y, "arc", None) for y in (0.0, 100.0, 200.0, 300.0)]
    res = P.place_waypoints(wps, [0.0, 100.0, 200.0, 300.0], geom, lambda ws: ((), tuple(range(len(ws)))),
                            SimConfig(), start_heading_rad=0.0, l1_m=50.0, acceptance_cap_m=20.0,
                            tolerance_m=1.0, max_iterations=25)
    return len(flights), res.check.max_offset_m


def test_a_placement_that_alternates_between_two_tracks_gives_up(monkeypatch: pytest.MonkeyPatch) -> None:
    # camera_survey's first tight attempt flew all 26 flights alternating between 8.5 and 41.7 m
    # (a moved waypoint made the autopilot loop); most of its planning time was such attempts
    from lrta_mav.mission.placement import STALL_FLIGHTS

    n, best = _scripted_placement(monkeypatch, [16.4, 11.0] + [8.5, 41.7] * 20)
    assert best == 8.5 and n <= 2 * STALL_FLIGHTS < 26


def test_a_slowly_converging_placement_is_not_cut_short(monkeypatch: pytest.MonkeyPatch) -> None:
    # eight_targets in a 10 m/s wind from 90 deg: 68 m down by about 1 m a flight before it converged
    n, best = _scripted_placement(monkeypatch, [68.0 - 3.0 * i for i in range(22)] + [0.5] * 5)
    assert (n, best) == (23, 0.5)


def test_an_attempt_with_a_path_already_placed_reuses_its_placement(monkeypatch: pytest.MonkeyPatch) -> None:
    # a margin retry that finds the same path at the same radius flies the same placement: reused
    from lrta_mav.mission import load_mission, pipeline

    placed: dict = {}  # type: ignore[type-arg]
    first = pipeline.plan_mission(load_mission(THREE), _placed=placed)
    assert len(placed) == 1

    def no_flights(*_a, **_k):  # type: ignore[no-untyped-def]
        raise AssertionError("placed again")

    monkeypatch.setattr(pipeline, "_place_for_track", no_flights)
    again = pipeline.plan_mission(load_mission(THREE), _placed=placed)
    assert again.items == first.items


def test_a_start_heading_off_by_more_than_the_tolerance_is_planned_again(monkeypatch: pytest.MonkeyPatch) -> None:
    # the flight model met SITL's start-heading errors within 0.1 deg (eight_targets +5.6 deg and
    # camera_survey -5.1 deg, 10 m/s from 180 deg): a plan whose model misses 5 deg is not kept
    from lrta_mav.mission import pipeline

    place = pipeline._place_for_track
    calls: list[int] = []

    def first_off_heading(*a, **k):  # type: ignore[no-untyped-def]
        p = place(*a, **k)
        calls.append(1)
        if len(calls) == 1:
            p = replace(p, check=replace(p.check, start_heading_error_deg=6.0))
        return p

    monkeypatch.setattr(pipeline, "_place_for_track", first_off_heading)
    pm = plan_mission_file(THREE)
    assert len(calls) >= 2 and any("start heading +6.0 deg off" in n for n in pm.notes)
    assert pm.placement is not None
    assert abs(pm.placement.check.start_heading_error_deg) <= pipeline.START_HEADING_TOLERANCE_DEG


def test_a_target_seen_with_a_thin_model_margin_is_planned_again(monkeypatch: pytest.MonkeyPatch) -> None:
    # camera_survey at 10 m/s from 90 deg was kept with C5 at +0.3 m in the flight model, and SITL
    # missed it by 5.2 m: a margin below the floor plans again with the footprint shrunk; when
    # the retries cannot reach it, the plan is kept and the notes say so (it is not a failure)
    from lrta_mav.mission import pipeline

    base = plan_mission_file(THREE)
    thinnest = min(c.margin_m for c in base.flown_coverage)
    monkeypatch.setattr(pipeline, "MODEL_MARGIN_FLOOR_M", thinnest + 0.05)
    pm = plan_mission_file(THREE)
    assert any("with less than" in n and "planned again with the footprint shrunk" in n for n in pm.notes)
    assert pm.planning_margin_m > base.planning_margin_m
    if min(c.margin_m for c in pm.flown_coverage) < thinnest + 0.05:
        assert any("the flight model sees" in n for n in pm.notes)


def test_the_margin_ladder_tries_what_a_deficit_jump_skipped() -> None:
    # eight_targets at 10 m/s from 90 deg, R 74 m: T3 missed by 8.4 m at 0 m asked for 9 m, where
    # the track strayed; the path at 6 m (skipped by the jump) was the one followed
    from lrta_mav.mission.pipeline import MARGIN_RETRIES, MARGIN_RETRY_MIN_M, next_margin_m

    step, cap = MARGIN_RETRY_MIN_M, MARGIN_RETRIES * MARGIN_RETRY_MIN_M
    seq, tried, extra, deficit = [], (0.0,), 0.0, 8.4
    while (nxt := next_margin_m(extra, deficit, tried)) is not None:
        seq.append(nxt)
        tried, extra, deficit = (*tried, nxt), nxt, 0.0
    assert seq == [cap] + [cap - k * step for k in range(1, MARGIN_RETRIES)]
    assert len(set(seq)) == len(seq) == MARGIN_RETRIES  # no margin twice, no more attempts than before
    # small deficits climb one step at a time, as before
    seq, tried, extra = [], (0.0,), 0.0
    while (nxt := next_margin_m(extra, 0.5, tried)) is not None:
        seq.append(nxt)
        tried, extra = (*tried, nxt), nxt
    assert seq == [k * step for k in range(1, MARGIN_RETRIES + 1)]
    # a deficit jump from a step already above zero, then what is left
    assert next_margin_m(3.0, 4.5, (0.0, 3.0)) == pytest.approx(min(3.0 + 5.5, cap))


def test_a_thin_margin_left_by_the_time_budget_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    # a plan kept with a thin flight-model margin because no time was left for another attempt
    # says that the budget stopped it, as a missed target or a strayed track does
    import types

    from lrta_mav.mission import pipeline

    monkeypatch.setattr(pipeline, "MODEL_MARGIN_FLOOR_M", 1000.0)  # every target is thin
    # the planning clock jumps past the deadline once the first placement is done (a real clock
    # would make the outcome depend on the machine's load)
    late = {"s": 0.0}
    place = pipeline._place_for_track

    def placed(*a, **k):  # type: ignore[no-untyped-def]
        out = place(*a, **k)
        late["s"] = 1e6
        return out

    monkeypatch.setattr(pipeline, "_place_for_track", placed)
    monkeypatch.setattr(pipeline, "time", types.SimpleNamespace(monotonic=lambda: time.monotonic() + late["s"]))
    pm = plan_mission_file(THREE, deadline=time.monotonic() + 600.0)
    assert any("with less than 1000 m of margin" in n for n in pm.notes)
    assert any("the time budget allows no further planning attempt" in n for n in pm.notes)
    assert not any("planned again" in n for n in pm.notes)
