"""IDA* (``astar``) starts from NILRTA*'s path (``lrta_mav/planner/search.py``, ``incumbent``).

NILRTA* runs first inside the same limits; IDA* then proves that path optimal or finds a shorter
one. What must hold: the proven optimum is unchanged, a stopped IDA* answers with a path no longer
than NILRTA*'s (before, it answered with the built-in initial path), the counters are the two
searches' together, and the limits bound both.
"""

from __future__ import annotations

import time

import pytest

from lrta_mav.planner import Limits, scenario_from_dict, solve
from lrta_mav.planner.check import check_result
from tests.helpers.planner import load_conformance

CASES = load_conformance()
HARD = next(c for c in CASES if c["id"] == "N6_dpsi0.25_lb2_s1707")


@pytest.mark.parametrize("case", CASES[::6], ids=lambda c: c["id"])
def test_the_proven_optimum_is_the_same_with_and_without_the_incumbent(case):
    scn, k = scenario_from_dict(case["scenario"]), case["exact"]["k"]
    a = solve(scn, "astar", limits=Limits(time_s=30.0, clock=time.process_time))
    b = solve(scn, "astar", limits=Limits(time_s=30.0, clock=time.process_time), incumbent=False)
    for r in (a, b):
        check_result(r, optimal_steps=k)
        assert r.converged and r.steps == k == r.lower_bound_steps


def test_a_stopped_ida_answers_with_nilrta_s_path_or_a_shorter_one():
    scn, k = scenario_from_dict(HARD["scenario"]), HARD["exact"]["k"]
    nil = solve(scn, "nilrta", limits=Limits(node_visits=400_000))
    alone = solve(scn, "astar", limits=Limits(node_visits=400_000), incumbent=False)
    both = solve(scn, "astar", limits=Limits(node_visits=400_000))
    for r in (alone, both):
        check_result(r, optimal_steps=k)
        assert r.status == "stopped:node_visits" and not r.converged
    assert both.stats.initial_steps == nil.steps  # IDA* started from NILRTA*'s path
    assert both.steps <= nil.steps < alone.steps  # alone: the built-in initial path
    assert both.lower_bound_steps >= nil.lower_bound_steps


def test_counters_are_both_searches_and_the_limit_bounds_them():
    scn = scenario_from_dict(HARD["scenario"])
    nil = solve(scn, "nilrta", limits=Limits(node_visits=1_000_000))
    both = solve(scn, "astar", limits=Limits(node_visits=1_000_000))
    assert nil.status == "no_improvement"  # NILRTA* ended on its own, IDA* ran after it
    assert both.stats.node_visits > nil.stats.node_visits
    assert both.stats.trials > nil.stats.trials
    assert both.stats.node_visits <= 1_000_000 + both.max_depth


def test_a_limit_nilrta_uses_up_leaves_no_ida_run():
    scn, k = scenario_from_dict(HARD["scenario"]), HARD["exact"]["k"]
    nil = solve(scn, "nilrta", limits=Limits(node_visits=2_000))
    both = solve(scn, "astar", limits=Limits(node_visits=2_000))
    check_result(both, optimal_steps=k)
    assert both.status == "stopped:node_visits"
    assert (both.moves, both.stats.node_visits, both.lower_bound_steps) == (
        nil.moves, nil.stats.node_visits, nil.lower_bound_steps)
