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


class StepClock:
    """A fake monotonic clock that advances ``step`` seconds at every reading (independent of machine load)."""

    def __init__(self, step: float) -> None:
        self.t = 0.0
        self.step = step
        self.readings = 0

    def __call__(self) -> float:
        self.readings += 1
        self.t += self.step
        return self.t


@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_time_limit_is_read_on_the_injected_clock(algorithm):
    scn, k = _hard()
    clock = StepClock(0.1)
    res = solve(scn, algorithm, limits=Limits(time_s=1.0, clock=clock))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:time"
    # stopped at the first reading past the limit: search time (on that clock) just over 1 s
    assert 1.0 <= res.stats.time_s <= 1.0 + 3 * clock.step
    assert clock.readings < 40


@pytest.mark.parametrize("algorithm", ["lrta", "astar"])
def test_deadline_stops_the_search(algorithm):
    scn, k = _hard()
    clock = StepClock(0.1)
    res = solve(scn, algorithm, limits=Limits(deadline=0.75, clock=clock))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:deadline" and not res.converged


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
    res = solve(scn, "lrta", limits=Limits(max_nodes=3 * 2000, on_max_nodes="stop"))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:memory"
    assert res.stats.peak_nodes <= 3 * 2000


@pytest.mark.parametrize("cap", [1000, 3073, 6001, 6002, 300_001])
def test_memory_cap_not_a_multiple_of_the_growth_step_stops_as_memory(cap):
    # issue 13: growth to 3 * (cap // 3) against the stop test n >= cap looped for ever (one partial
    # trial per copy of the whole store) when cap was not a multiple of 3; a cap below the first
    # allocation was exceeded
    scn, k = _hard()
    res = solve(scn, "lrta", limits=Limits(max_nodes=cap, node_visits=3_000_000, on_max_nodes="stop"))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:memory"
    assert res.stats.peak_nodes <= cap


def test_filling_memory_is_reported_as_memory_not_time():
    scn, k = _hard()
    res = solve(scn, "lrta", limits=Limits(max_nodes=6001, time_s=5.0, on_max_nodes="stop"))
    check_result(res, optimal_steps=k)
    assert res.status == "stopped:memory"


@pytest.mark.parametrize("cap", [1000, 6001])
def test_memory_stop_is_the_same_in_both_engines(cap):
    scn, _ = _hard()
    lim = Limits(max_nodes=cap, on_max_nodes="stop")
    a = solve(scn, "lrta", limits=lim)
    b = solve(scn, "lrta", limits=lim, engine="python")
    assert (a.status, a.moves, a.stats.node_visits, a.stats.trials, a.stats.peak_nodes) == (
        b.status, b.moves, b.stats.node_visits, b.stats.trials, b.stats.peak_nodes)


@pytest.mark.parametrize("cap", [60_001])
def test_memory_bounded_lrta_prunes_and_still_proves_the_optimum(cap):
    # the default at the cap: drop the deep part of the learned tree and go on
    scn, k = _hard()
    res = solve(scn, "lrta", limits=Limits(max_nodes=cap, node_visits=50_000_000))
    check_result(res, optimal_steps=k)
    assert res.converged and res.steps == k
    assert res.stats.peak_nodes <= cap and res.stats.prunes > 0


@pytest.mark.parametrize("seed", [502, 505])
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta"])
def test_pruning_is_the_same_in_both_engines(seed, algorithm):
    # mhp-reach: with LRTA*'s default (mhp-turn) these scenarios converge before the store fills;
    # no loop seeds: with them NILRTA* starts from a branch short enough that the store never fills
    scn = paper_scenario(seed, 3, 0.45)
    lim = Limits(max_nodes=300, node_visits=100_000)
    a = solve(scn, algorithm, limits=lim, ni_trials=300, heuristic="mhp-reach", seeds=())
    b = solve(scn, algorithm, limits=lim, ni_trials=300, engine="python", heuristic="mhp-reach", seeds=())
    assert a.stats.prunes > 0
    assert (a.status, a.moves, a.lower_bound_steps) == (b.status, b.moves, b.lower_bound_steps)
    sa, sb = a.stats, b.stats
    assert (sa.node_visits, sa.trials, sa.nodes_created, sa.peak_nodes, sa.prunes) == (
        sb.node_visits, sb.trials, sb.nodes_created, sb.peak_nodes, sb.prunes)


def test_lrta_lower_bound_never_exceeds_k_star_while_running():
    scn, k = _hard()
    for n in (1, 100, 10_000, 300_000):
        res = solve(scn, "lrta", limits=Limits(node_visits=n))
        assert res.lower_bound_steps <= k <= res.steps
    # the root's initial heuristic is a lower bound too
    from lrta_mav.planner.hvalue import evaluate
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
