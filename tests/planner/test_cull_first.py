"""``PairBounds.cull_first`` (LRTA*'s default): the same bounds, cheaper where the node is culled.

An exact remaining-depth bound with ``cull_first`` first runs one IDA* pass at ``upper - 1``; the
bound it returns must equal the plain deepening's (or ``upper`` where that one reaches it), and
stay below the exact remaining depth found by IDA* with the ``reach`` heuristic. Both engines must
agree visit for visit (also with budgets so small that passes are cut short), and only LRTA*'s
default uses it. That LRTA* with it converges to the exact ``k*`` is checked beside the other
``PairBounds`` settings (tests/planner/test_pair_bounds.py).
"""

from __future__ import annotations

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, PairBounds, solve
from lrta_mav.planner import prepare as prepare_search
from lrta_mav.planner.check import check_result
from lrta_mav.planner.heuristics import prepare
from lrta_mav.planner.reference import subset_bound_reference
from lrta_mav.planner.result import LRTA_PAIR_BOUNDS
from lrta_mav.planner.tree import tree_params
from tests.helpers.planner import nodes_with_exact_depth
from tests.planner.test_pair_bounds import NEAR_CULL, TIGHT_CULL


@pytest.mark.parametrize("seed", range(6))
def test_cull_first_gives_the_same_bound_and_never_exceeds_the_exact_depth(seed):
    scn = paper_scenario(900 + seed, 3, 0.4)
    g = tree_params(scn)
    hd = prepare(scn)
    checked = 0
    for node, left, exact in nodes_with_exact_depth(scn, seed):
        for upper in (exact - 2, exact, exact + 1, exact + 4):
            if upper < 1:
                continue
            plain, pv = subset_bound_reference(node, left, 0, upper, 10**9, g, hd)
            cull, cv = subset_bound_reference(node, left, 0, upper, 10**9, g, hd, cull_first=True)
            assert cull == plain
            assert cull <= exact or cull == upper
            if upper <= exact:  # no branch beats upper: the pass alone proves it, in at most the visits
                assert cull == upper  # of the deepening's last iteration (the same nodes)
                assert cv <= pv
            checked += 1
    assert checked >= 6


@pytest.mark.parametrize("seed,n,step", [(s, n, st) for s in range(4) for n, st in ((3, 0.45), (3, 0.6))])
@pytest.mark.parametrize("pairs", [NEAR_CULL, TIGHT_CULL], ids=["near", "tight"])
def test_engines_agree_with_cull_first(seed, n, step, pairs):
    scn = paper_scenario(500 + seed, n, step)
    lim = Limits(node_visits=200_000)
    a = solve(scn, "lrta", limits=lim, pair_bounds=pairs)
    b = solve(scn, "lrta", limits=lim, pair_bounds=pairs, engine="python")
    check_result(a)
    assert (a.moves, a.status, a.lower_bound_steps) == (b.moves, b.status, b.lower_bound_steps)
    sa, sb = a.stats, b.stats
    assert (sa.node_visits, sa.trials, sa.nodes_created, sa.node_visits_to_best, sa.peak_nodes,
            sa.bound_visits) == (sb.node_visits, sb.trials, sb.nodes_created, sb.node_visits_to_best,
                                 sb.peak_nodes, sb.bound_visits)


def test_only_lrta_defaults_to_cull_first():
    scn = paper_scenario(10007, 3, 0.2)
    assert prepare_search(scn, "lrta").pair_bounds == LRTA_PAIR_BOUNDS
    assert LRTA_PAIR_BOUNDS == PairBounds(cull_first=True)
    assert prepare_search(scn, "nilrta").pair_bounds == PairBounds()
    assert not PairBounds().cull_first
