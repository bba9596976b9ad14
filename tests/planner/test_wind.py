"""Wind in the tree: equal-air-time primitives drifting with the air mass, sensing at the air heading.

- Still air gives bit-identical results to the planner before wind existed
  (``data/still_air_snapshot.json``, written by the code of commit 54b3256 with
  ``Limits(node_visits=200_000, max_nodes=196608)``: paths, every counter, and a SHA-1 of the pose array;
  its NILRTA* rows re-recorded when NILRTA*'s tie-break changed, still air as before).
- Ground drift per move is ``dS * w``; the sensing test uses the air heading (crab), not the course.
- The drift bound of the heuristics is the smallest move count the geometry allows.
- Both engines agree in wind, LRTA* and IDA* find the same optimum, the initial path is feasible
  in every direction up to the largest wind allowed.
- The move-track sampler (the waypoint layer's input) meets the tree's nodes exactly.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.errors import InputError
from lrta_mav.planner import Footprint, Limits, Pose, Scenario, ground_track, move_track, scenario_from_dict, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.hvalue import drift_moves
from lrta_mav.planner.initial import initial_path
from lrta_mav.planner.scenario import MAX_WIND
from lrta_mav.planner.tree import child_pose, replay_moves, tree_params
from tests.helpers.planner import load_conformance

SNAPSHOT = json.loads((Path(__file__).parent / "data" / "still_air_snapshot.json").read_text())["rows"]
CASES = {c["id"]: c for c in load_conformance()}


@pytest.mark.parametrize("wind", [(0.0, 0.0), (-0.0, 0.0)], ids=["zero", "minus-zero"])
def test_still_air_is_bit_identical_to_the_planner_before_wind(wind):
    for row in SNAPSHOT:
        scn = dataclasses.replace(scenario_from_dict(CASES[row["id"]]["scenario"]), wind=wind)
        # recorded with mhp-reach, then every algorithm's default (LRTA* and IDA* now default to mhp-turn),
        # NILRTA* without the loop seeds it has since (lrta_mav.planner.seed), and IDA* without the
        # NILRTA* incumbent it has since (its path and counters then include NILRTA*'s)
        r = solve(scn, row["algorithm"], limits=Limits(node_visits=200_000, max_nodes=3 * 65536),
                  heuristic="mhp-reach", seeds=(), incumbent=False)
        st = r.stats
        got = {"moves": r.moves, "status": r.status, "lower_bound_steps": r.lower_bound_steps,
               "node_visits": st.node_visits, "node_visits_to_best": st.node_visits_to_best, "trials": st.trials,
               "nodes_created": st.nodes_created, "peak_nodes": st.peak_nodes, "bound_visits": st.bound_visits,
               "poses_sha1": hashlib.sha1(np.ascontiguousarray(r.poses).tobytes()).hexdigest()}
        want = {k: row[k] for k in got}
        assert got == want, (row["id"], row["algorithm"])


def test_a_move_drifts_by_ds_times_w_and_sensing_uses_the_air_heading():
    w = (0.5, 0.0)  # crosswind from the West: the aircraft heads North, its course is North-East
    scn = Scenario(targets=((0.34, 0.79),), start=Pose(0.0, 0.0, 0.0), step=0.2, wind=w)
    still = dataclasses.replace(scn, wind=(0.0, 0.0))
    a, b = replay_moves(scn, "S"), replay_moves(still, "S")
    assert np.allclose(a.poses[1, :2] - b.poses[1, :2], [0.2 * 0.5, 0.0], rtol=0, atol=1e-15)
    assert a.poses[1, 2] == b.poses[1, 2] == 0.0  # the air heading: the footprint stays North
    # at (0.1, 0.2), heading North: along 0.59 <= 0.6, cross 0.24 <= 0.25: sensed; with the footprint
    # along the ground course (26.6 degrees) it would not be (along 0.635)
    assert a.sensed[0] == 0 and a.sensed[1] == 1
    course = math.atan2(0.5, 1.0)
    dx, dy = 0.34 - a.poses[1, 0], 0.79 - a.poses[1, 1]
    assert abs(dx * math.sin(course) + dy * math.cos(course)) > 0.6


def test_drift_moves_is_the_smallest_move_count_the_geometry_allows():
    rng = np.random.default_rng(7)
    for _ in range(3000):
        ds = float(rng.uniform(0.05, 0.7))
        wx, wy = rng.uniform(-1, 1, 2) * rng.uniform(0, MAX_WIND)
        if math.hypot(wx, wy) > MAX_WIND:
            continue
        vx, vy = ds * wx, ds * wy
        dx, dy = rng.uniform(-6, 6, 2)
        reach = float(rng.uniform(0.0, 1.5))
        k = drift_moves(dx, dy, vx, vy, ds, reach)
        gap = [math.hypot(dx - m * vx, dy - m * vy) - (m * ds + reach) for m in (k - 1, k)]
        assert gap[1] <= 1e-9  # k moves can bring the point within reach
        assert k == 0 or gap[0] > -1e-6  # k - 1 cannot (to rounding)


WINDS = [(0.3, -0.2), (0.0, 0.6), (-0.55, -0.3), (0.8, 0.0)]


@pytest.mark.parametrize("wind", WINDS)
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_engines_agree_in_wind(wind, algorithm):
    for seed in range(3):
        scn = paper_scenario(600 + seed, 2 + seed % 2, 0.45 if seed != 1 else 0.6, wind=wind)
        lim = Limits(node_visits=150_000)
        a = solve(scn, algorithm, limits=lim, ni_trials=200)
        b = solve(scn, algorithm, limits=lim, ni_trials=200, engine="python")
        check_result(a)
        assert (a.moves, a.status, a.lower_bound_steps) == (b.moves, b.status, b.lower_bound_steps)
        sa, sb = a.stats, b.stats
        assert (sa.node_visits, sa.trials, sa.nodes_created, sa.peak_nodes) == (
            sb.node_visits, sb.trials, sb.nodes_created, sb.peak_nodes)


@pytest.mark.parametrize("wind", WINDS)
def test_lrta_and_astar_find_the_same_optimum_in_wind(wind):
    for seed in range(4):
        scn = paper_scenario(650 + seed, 3, 0.3, wind=wind)
        a = solve(scn, "astar", limits=Limits(node_visits=20_000_000))
        b = solve(scn, "lrta", limits=Limits(node_visits=20_000_000))
        assert a.converged and b.converged
        check_result(a, optimal_steps=a.steps)
        check_result(b, optimal_steps=a.steps)
        assert a.steps == b.steps
        assert a.to_dict()["wind"] == list(wind)


@pytest.mark.parametrize("speed", [0.2, 0.5, MAX_WIND])
def test_initial_path_is_feasible_in_every_direction(speed):
    for k in range(8):
        a = 2 * math.pi * k / 8
        wind = (speed * math.sin(a), speed * math.cos(a))
        for seed in range(4):
            scn = paper_scenario(800 + seed, 3, 0.3 if seed % 2 else 0.5, wind=wind)
            rp = replay_moves(scn, initial_path(scn))
            assert rp.all_sensed


def test_wind_is_a_checked_scenario_field():
    good = paper_scenario(1, 2, 0.3).to_dict()
    assert scenario_from_dict({**good, "wind": [0.3, -0.4]}).wind == (0.3, -0.4)
    for bad, words in (([0.7, 0.7], "|w|"), ([0.1], "[w_east, w_north]"), (["a", 0.0], "number"),
                       (0.5, "[w_east, w_north]")):
        with pytest.raises(InputError, match=None) as ei:
            scenario_from_dict({**good, "wind": bad}, source="s.yaml")
        assert words in str(ei.value) and "s.yaml" in str(ei.value)
    with pytest.raises(InputError, match="wind"):
        solve(paper_scenario(1, 2, 0.3, wind=(0.9, 0.0)), "lrta")


@pytest.mark.parametrize("wind", [(0.0, 0.0), (0.4, -0.3)])
def test_move_track_meets_the_nodes_and_follows_the_air_circle(wind):
    scn = Scenario(targets=((1.0, 1.0),), start=Pose(0.2, -0.3, 0.7), step=0.4, turn_radius=2.0, wind=wind,
                   footprint=Footprint(2.4, 1.0))
    t = tree_params(scn)
    f = np.linspace(0.0, 1.0, 9)
    for move in (0, 1, 2):
        tr = move_track(t, 0.2, -0.3, 0.7, move, f)
        assert tuple(tr[0]) == (0.2, -0.3, 0.7)
        assert tuple(tr[-1]) == child_pose(0.2, -0.3, 0.7, move, t)
        air = tr[:, :2] - np.outer(f, [t.drift_x, t.drift_y])  # remove the drift: the air-relative track
        if move == 1:
            d = np.hypot(air[:, 0] - 0.2, air[:, 1] + 0.3)
            assert np.allclose(d, f * t.ds) and np.allclose(tr[:, 2], 0.7)
        else:
            side = 1.0 if move == 2 else -1.0
            cx, cy = 0.2 + side * 2.0 * math.cos(0.7), -0.3 - side * 2.0 * math.sin(0.7)
            assert np.allclose(np.hypot(air[:, 0] - cx, air[:, 1] - cy), 2.0)
            assert np.allclose(tr[:, 2], 0.7 + side * f * 0.4)
    g = ground_track(scn, "LSSRR", samples_per_move=5)
    assert g.shape == (26, 3)
    assert np.array_equal(g[::5], replay_moves(scn, "LSSRR").poses)
    with pytest.raises(ValueError):
        move_track(t, 0.0, 0.0, 0.0, 1, [1.5])
