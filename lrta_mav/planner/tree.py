"""The discrete-step tree: child formulas, the footprint sensing test and the look-back rule.

This module is the single source of truth for those three facts (PLANNER.md, "The
discrete-step tree" and "Sensing"). Each primitive is written once, compiled with numba
(``cache=True``) and called both from compiled searches and from plain Python (the reference
search, the path checker, plots, the mission layer, telemetry replay, usually through
:func:`replay_moves`). ``NUMBA_DISABLE_JIT=1`` runs them as plain Python.

Frame: ``x`` East, ``y`` North, heading ``psi`` clockwise from North [rad]; a right turn
increases ``psi``. Moves are coded ``0 = L``, ``1 = S``, ``2 = R`` (the child order).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from lrta_mav.planner.scenario import Scenario

MOVE_L = 0
MOVE_S = 1
MOVE_R = 2
MOVE_LETTERS = "LSR"

#: Sensing tolerance in turn-radius units (PLANNER.md: eps = 1e-9 R_t).
SENSE_EPS = 1e-9


@njit(cache=True)
def chord_length(turn_radius: float, dpsi: float) -> float:
    """Chord of a turn primitive: ``c = R_t sqrt(2 (1 - cos dpsi))`` [length units]."""
    return turn_radius * math.sqrt(2.0 * (1.0 - math.cos(dpsi)))


@njit(cache=True)
def child_pose(x: float, y: float, psi: float, move: int, dpsi: float, chord: float,
               ds: float) -> tuple[float, float, float]:
    """Pose of the child reached by ``move`` (0 L, 1 S, 2 R) from ``(x, y, psi)``.

    Exactly the formulas of PLANNER.md in double precision; ``psi`` is kept unwrapped.
    """
    if move == 0:
        a = psi - 0.5 * dpsi
        return x + chord * math.sin(a), y + chord * math.cos(a), psi - dpsi
    if move == 2:
        a = psi + 0.5 * dpsi
        return x + chord * math.sin(a), y + chord * math.cos(a), psi + dpsi
    return x + ds * math.sin(psi), y + ds * math.cos(psi), psi


@njit(cache=True)
def sensed_bits_sc(x: float, y: float, s: float, c: float, tx: np.ndarray, ty: np.ndarray,
                half_length: float, half_width: float, eps: float) -> int:
    """Bit mask of the targets inside the footprint at ``(x, y)``, heading given by ``s = sin psi``, ``c = cos psi``.

    A target is sensed when ``|along| <= length/2 + eps`` and ``|cross| <= width/2 + eps`` with
    ``along = dx sin psi + dy cos psi`` and ``cross = dx cos psi - dy sin psi``.
    """
    bits = 0
    hl = half_length + eps
    hw = half_width + eps
    for i in range(tx.shape[0]):
        dx = tx[i] - x
        dy = ty[i] - y
        along = dx * s + dy * c
        cross = dx * c - dy * s
        if abs(along) <= hl and abs(cross) <= hw:
            bits |= 1 << i
    return bits


@njit(cache=True)
def sensed_bits(x: float, y: float, psi: float, tx: np.ndarray, ty: np.ndarray,
                half_length: float, half_width: float, eps: float) -> int:
    """Bit mask of the targets inside the footprint at pose ``(x, y, psi)`` (see :func:`sensed_bits_sc`)."""
    return sensed_bits_sc(x, y, math.sin(psi), math.cos(psi), tx, ty, half_length, half_width, eps)


@njit(cache=True)
def turn_allowed(move: int, since_left: int, since_right: int, lookback: int) -> bool:
    """Look-back rule: a turn is allowed only if none of the last ``lookback`` moves turned the other way.

    ``since_left`` / ``since_right`` count the moves made since the last L / R on the path
    (``lookback`` or more when there was none within reach, as at the root).
    """
    if move == 0:
        return since_right >= lookback
    if move == 2:
        return since_left >= lookback
    return True


@njit(cache=True)
def next_since(move: int, since_left: int, since_right: int, lookback: int) -> tuple[int, int]:
    """Update the moves-since-last-turn counters after ``move`` (capped at ``lookback``)."""
    sl = 0 if move == 0 else min(since_left + 1, lookback)
    sr = 0 if move == 2 else min(since_right + 1, lookback)
    return sl, sr




@dataclass(frozen=True)
class TreeGeometry:
    """Derived constants of a scenario's tree, in the scenario's length unit."""

    dpsi: float
    ds: float
    chord: float
    half_length: float
    half_width: float
    eps: float
    lookback: int
    tx: np.ndarray
    ty: np.ndarray

    @property
    def all_bits(self) -> int:
        return (1 << self.tx.shape[0]) - 1


def geometry(scenario: Scenario) -> TreeGeometry:
    """Constants of ``scenario``'s tree (chord, ``dS``, half footprint, eps scaled by ``R_t``)."""
    tx = np.array([t[0] for t in scenario.targets], dtype=np.float64)
    ty = np.array([t[1] for t in scenario.targets], dtype=np.float64)
    return TreeGeometry(
        dpsi=scenario.step, ds=scenario.ds, chord=chord_length(scenario.turn_radius, scenario.step),
        half_length=scenario.footprint.length / 2.0, half_width=scenario.footprint.width / 2.0,
        eps=SENSE_EPS * scenario.turn_radius, lookback=scenario.effective_lookback, tx=tx, ty=ty)


class MoveError(ValueError):
    """A move string is not a valid branch of the tree (bad letter or look-back broken)."""


@dataclass(frozen=True)
class Replay:
    """A branch replayed from its moves.

    Attributes
    ----------
    poses : numpy.ndarray, shape (k + 1, 3)
        ``x, y, psi`` at every node from the root (row 0) to the end.
    sensed : numpy.ndarray of int64, shape (k + 1,)
        Bit mask of the targets sensed at each node itself (not cumulative).
    first_sensed_depth : tuple of (int or None)
        Depth at which each target is first sensed, ``None`` if never.
    """

    poses: np.ndarray
    sensed: np.ndarray
    first_sensed_depth: tuple[int | None, ...]

    @property
    def all_sensed(self) -> bool:
        return all(d is not None for d in self.first_sensed_depth)

    @property
    def order(self) -> tuple[int, ...]:
        """Targets in the order first sensed (ties by index)."""
        seen = [(d, i) for i, d in enumerate(self.first_sensed_depth) if d is not None]
        return tuple(i for _, i in sorted(seen))


def encode_moves(moves: str) -> list[int]:
    """``'LSR'`` -> ``[0, 1, 2]``; raises :class:`MoveError` on any other letter."""
    out = []
    for i, m in enumerate(moves):
        k = MOVE_LETTERS.find(m)
        if k < 0:
            raise MoveError(f"move {i + 1} is {m!r}, not L, S or R")
        out.append(k)
    return out


def replay_moves(scenario: Scenario, moves: str) -> Replay:
    """Replay ``moves`` from the start pose with the tree formulas and the sensing test.

    Raises
    ------
    MoveError
        A letter is not L/S/R, or a turn breaks the look-back rule.
    """
    g = geometry(scenario)
    codes = encode_moves(moves)
    k = len(codes)
    poses = np.empty((k + 1, 3))
    sensed = np.zeros(k + 1, dtype=np.int64)
    x, y, psi = scenario.start.x, scenario.start.y, scenario.start.heading
    lb = g.lookback
    sl, sr = lb, lb
    poses[0] = (x, y, psi)
    sensed[0] = sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    for d, m in enumerate(codes, start=1):
        if not turn_allowed(m, sl, sr, lb):
            raise MoveError(f"move {d} ({MOVE_LETTERS[m]}) breaks look-back {lb}")
        x, y, psi = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
        sl, sr = next_since(m, sl, sr, lb)
        poses[d] = (x, y, psi)
        sensed[d] = sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    first: list[int | None] = [None] * scenario.n_targets
    for d in range(k + 1):
        b = int(sensed[d])
        for i in range(scenario.n_targets):
            if first[i] is None and (b >> i) & 1:
                first[i] = d
    return Replay(poses=poses, sensed=sensed, first_sensed_depth=tuple(first))
