"""The scenario generator draws exactly what the shared conformance set drew from the same seeds."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from lrta_mav.bench.scenarios import paper_scenario, scenario_id, scenario_seed
from lrta_mav.planner.scenario import default_lookback

SUBSET = json.loads((Path(__file__).parent / "conformance_subset.json").read_text())["scenarios"]


@pytest.mark.parametrize("entry", SUBSET, ids=[e["id"] for e in SUBSET])
def test_regenerates_conformance_scenarios_bit_for_bit(entry: dict) -> None:
    want = entry["scenario"]
    got = paper_scenario(entry["seed"], len(want["targets"]), want["step"]).to_dict()
    assert got == want  # identical doubles: same draws, same order


def test_scenarios_follow_the_protocol() -> None:
    for i in range(200):
        sc = paper_scenario(scenario_seed(7, i), 4, 0.35)
        assert -1.0 <= sc.start.x <= 1.0 and -1.0 <= sc.start.y <= 1.0
        assert 0.0 <= sc.start.heading < 2 * math.pi
        assert all(-1.0 <= c <= 1.0 for t in sc.targets for c in t)
        assert sc.lookback == default_lookback(0.35)
        assert (sc.footprint.length, sc.footprint.width) == (1.2, 0.5)


def test_same_seed_same_scenario_across_steps_and_different_seeds_differ() -> None:
    a = paper_scenario(11, 3, 0.2)
    b = paper_scenario(11, 3, 0.65)
    c = paper_scenario(12, 3, 0.2)
    assert a.targets == b.targets and a.start == b.start
    assert b.lookback == 0 and a.lookback == 2
    assert a.targets != c.targets
    assert scenario_id(3, 11) == "N3_s11"


def test_turn_radius_scales_the_world() -> None:
    unit = paper_scenario(5, 2, 0.3)
    big = paper_scenario(5, 2, 0.3, turn_radius=80.0)
    assert big.start.x == pytest.approx(80.0 * unit.start.x)
    assert big.targets[1][1] == pytest.approx(80.0 * unit.targets[1][1])
    assert big.footprint.length == pytest.approx(96.0)


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(ValueError):
        paper_scenario(1, 0, 0.3)
    with pytest.raises(ValueError):
        paper_scenario(-1, 3, 0.3)
