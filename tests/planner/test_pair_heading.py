"""The heading-aware pair part (``mhp-pair``, :mod:`lrta_mav.planner.pairedge`) is admissible.

Truth per pair: the exact number of moves from a node to sense both targets of the pair
(``subset_bound``, IDA* with the plainly admissible ``reach`` bound, so that no bound under test
decides the truth). The pair part's value for a pair (``min(P_ij, P_ji)``) must never exceed it,
and the heuristic must never fall below ``mhp-reach`` (it is a max over parts) nor use its pair part
in wind (still-air construction).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner.heuristics import prepare
from lrta_mav.planner.hvalue import first_leg, h_value, pair_value
from lrta_mav.planner.kernels import load
from lrta_mav.planner.kernels.records import ida_scratch, trig_memo
from lrta_mav.planner.tree import tree_params
from tests.helpers.planner import random_node

BUDGET = 3_000_000


def _bin(s: float, c: float, nb: int) -> int:
    a = math.atan2(s, c)
    if a < 0.0:
        a += 2.0 * math.pi
    return min(int(a * nb / (2.0 * math.pi)), nb - 1)


@pytest.mark.parametrize(("step", "n", "options"), [(0.3, 3, {}), (0.4, 3, {}), (0.3, 4, {}),
                                                    (0.4, 3, {"turn_radius": 50.0})])
def test_pair_values_never_exceed_exact_pair_costs(step: float, n: int, options: dict) -> None:
    k = load()
    rng = np.random.default_rng(17)
    checked = raised = 0
    for seed in range(6):
        s = paper_scenario(700 + seed, n, step, **options)
        g = tree_params(s)
        hd = prepare(s, "mhp-pair")
        plain = prepare(s, "reach")
        assert hd.pair and hd.pair_table.shape[:2] == (n, n)
        sc = ida_scratch(96)
        memo = trig_memo(g.dpsi)
        for q in range(12):
            node = random_node(s, rng, 0 if q == 0 else int(rng.integers(1, 20)))
            sn, cs = math.sin(node.psi), math.cos(node.psi)
            left = [i for i in range(n) if not (node.sensed >> i) & 1]
            f = {i: first_leg(g, hd, g.tx[i] - node.x, g.ty[i] - node.y, sn, cs) for i in left}
            b0 = _bin(sn, cs, hd.pair_bins)
            for a in left:
                for b in left:
                    if a >= b:
                        continue
                    v = min(pair_value(hd, a, b, b0, f[a]), pair_value(hd, b, a, b0, f[b]))
                    truth, _ = k.subset_bound(node, (1 << a) | (1 << b), 0, 90, BUDGET, sc, g, plain, memo)
                    assert v <= truth, (seed, node, a, b, v, truth)
                    checked += 1
                    raised += v > max(f[a], f[b])
    assert checked >= 60
    assert raised > 0  # the part does something beyond the single-target legs


@pytest.mark.parametrize("wind", [(0.0, 0.0), (0.4, -0.2)])
def test_mhp_pair_is_at_least_mhp_reach_and_off_in_wind(wind: tuple[float, float]) -> None:
    rng = np.random.default_rng(3)
    for seed in range(4):
        s = paper_scenario(800 + seed, 4, 0.3, wind=wind)
        g = tree_params(s)
        a = prepare(s, "mhp-reach")
        b = prepare(s, "mhp-pair")
        assert b.pair == (wind == (0.0, 0.0))
        for _ in range(30):
            node = random_node(s, rng, int(rng.integers(0, 20)))
            left = g.all_bits & ~node.sensed
            ha = h_value(g, a, node.x, node.y, math.sin(node.psi), math.cos(node.psi), left)
            hb = h_value(g, b, node.x, node.y, math.sin(node.psi), math.cos(node.psi), left)
            assert hb >= ha
            if not b.pair:
                assert hb == ha
