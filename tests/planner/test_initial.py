"""The initial feasible path is a branch of the same tree and always senses every target, or says why not."""

from __future__ import annotations

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.errors import PlanningError
from lrta_mav.planner import Footprint, Pose, Scenario
from lrta_mav.planner.initial import initial_path
from lrta_mav.planner.tree import replay_moves


@pytest.mark.parametrize("step", [0.2, 0.35, 0.5, 0.65, 1.0, 1.5707963267948966])
@pytest.mark.parametrize("n", [1, 3, 8])
def test_initial_path_is_feasible(step, n):
    for seed in range(15):
        scn = paper_scenario(900 + seed, n, step)
        moves = initial_path(scn)
        rp = replay_moves(scn, moves)  # raises on a look-back violation
        assert rp.all_sensed


def test_small_footprint_and_large_steps_use_the_exact_leg():
    # a footprint much shorter than a move: pursuit alone can step over it
    fp = Footprint(0.05, 0.05)
    for seed in range(6):
        base = paper_scenario(40 + seed, 2, 0.9)
        scn = Scenario(targets=base.targets, start=base.start, step=0.9, footprint=fp, lookback=0)
        try:
            moves = initial_path(scn)
        except PlanningError as exc:
            assert "could not be sensed" in str(exc) or "depth" in str(exc)
            continue
        assert replay_moves(scn, moves).all_sensed


def test_impossible_target_is_a_clear_error():
    # a vanishing footprint and steps of a quarter turn: the nodes never land on the target
    scn = Scenario(targets=((0.123456, 0.987654),), start=Pose(0, 0, 0), step=1.5707963267948966,
                   footprint=Footprint(1e-6, 1e-6), lookback=0)
    with pytest.raises(PlanningError, match="target 0"):
        initial_path(scn)
