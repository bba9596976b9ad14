"""The tree formulas, the look-back rule and the sensing test (docs/PLANNER.md) checked directly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.planner import Footprint, Pose, Scenario
from lrta_mav.planner.reach import _level_counts
from lrta_mav.planner.tree import (
    MoveError,
    child_pose,
    chord_length,
    next_since,
    replay_moves,
    sensed_bits,
    tree_params,
    turn_allowed,
)


def test_children_follow_the_formulas():
    dpsi, r = 0.3, 2.0
    c = chord_length(r, dpsi)
    assert c == pytest.approx(r * math.sqrt(2 * (1 - math.cos(dpsi))))
    x, y, psi = 1.0, -2.0, 0.7
    t = tree_params(Scenario(targets=((0.0, 0.0),), start=Pose(0, 0, 0), step=dpsi, turn_radius=r))
    assert t.chord == c and t.ds == dpsi * r and (t.drift_x, t.drift_y) == (0.0, 0.0)
    lx, ly, lp = child_pose(x, y, psi, 0, t)
    assert (lx, ly, lp) == (x + c * math.sin(psi - dpsi / 2), y + c * math.cos(psi - dpsi / 2), psi - dpsi)
    sx, sy, sp = child_pose(x, y, psi, 1, t)
    assert (sx, sy, sp) == (x + dpsi * r * math.sin(psi), y + dpsi * r * math.cos(psi), psi)
    rx, ry, rp = child_pose(x, y, psi, 2, t)
    assert (rx, ry, rp) == (x + c * math.sin(psi + dpsi / 2), y + c * math.cos(psi + dpsi / 2), psi + dpsi)


def test_right_turns_close_a_clockwise_circle_of_the_turn_radius():
    # 2 pi / dpsi right turns from heading North bring the vehicle back; the centre is R to the East
    n = 40
    dpsi = 2 * math.pi / n
    scn = Scenario(targets=((5.0, 5.0),), start=Pose(0.0, 0.0, 0.0), step=dpsi, turn_radius=3.0, lookback=0)
    rp = replay_moves(scn, "R" * n)
    assert np.allclose(rp.poses[-1, :2], [0.0, 0.0], atol=1e-12)
    assert rp.poses[-1, 2] == pytest.approx(2 * math.pi)
    assert np.allclose(np.hypot(rp.poses[:, 0] - 3.0, rp.poses[:, 1]), 3.0)


def test_lookback_rule():
    # n = 2: after an R, L is forbidden for two moves
    assert not turn_allowed(0, 2, 0, 2)  # last move R
    sl, sr = next_since(2, 2, 2, 2)
    assert (sl, sr) == (2, 0)
    sl, sr = next_since(1, sl, sr, 2)
    assert not turn_allowed(0, sl, sr, 2)
    sl, sr = next_since(1, sl, sr, 2)
    assert turn_allowed(0, sl, sr, 2)
    assert turn_allowed(0, 0, 0, 0) and turn_allowed(2, 0, 0, 0)  # full tree
    scn = Scenario(targets=((0.0, 1.0),), start=Pose(0, 0, 0), step=0.2, lookback=2)
    with pytest.raises(MoveError):
        replay_moves(scn, "RSL")
    replay_moves(scn, "RSSL")
    with pytest.raises(MoveError):
        replay_moves(scn, "RX")


def test_node_counts_for_30_levels_match_planner_md():
    # docs/PLANNER.md: root included, n=0 3.09e14, n=1 6.27e11, n=2 5.17e10
    assert sum(_level_counts(0, 30)) == (3**31 - 1) // 2
    assert sum(_level_counts(0, 30)) == pytest.approx(3.09e14, rel=5e-3)
    assert sum(_level_counts(1, 30)) == pytest.approx(6.27e11, rel=5e-3)
    assert sum(_level_counts(2, 30)) == pytest.approx(5.17e10, rel=5e-3)


def test_sensing_rectangle_and_eps():
    tx = np.array([0.0, 0.25, 0.0, 0.6 + 2e-9, 0.0])
    ty = np.array([0.6, 0.0, -0.6 - 0.5e-9, 0.0, 0.6 + 2e-9])
    bits = sensed_bits(0.0, 0.0, 0.0, tx, ty, 0.6, 0.25, 1e-9)
    # heading North: along = dy, cross = dx
    assert bits == 0b00111
    # heading East (pi/2): along = dx, so the target 0.6 East is now on the edge (beyond eps: no)
    bits = sensed_bits(0.0, 0.0, math.pi / 2, tx, ty, 0.6, 0.25, 1e-9)
    assert not (bits >> 3) & 1
    assert (bits >> 1) & 1


def test_root_sensing_counts():
    scn = Scenario(targets=((0.0, 0.1),), start=Pose(0, 0, 0), step=0.2, footprint=Footprint(1.2, 0.5))
    assert replay_moves(scn, "").first_sensed_depth == (0,)
