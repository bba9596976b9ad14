"""The example scenarios in scenarios/ load, and solve to the optima their README states."""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.planner import load_scenario, solve
from lrta_mav.planner.check import check_result

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
OPTIMA = {"three_targets.yaml": 30, "crosswind.yaml": 22, "eight_targets.yaml": 33}


def test_every_example_is_listed():
    assert sorted(p.name for p in SCENARIOS.glob("*.yaml")) == sorted(OPTIMA)


@pytest.mark.parametrize("name", sorted(OPTIMA))
def test_example_solves_to_its_stated_optimum(name):
    scn = load_scenario(SCENARIOS / name)
    res = solve(scn, "astar")
    check_result(res, optimal_steps=OPTIMA[name])
    assert res.converged and res.steps == OPTIMA[name]
    assert f"{OPTIMA[name]} moves" in (SCENARIOS / "README.md").read_text()
