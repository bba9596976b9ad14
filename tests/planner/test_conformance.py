"""Every algorithm against the exact tree optima of the conformance set, via the shared checker."""

from __future__ import annotations

import pytest

from lrta_mav.planner import scenario_from_dict, solve
from lrta_mav.planner.check import check_result
from tests.helpers.planner import load_conformance

CASES = load_conformance()
IDS = [c["id"] for c in CASES]


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_lrta_converges_to_k_star(case):
    scn = scenario_from_dict(case["scenario"])
    k = case["exact"]["k"]
    res = solve(scn, "lrta")
    check_result(res, optimal_steps=k)
    assert res.converged and res.status == "converged"
    assert res.steps == k
    assert res.lower_bound_steps == k


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_astar_proves_k_star(case):
    scn = scenario_from_dict(case["scenario"])
    k = case["exact"]["k"]
    res = solve(scn, "astar")
    check_result(res, optimal_steps=k)
    assert res.converged and res.steps == k


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_nilrta_is_valid_and_not_shorter(case):
    scn = scenario_from_dict(case["scenario"])
    k = case["exact"]["k"]
    res = solve(scn, "nilrta")
    check_result(res, optimal_steps=k)
    assert res.steps >= k
    assert res.status in ("converged", "no_improvement")
