"""Every heuristic named admissible never exceeds the true remaining depth, found by exact search.

The truth comes from the exact IDA* run with the ``reach`` heuristic (``max_i (|d_i| - rho)``, a
lower bound by the triangle inequality alone), at nodes along optimal paths (where the remaining
depth is ``k* - depth``) and at random nodes of the tree (with their own turn history).
Scenarios are small (2-3 targets, ``dpsi`` 0.3-0.5) so that exact search is fast. The cases with
wind check that every admissible heuristic stays admissible there; on shallow nodes the truth is
also found with the ``zero`` heuristic (plain enumeration), independent of every bound.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Footprint, Limits, Pose, Scenario, solve
from lrta_mav.planner.heuristics import ADMISSIBLE, DEFAULT_HEURISTIC, prepare
from lrta_mav.planner.hvalue import HeuristicParams, evaluate, first_leg
from lrta_mav.planner.reach import build_table
from lrta_mav.planner.tree import replay_moves, tree_params
from tests.helpers.planner import exact_remaining, random_node, root_node

STEPS = (0.3, 0.4, 0.5)
#: (step, paper_scenario options): the paper's setting at three steps (look-back 2, 2, 0), a
#: turn radius of 50 length units (footprint scaled with it) and a wide footprint with look-back 1.
CASES = [(step, {}) for step in STEPS] + [
    (0.4, {"turn_radius": 50.0}),
    (0.45, {"footprint": Footprint(0.6, 0.9), "lookback": 1}),
    # wind (over airspeed, East / North): the bounds work in the air mass's frame
    (0.4, {"wind": (0.35, -0.2)}),
    (0.45, {"wind": (0.0, 0.6)}),
    (0.4, {"wind": (-0.5, -0.3)}),
    (0.45, {"wind": (0.8, 0.0), "turn_radius": 50.0}),
]
SEEDS = range(8)


def _seeds(options: dict) -> range:
    """Fewer scenarios in wind (headwind legs make the exact truth costly)."""
    return range(4) if "wind" in options else SEEDS
#: Node visits allowed to one exact sub-search (a node whose truth costs more is not counted).
MAX_VISITS = 3_000_000


@pytest.mark.parametrize(("step", "options"), CASES)
def test_admissible_heuristics_never_exceed_exact_remaining_depth(step: float, options: dict) -> None:
    rng = np.random.default_rng(1234)
    prepared = {}
    checked_path = checked_random = 0
    seeds = _seeds(options)
    for seed in seeds:
        s = paper_scenario(500 + seed, 2 + seed % 2, step, **options)
        exact = solve(s, "astar", heuristic="reach", limits=Limits(node_visits=20_000_000))
        assert exact.converged
        k = exact.steps
        prepared = {name: prepare(s, name) for name in ADMISSIBLE}
        g = tree_params(s)
        # nodes along the optimal path: the remaining depth is exactly k - d
        rp = replay_moves(s, exact.moves)
        sensed = 0
        for d in range(k + 1):
            sensed |= int(rp.sensed[d])
            x, y, psi = rp.poses[d]
            for name, hd in prepared.items():
                h = evaluate(g, hd, x, y, psi, g.all_bits & ~sensed)
                assert h <= k - d, (name, seed, step, d, h, k)
            checked_path += 1
        # random nodes, with their own turn history
        for _ in range(6):
            node = random_node(s, rng, int(rng.integers(0, k + 1)))
            truth = exact_remaining(s, node, 3 * k + 12, MAX_VISITS)
            if truth is None:
                continue
            for name, hd in prepared.items():
                h = evaluate(g, hd, node.x, node.y, node.psi, g.all_bits & ~node.sensed)
                assert h <= truth, (name, seed, step, node, h, truth)
            checked_random += 1
    assert checked_path >= 8 * len(seeds)
    assert checked_random >= 4 * len(seeds)  # most random nodes got an exact answer


@pytest.mark.parametrize(("step", "options"), CASES)
def test_default_heuristic_gives_the_same_optimum_as_reach(step: float, options: dict) -> None:
    for seed in _seeds(options):
        s = paper_scenario(700 + seed, 3, step, **options)
        ref = solve(s, "astar", heuristic="reach", limits=Limits(node_visits=20_000_000))
        new = solve(s, "astar", heuristic=DEFAULT_HEURISTIC)
        assert ref.converged and new.converged
        assert new.steps == ref.steps, (seed, step)


def test_extended_first_sensing_table_is_a_lower_bound_beyond_its_enumerated_depth() -> None:
    """A small table (enumerated to depth K = 8, extended from depth-5 frontier nodes) against
    exact single-target search from a node with no turn history, on points that need more than K moves."""
    step, lookback = 0.3, 2
    tab = build_table(step, 1.2, 0.5, lookback, budget=2_000, frontier_budget=100)
    assert tab.depth == 8
    assert int(tab.table.max()) > tab.cap + 4  # the extension raised cells well past K + 1
    rng = np.random.default_rng(99)
    rho = math.hypot(0.6, 0.25)
    deep = 0
    for _ in range(60):
        r = rng.uniform(0.2, 2.0)
        a = rng.uniform(0.0, 2 * math.pi)
        tx, ty = r * math.sin(a), r * math.cos(a)
        s = Scenario(targets=((tx, ty),), start=Pose(0.0, 0.0, 0.0), step=step, lookback=lookback)
        truth = exact_remaining(s, root_node(s), 60, MAX_VISITS)
        assert truth is not None
        heur = HeuristicParams(family=3, first_table=True, ordering=False, rho=rho, width=0.5,
                               hp=np.zeros((1, 1), dtype=np.int32), table=tab.table, table_origin=tab.origin,
                               table_cell=tab.cell, table_cap=tab.cap, table_top=max(int(tab.table.max()), tab.cap))
        f = first_leg(tree_params(s), heur, tx, ty, 0.0, 1.0)
        assert f <= truth, (tx, ty, f, truth)
        deep += f > tab.cap
    assert deep >= 5  # the test exercised values the extension produced


@pytest.mark.parametrize("wind", [(0.0, 0.0), (0.45, 0.3), (-0.7, 0.2), (0.0, -0.8)])
def test_admissible_heuristics_against_plain_enumeration(wind: tuple[float, float]) -> None:
    """Truth from IDA* with ``h = 0`` (plain enumeration, no bound involved) on shallow nodes."""
    rng = np.random.default_rng(5)
    checked = 0
    for seed in range(12):
        s = paper_scenario(300 + seed, 2, 0.5, wind=wind)
        g = tree_params(s)
        prepared = {name: prepare(s, name) for name in ADMISSIBLE}
        for depth in (0, 3, 6):
            node = random_node(s, rng, depth)
            truth = _enumerated(s, node, 10)
            if truth is None:
                continue
            for name, hd in prepared.items():
                h = evaluate(g, hd, node.x, node.y, node.psi, g.all_bits & ~node.sensed)
                assert h <= truth, (name, seed, wind, node, h, truth)
            checked += 1
    assert checked >= 8


def _enumerated(s: Scenario, node, upper: int) -> int | None:
    from lrta_mav.planner.exact import ida_compiled
    from lrta_mav.planner.kernels import load

    g = tree_params(s)
    if node.sensed == g.all_bits:
        return 0
    out = ida_compiled(load(), g, prepare(s, "zero"), node, upper, None, max_visits=5_000_000)
    return len(out.moves) if out.moves is not None else None
