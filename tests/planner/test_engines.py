"""The compiled search and the plain-Python reference agree exactly on the same inputs."""

from __future__ import annotations

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, solve
from lrta_mav.planner.check import check_result

# large steps keep the plain-Python runs short; 0.45 uses look-back 2, 0.6 the full tree
CASES = [(seed, n, step) for seed in range(5) for n, step in ((2, 0.45), (3, 0.6), (3, 0.45))]


@pytest.mark.parametrize("seed,n,step", CASES)
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_compiled_and_python_agree(seed, n, step, algorithm):
    scn = paper_scenario(500 + seed, n, step)
    lim = Limits(node_visits=200_000)
    a = solve(scn, algorithm, limits=lim, ni_trials=200)
    b = solve(scn, algorithm, limits=lim, ni_trials=200, engine="python")
    check_result(a)
    check_result(b)
    assert a.moves == b.moves
    assert a.status == b.status
    assert a.lower_bound_steps == b.lower_bound_steps
    sa, sb = a.stats, b.stats
    assert (sa.node_visits, sa.trials, sa.nodes_created, sa.node_visits_to_best) == (
        sb.node_visits, sb.trials, sb.nodes_created, sb.node_visits_to_best)
    if algorithm != "astar":
        assert sa.peak_nodes == sb.peak_nodes


@pytest.mark.parametrize("heuristic", ["paper", "paper-max", "reach", "mhp", "mhp-pair"])
def test_engines_agree_for_every_heuristic(heuristic):
    scn = paper_scenario(77, 3, 0.5)
    a = solve(scn, "lrta", heuristic=heuristic, limits=Limits(node_visits=100_000))
    b = solve(scn, "lrta", heuristic=heuristic, limits=Limits(node_visits=100_000), engine="python")
    assert (a.moves, a.stats.node_visits, a.stats.trials) == (b.moves, b.stats.node_visits, b.stats.trials)
