"""Stop conditions: every search returns its best feasible path, an honest bound and the limit that stopped it."""

from __future__ import annotations

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.errors import PlanningError
from lrta_mav.planner import Limits, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.heuristics import prepare
from tests.helpers.planner import load_conformance

HARD = next(c for c in load_conformance() if c["id"] == "N6_dpsi0.25_lb2_s1707")


def _hard():
    from lrta_mav.planner import scenario_from_dict

    return scenario_from_dict(HARD["scenario"]), HARD["exact"]["k"]


@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_node_visit_limit(algorithm):
    scn, k = _hard()
    res = solve(scn, algorithm, limits=Limits(node_visits=5_000))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:node_visits"
    assert not res.converged
    assert res.lower_bound_steps <= k <= res.steps
    assert res.stats.node_visits <= 5_000 + res.max_depth


@pytest.mark.parametrize("algorithm", ["lrta", "astar"])
def test_time_limit(algorithm):
    scn, k = _hard()
    res = solve(scn, algorithm, limits=Limits(time_s=0.05))
    check_result(res, optimal_steps=k)
    assert res.status in ("stopped:time", "converged")
    assert res.stats.time_s < 2.0


def test_trial_limit_and_callback():
    scn, k = _hard()
    res = solve(scn, "lrta", limits=Limits(trials=10))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:trials" and res.stats.trials == 10
    calls = []

    def stop() -> bool:
        calls.append(1)
        return True

    res = solve(scn, "lrta", limits=Limits(stop=stop))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:callback" and calls


def test_memory_cap_stops_with_a_feasible_path():
    scn, k = _hard()
    res = solve(scn, "lrta", limits=Limits(max_nodes=3 * 2000))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:memory"
    assert res.stats.peak_nodes <= 3 * 2000


def test_lrta_lower_bound_never_exceeds_k_star_while_running():
    scn, k = _hard()
    for n in (1, 100, 10_000, 300_000):
        res = solve(scn, "lrta", limits=Limits(node_visits=n))
        assert res.lower_bound_steps <= k <= res.steps
    # the root's initial heuristic is a lower bound too
    from lrta_mav.planner.heuristics import evaluate
    from lrta_mav.planner.tree import tree_params

    hd = prepare(scn)
    assert evaluate(tree_params(scn), hd, scn.start.x, scn.start.y, scn.start.heading, (1 << scn.n_targets) - 1) <= k


def test_depth_limit_below_initial_path_is_a_clear_error():
    import dataclasses

    scn = dataclasses.replace(paper_scenario(3, 3, 0.3), max_depth=2)
    with pytest.raises(PlanningError, match="max_depth"):
        solve(scn, "lrta")


def test_goal_at_root_is_zero_moves():
    from lrta_mav.planner import Pose, Scenario

    scn = Scenario(targets=((0.1, 0.1),), start=Pose(0, 0, 0), step=0.3)
    for alg in ("lrta", "nilrta", "astar"):
        res = solve(scn, alg)
        check_result(res)
        assert res.steps == 0 and res.converged
