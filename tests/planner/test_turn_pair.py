"""The turn-pair part (``mhp-turn``: :func:`lrta_mav.planner.hvalue.turn_part`) and its table by net turn.

Truth for the table: plain enumeration of the history-free tree from the canonical pose (every
node's net turn and footprint). Truth for the part: the exact moves from a node to sense both
targets of a pair (``subset_bound``, IDA* with ``mhp-reach``, whose admissibility
test_heuristics_admissible checks against the plain ``reach`` bound). A pair's value (the easier
of its two orders) must never exceed it; the heuristic must never fall below ``mhp-reach`` (it is a
max over parts), nor use the part in wind, and exact search with it must find the same ``k*``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import solve
from lrta_mav.planner.heuristics import TURN_LEFT, default_heuristic, prepare
from lrta_mav.planner.hvalue import NO_CUT, h_value, turn_order
from lrta_mav.planner.kernels import load
from lrta_mav.planner.kernels.records import ida_scratch, trig_memo
from lrta_mav.planner.reach import first_sensing_table, turn_table
from lrta_mav.planner.tree import child_pose, next_since, tree_params, turn_allowed, unit_tree
from tests.helpers.planner import random_node

BUDGET = 3_000_000


@pytest.mark.parametrize(("step", "lookback"), [(0.3, 2), (0.5, 0)])
def test_turn_table_is_the_first_sensing_table_split_by_net_turn(step: float, lookback: int) -> None:
    tab = first_sensing_table(step, 1.2, 0.5, lookback)
    turns = turn_table(step, 1.2, 0.5, lookback)
    k = tab.depth
    n = tab.table.shape[0]
    assert turns.shape == (n, n, 2 * k + 1)
    assert (turns >= tab.table[:, :, None]).all()  # never below the table
    assert (turns.min(axis=2)[tab.table <= k] == tab.table[tab.table <= k]).all()  # enumerated cells agree
    assert (turns == turns[:, ::-1, ::-1]).all()  # mirror image: net turn -m, cross -c
    for m in range(-k, k + 1):
        assert turns[:, :, k + m].min() >= abs(m)  # a net turn m takes |m| moves


@pytest.mark.parametrize(("step", "lookback"), [(0.3, 2), (0.5, 0)])
def test_turn_table_never_exceeds_plain_enumeration(step: float, lookback: int) -> None:
    # every node of the history-free tree to depth 6: the point it senses, at its net turn
    tab = first_sensing_table(step, 1.2, 0.5, lookback)
    turns = turn_table(step, 1.2, 0.5, lookback)
    k = tab.depth
    t = unit_tree(step, 1.2, 0.5, lookback)
    rng = np.random.default_rng(5)
    checked = 0
    stack = [(0.0, 0.0, 0.0, lookback, lookback, 0, 0)]
    while stack:
        x, y, psi, sl, sr, d, m = stack.pop()
        s, c = math.sin(psi), math.cos(psi)
        for _ in range(4):  # points in this node's footprint, in the canonical frame
            a, w = rng.uniform(-0.6, 0.6), rng.uniform(-0.25, 0.25)
            px, py = x + a * s + w * c, y + a * c - w * s  # East = cross, North = along
            ia = int(math.floor((py - tab.origin) / tab.cell))
            ic = int(math.floor((px - tab.origin) / tab.cell))
            assert turns[ia, ic, k + m] <= d, (d, m, px, py)
            checked += 1
        if d < 6:
            for mv in range(3):
                if turn_allowed(mv, sl, sr, lookback):
                    x2, y2, p2 = child_pose(x, y, psi, mv, t)
                    a2, b2 = next_since(mv, sl, sr, lookback)
                    stack.append((x2, y2, p2, a2, b2, d + 1, m + mv - 1))
    assert checked > 1000


@pytest.mark.parametrize(("step", "n", "options"), [(0.25, 3, {}), (0.3, 3, {}), (0.4, 4, {}),
                                                    (0.3, 3, {"turn_radius": 50.0})])
def test_turn_pair_values_never_exceed_exact_pair_costs(step: float, n: int, options: dict) -> None:
    k = load()
    rng = np.random.default_rng(23)
    checked = raised = 0
    for seed in range(5):
        s = paper_scenario(900 + seed, n, step, **options)
        g = tree_params(s)
        hd = prepare(s, "mhp-turn")
        truth_h = prepare(s, "mhp-reach")
        assert hd.turn
        sc = ida_scratch(96)
        memo = trig_memo(g.dpsi)
        for q in range(10):
            node = random_node(s, rng, 0 if q == 0 else int(rng.integers(1, 20)))
            sn, cs = math.sin(node.psi), math.cos(node.psi)
            left = [i for i in range(n) if not (node.sensed >> i) & 1]
            if len(left) < 2:
                continue
            h_value(g, hd, node.x, node.y, sn, cs, g.all_bits & ~node.sensed)  # writes the first legs
            for a in left:
                for b in left:
                    if a >= b:
                        continue
                    v = min(turn_order(g, hd, node.x, node.y, sn, cs, a, b, -1, NO_CUT),
                            turn_order(g, hd, node.x, node.y, sn, cs, b, a, -1, NO_CUT))
                    truth, _ = k.subset_bound(node, (1 << a) | (1 << b), 0, 90, BUDGET, sc, g, truth_h, memo)
                    assert v <= truth, (seed, node, a, b, v, truth)
                    checked += 1
                    raised += v > max(int(hd.fbuf[a]), int(hd.fbuf[b]))
    assert checked >= 40
    assert raised > 0  # the part does something beyond the single-target legs


@pytest.mark.parametrize("wind", [(0.0, 0.0), (0.4, -0.2)])
def test_mhp_turn_is_at_least_mhp_reach_and_off_in_wind(wind: tuple[float, float]) -> None:
    rng = np.random.default_rng(4)
    for seed in range(4):
        s = paper_scenario(810 + seed, 3, 0.3, wind=wind)
        g = tree_params(s)
        a = prepare(s, "mhp-reach")
        b = prepare(s, "mhp-turn")
        assert b.turn == (wind == (0.0, 0.0))
        assert b.turn_left == (TURN_LEFT if b.turn else 0)
        for _ in range(30):
            node = random_node(s, rng, int(rng.integers(0, 20)))
            left = g.all_bits & ~node.sensed
            ha = h_value(g, a, node.x, node.y, math.sin(node.psi), math.cos(node.psi), left)
            hb = h_value(g, b, node.x, node.y, math.sin(node.psi), math.cos(node.psi), left)
            assert hb >= ha
            if not b.turn:
                assert hb == ha


def test_proofs_default_to_mhp_turn_and_find_the_same_optimum() -> None:
    assert default_heuristic("lrta") == default_heuristic("astar") == "mhp-turn"
    assert default_heuristic("nilrta") == "mhp-reach"
    for seed in range(6):
        s = paper_scenario(830 + seed, 3, 0.3)
        ref = solve(s, "astar", heuristic="mhp-reach")
        for alg in ("astar", "lrta"):
            r = solve(s, alg)
            assert r.heuristic == "mhp-turn"
            assert r.converged and r.steps == ref.steps == r.lower_bound_steps
