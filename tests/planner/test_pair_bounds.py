"""Pair bounds in LRTA* (``solve(..., pair_bounds=...)``): admissible, exact, same in both engines.

The pair bound of a node is checked against the exact remaining depth found by IDA* with the
``reach`` heuristic (a different, plainly admissible bound); LRTA* with pair bounds switched on
from the first visit must still converge to the exact ``k*``; and the compiled and plain-Python
engines must agree visit for visit, with a budget small enough that IDA* runs are cut short.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, PairBounds, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.heuristics import prepare
from lrta_mav.planner.kernels import load
from lrta_mav.planner.kernels.records import ida_scratch, trig_memo
from lrta_mav.planner.reference import pair_bound_reference
from lrta_mav.planner.result import LRTA_PAIR_BOUNDS
from lrta_mav.planner.tree import tree_params
from tests.helpers.planner import nodes_with_exact_depth

#: Pair bounds on from the first visit, so that small scenarios exercise them.
EAGER = PairBounds(depth=3, after=0, budget=300_000)
#: A budget so small that IDA* runs stop early (the bound reached so far is used).
TIGHT = PairBounds(depth=4, after=0, budget=40, exact_within=20, exact_budget=30)
#: Only the exact remaining-depth bounds near the best depth.
NEAR = PairBounds(depth=-1, after=0, exact_within=12, exact_budget=5_000)
#: The same two, culling first (tests/planner/test_cull_first.py).
NEAR_CULL = replace(NEAR, cull_first=True)
TIGHT_CULL = replace(TIGHT, cull_first=True)


@pytest.mark.parametrize("seed", range(6))
def test_pair_bound_never_exceeds_exact_remaining_depth(seed):
    scn = paper_scenario(900 + seed, 3, 0.4)
    g = tree_params(scn)
    hd = prepare(scn)
    checked = 0
    upper = 60
    for node, left, exact in nodes_with_exact_depth(scn, seed, upper):
        pb, _ = load().pair_bound(node, left, 0, upper, 10**9, ida_scratch(upper + 2), g, hd, trig_memo(g.dpsi))
        assert pb <= exact
        pr, _ = pair_bound_reference(node, left, 0, upper, 10**9, g, hd)
        assert pr == pb
        if bin(left).count("1") <= 2:  # one or two targets left: the exact depth
            assert pb == exact
        checked += 1
    assert checked >= 2


@pytest.mark.parametrize("seed", range(5))
def test_lrta_with_pair_bounds_converges_to_the_exact_depth(seed):
    scn = paper_scenario(950 + seed, 3, 0.3)
    exact = solve(scn, "astar", limits=Limits(time_s=30))
    assert exact.converged
    for pairs in (EAGER, TIGHT, NEAR, NEAR_CULL, TIGHT_CULL, LRTA_PAIR_BOUNDS):
        r = solve(scn, "lrta", limits=Limits(time_s=30), pair_bounds=pairs)
        check_result(r)
        assert r.converged
        assert r.steps == exact.steps


@pytest.mark.parametrize("seed,n,step", [(s, n, st) for s in range(4) for n, st in ((3, 0.45), (3, 0.6))])
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta"])
@pytest.mark.parametrize("pairs", [EAGER, TIGHT, NEAR], ids=["eager", "tight", "near"])
def test_engines_agree_with_pair_bounds(seed, n, step, algorithm, pairs):
    scn = paper_scenario(500 + seed, n, step)
    lim = Limits(node_visits=200_000)
    a = solve(scn, algorithm, limits=lim, ni_trials=200, pair_bounds=pairs)
    b = solve(scn, algorithm, limits=lim, ni_trials=200, pair_bounds=pairs, engine="python")
    check_result(a)
    assert (a.moves, a.status, a.lower_bound_steps) == (b.moves, b.status, b.lower_bound_steps)
    sa, sb = a.stats, b.stats
    assert (sa.node_visits, sa.trials, sa.nodes_created, sa.node_visits_to_best, sa.peak_nodes) == (
        sb.node_visits, sb.trials, sb.nodes_created, sb.node_visits_to_best, sb.peak_nodes)


def test_pair_bounds_off_is_the_plain_lrta():
    scn = paper_scenario(10007, 3, 0.2)
    plain = solve(scn, "lrta", pair_bounds=False)
    late = solve(scn, "lrta", pair_bounds=PairBounds(after=10**12))
    assert (plain.moves, plain.stats.node_visits, plain.stats.trials) == (
        late.moves, late.stats.node_visits, late.stats.trials)
    for pairs in (EAGER, NEAR):
        r = solve(scn, "lrta", pair_bounds=pairs)
        assert r.converged and r.steps == plain.steps
        assert r.stats.node_visits != plain.stats.node_visits  # the option does change the search
