"""NILRTA*'s tie-break: of children with the same learned h, the one with the smaller summed first legs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, prepare, solve
from lrta_mav.planner.hvalue import NO_CUT, TIE_MAX, first_leg, h_and_tie, h_bounded, h_value
from lrta_mav.planner.reference import Node, _fmin
from lrta_mav.planner.tree import tree_params


@pytest.mark.parametrize("heuristic", ["mhp-reach", "reach", "paper"])
def test_h_and_tie_is_the_heuristic_and_the_summed_first_legs(heuristic):
    scn = paper_scenario(40_101, 6, 0.25)
    tree = tree_params(scn)
    heur = prepare(scn, "lrta", heuristic=heuristic).heur
    rng = np.random.default_rng(3)
    for _ in range(200):
        x, y, psi = rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 2 * math.pi)
        s, c = math.sin(psi), math.cos(psi)
        unsensed = int(rng.integers(1, 1 << 6))
        h, tie = h_and_tie(tree, heur, x, y, s, c, unsensed, NO_CUT)
        assert h == h_value(tree, heur, x, y, s, c, unsensed)
        if heuristic == "paper":
            assert tie == 0
        else:
            legs = [first_leg(tree, heur, tree.tx[i] - x, tree.ty[i] - y, s, c) for i in range(6) if unsensed >> i & 1]
            assert tie == min(sum(legs), TIE_MAX)
        for cut in (0, 3, 8):  # above the cut h_bounded's contract; the tie value is then unused
            hb = h_bounded(tree, heur, x, y, s, c, unsensed, cut)
            assert h_and_tie(tree, heur, x, y, s, c, unsensed, cut)[0] == hb
            assert hb == h if h <= cut else cut < hb <= h


def _parent(hs, ties):
    node = Node(0.0, 0.0, 0.0, 0, 0)
    node.children = [None if h is None else Node(0.0, 0.0, 0.0, 0, h, t) for h, t in zip(hs, ties, strict=True)]
    return node


def test_fmin_breaks_ties_by_tie_only_when_asked():
    node = _parent([4, 4, 5], [9, 2, 0])
    assert _fmin(node) == (5, 0)  # LRTA*: the first of the equal children (L)
    assert _fmin(node, True) == (5, 1)  # NILRTA*: the one nearer to the targets left
    assert _fmin(_parent([4, 3, 3], [0, 7, 7]), True) == (4, 1)  # equal ties: the order L, S, R
    assert _fmin(_parent([None, 6, 6], [0, 5, 1]), True) == (7, 2)


def test_nilrta_tie_break_changes_the_search_but_not_lrta():
    """NILRTA* and LRTA* share the kernel; only NILRTA* reads the tie values (the engines agree in
    tests/planner/test_engines.py)."""
    scn = paper_scenario(40_045, 8, 0.25)
    lim = Limits(trials=2_000)
    nil = solve(scn, "nilrta", limits=lim)
    lrta = solve(scn, "lrta", limits=lim)
    # same trials, different tie-breaks: the searches differ (on this scenario NILRTA*'s is shorter)
    assert nil.stats.trials == lrta.stats.trials == 2_000
    assert nil.steps < lrta.steps
    ref = solve(scn, "nilrta", limits=Limits(trials=150), engine="python")
    assert ref.moves == solve(scn, "nilrta", limits=Limits(trials=150)).moves
