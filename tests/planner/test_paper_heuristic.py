"""The paper's heuristics are not admissible: their LRTA* stop is reported as ``paper_converged``, never as a proof.

Issue 13: with ``--heuristic paper`` LRTA* used to report ``converged: true`` with a lower bound one
move above the tree optimum on scenarios where the heuristic overestimates. The two scenarios
below are such cases (found by checking the paper heuristic against exact search on optimal
paths of the paper's protocol): its LRTA* meets the paper's stopping rule on a branch one move
longer than ``k*``.
"""

from __future__ import annotations

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, scenario_from_dict, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.result import STATUS_PAPER_CONVERGED
from tests.helpers.planner import load_conformance

#: (seed, targets, step): the paper heuristic's LRTA* stops one move above k* here.
OVERESTIMATED = [(43380, 3, 0.2), (43240, 2, 0.2)]


@pytest.mark.parametrize(("seed", "n", "step"), OVERESTIMATED)
def test_paper_stopping_rule_is_not_reported_as_a_proof(seed, n, step):
    scn = paper_scenario(seed, n, step)
    exact = solve(scn, "astar")
    assert exact.converged
    k = exact.steps
    res = solve(scn, "lrta", heuristic="paper", limits=Limits(node_visits=20_000_000))
    check_result(res, optimal_steps=k)
    assert res.status == STATUS_PAPER_CONVERGED
    assert not res.converged
    assert res.steps == k + 1  # the case the issue describes: stopped on a longer branch
    assert res.lower_bound_steps <= k  # a bound that is really proven
    assert res.to_dict()["converged"] is False


@pytest.mark.parametrize("heuristic", ["paper", "paper-max"])
def test_inadmissible_heuristics_never_claim_optimality(heuristic):
    for case in load_conformance()[:: 6]:
        scn = scenario_from_dict(case["scenario"])
        k = case["exact"]["k"]
        for alg in ("lrta", "nilrta"):
            res = solve(scn, alg, heuristic=heuristic, limits=Limits(node_visits=300_000))
            check_result(res, optimal_steps=k)
            assert res.status != "converged" and not res.converged
            assert res.lower_bound_steps <= k
