"""The discrete-step tree: child formulas (with wind), the footprint sensing test and the look-back rule.

This module is the single home of those facts (docs/PLANNER.md, "The tree" and "Sensing").
Every function here is plain Python and needs no compiler: the plain-Python reference search, the
path checker, plots, the mission layer and telemetry replay call them directly, and the compiled
kernels (:mod:`lrta_mav.planner.kernels`) compile these very functions (numba), so nothing is
written twice.

Frame: ``x`` East, ``y`` North, heading ``psi`` clockwise from North [rad]; a right turn
increases ``psi``. Moves are coded ``0 = L``, ``1 = S``, ``2 = R`` (the child order).

Wind: every move is an equal-*air*-time primitive. Its air-relative displacement is the chord
(turns) or ``dS`` (straight); over the move's air time the air mass carries the vehicle by
``dS * w`` (``w`` the wind velocity over the airspeed, East and North), so the ground position of a
child is the parent's plus the air displacement plus that drift. Headings are *air* headings (the
body-fixed footprint turns with them; in wind the aircraft crabs), positions are *ground*
positions; the sensing test uses both. With ``w = 0`` the formulas are exactly the still-air ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

    from lrta_mav.planner.scenario import Scenario

MOVE_L = 0
MOVE_S = 1
MOVE_R = 2
#: The letter of each move code, in the child order (index = code).
MOVE_LETTERS = "LSR"

#: Sensing tolerance in turn-radius units (eps = 1e-9 R_t).
SENSE_EPS = 1e-9


class TreeParams(NamedTuple):
    """Derived constants of one scenario's tree (a record the compiled kernels take as one argument).

    Lengths are in the scenario's unit (that of ``turn_radius``).

    Attributes
    ----------
    tx, ty : numpy.ndarray of float64
        Target coordinates, East / North.
    dpsi : float
        Heading change of a turn primitive [rad].
    chord : float
        Air-relative displacement of a turn primitive, ``R_t sqrt(2 (1 - cos dpsi))``.
    ds : float
        Arc length of every primitive, ``dpsi R_t`` (its air distance; the cost of a move).
    half_length, half_width : float
        Half the footprint's extent along and across the heading.
    eps : float
        Sensing tolerance, ``1e-9 R_t``.
    lookback : int
        Look-back ``n``.
    all_bits : int
        Bit mask of every target.
    drift_x, drift_y : float
        Ground drift of the wind during one move, ``dS * w`` (East, North); 0 in still air.
    turn_radius : float
        ``R_t``.
    """

    tx: np.ndarray
    ty: np.ndarray
    dpsi: float
    chord: float
    ds: float
    half_length: float
    half_width: float
    eps: float
    lookback: int
    all_bits: int
    drift_x: float
    drift_y: float
    turn_radius: float


def chord_length(turn_radius: float, dpsi: float) -> float:
    """Chord of a turn primitive: ``c = R_t sqrt(2 (1 - cos dpsi))`` [length units]."""
    return turn_radius * math.sqrt(2.0 * (1.0 - math.cos(dpsi)))


def move_angle(psi: float, move: int, tree: TreeParams) -> float:
    """Direction of a move's air displacement: ``psi - dpsi/2`` (L), ``psi`` (S), ``psi + dpsi/2`` (R) [rad]."""
    if move == 0:
        return psi - 0.5 * tree.dpsi
    if move == 2:
        return psi + 0.5 * tree.dpsi
    return psi


def child_pose_sc(x: float, y: float, psi: float, move: int, tree: TreeParams, sa: float,
                  ca: float) -> tuple[float, float, float]:
    """:func:`child_pose` given ``sa, ca``, the sine and cosine of :func:`move_angle` (the kernels cache them)."""
    if move == 0:
        return x + tree.chord * sa + tree.drift_x, y + tree.chord * ca + tree.drift_y, psi - tree.dpsi
    if move == 2:
        return x + tree.chord * sa + tree.drift_x, y + tree.chord * ca + tree.drift_y, psi + tree.dpsi
    return x + tree.ds * sa + tree.drift_x, y + tree.ds * ca + tree.drift_y, psi


def child_pose(x: float, y: float, psi: float, move: int, tree: TreeParams) -> tuple[float, float, float]:
    """Pose of the child reached by ``move`` (0 L, 1 S, 2 R) from ``(x, y, psi)``.

    L: ``x += c sin(psi - dpsi/2) + drift_x``, ``y += c cos(psi - dpsi/2) + drift_y``,
    ``psi -= dpsi``; S: ``x += dS sin psi + drift_x``, ``y += dS cos psi + drift_y``; R as L with
    ``+dpsi``. Double precision, ``psi`` kept unwrapped. Adding a zero drift changes no value.
    """
    a = move_angle(psi, move, tree)
    return child_pose_sc(x, y, psi, move, tree, math.sin(a), math.cos(a))


def sensed_mask(x: float, y: float, s: float, c: float, tx: np.ndarray, ty: np.ndarray, half_length: float,
                half_width: float, eps: float, known: int) -> int:
    """Bit mask of the targets not in ``known`` in the footprint at ``(x, y)``, heading ``psi`` (sin ``s``, cos ``c``).

    The sensing test (its one home): a target is sensed when ``|along| <= length/2 + eps`` and
    ``|cross| <= width/2 + eps`` with ``dx = tx - x``, ``dy = ty - y``,
    ``along = dx sin psi + dy cos psi`` and ``cross = dx cos psi - dy sin psi``. Targets in ``known``
    (already sensed) are skipped, so ``known | sensed_mask(..., known)`` is the cumulative set.
    """
    bits = 0
    hl = half_length + eps
    hw = half_width + eps
    for i in range(tx.shape[0]):
        if (known >> i) & 1:
            continue
        dx = tx[i] - x
        dy = ty[i] - y
        along = dx * s + dy * c
        cross = dx * c - dy * s
        if abs(along) <= hl and abs(cross) <= hw:
            bits |= 1 << i
    return bits


def sensed_bits_sc(x: float, y: float, s: float, c: float, tx: np.ndarray, ty: np.ndarray,
                   half_length: float, half_width: float, eps: float) -> int:
    """Bit mask of the targets inside the footprint at ``(x, y)``, heading given by ``s = sin psi``, ``c = cos psi``.

    See :func:`sensed_mask` for the test.
    """
    return sensed_mask(x, y, s, c, tx, ty, half_length, half_width, eps, 0)


def sensed_bits(x: float, y: float, psi: float, tx: np.ndarray, ty: np.ndarray,
                half_length: float, half_width: float, eps: float) -> int:
    """Bit mask of the targets inside the footprint at pose ``(x, y, psi)`` (see :func:`sensed_mask`)."""
    return sensed_mask(x, y, math.sin(psi), math.cos(psi), tx, ty, half_length, half_width, eps, 0)


def sense(tree: TreeParams, x: float, y: float, s: float, c: float) -> int:
    """The targets of ``tree`` inside its footprint at ``(x, y)`` (see :func:`sensed_mask`)."""
    return sensed_mask(x, y, s, c, tree.tx, tree.ty, tree.half_length, tree.half_width, tree.eps, 0)


def sense_new(tree: TreeParams, x: float, y: float, s: float, c: float, known: int) -> int:
    """:func:`sense` for the targets not in ``known`` only (``known | sense_new(...) == known | sense(...)``)."""
    return sensed_mask(x, y, s, c, tree.tx, tree.ty, tree.half_length, tree.half_width, tree.eps, known)


def senses_all(tree: TreeParams, x: float, y: float, s: float, c: float, need: int) -> bool:
    """Whether every target of ``need`` is inside the footprint (``sense(...) & need == need``).

    The sensing test of :func:`sensed_mask`, stopping at the first target of ``need`` outside.
    """
    hl = tree.half_length + tree.eps
    hw = tree.half_width + tree.eps
    tx = tree.tx
    ty = tree.ty
    for i in range(tx.shape[0]):
        if (need >> i) & 1:
            dx = tx[i] - x
            dy = ty[i] - y
            along = dx * s + dy * c
            cross = dx * c - dy * s
            if not (abs(along) <= hl and abs(cross) <= hw):
                return False
    return True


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


def next_since(move: int, since_left: int, since_right: int, lookback: int) -> tuple[int, int]:
    """Update the moves-since-last-turn counters after ``move`` (capped at ``lookback``)."""
    sl = 0 if move == 0 else min(since_left + 1, lookback)
    sr = 0 if move == 2 else min(since_right + 1, lookback)
    return sl, sr


def tree_params(scenario: Scenario) -> TreeParams:
    """The tree constants of ``scenario`` (chord, ``dS``, half footprint, eps scaled by ``R_t``, wind drift)."""
    tx = np.array([t[0] for t in scenario.targets], dtype=np.float64)
    ty = np.array([t[1] for t in scenario.targets], dtype=np.float64)
    ds = float(scenario.ds)
    return TreeParams(
        tx=tx, ty=ty, dpsi=float(scenario.step), chord=float(chord_length(scenario.turn_radius, scenario.step)),
        ds=ds, half_length=float(scenario.footprint.length / 2.0),
        half_width=float(scenario.footprint.width / 2.0), eps=float(SENSE_EPS * scenario.turn_radius),
        lookback=int(scenario.effective_lookback), all_bits=int((1 << len(scenario.targets)) - 1),
        drift_x=float(ds * scenario.wind[0]), drift_y=float(ds * scenario.wind[1]),
        turn_radius=float(scenario.turn_radius))


def unit_tree(dpsi: float, length: float, width: float, lookback: int) -> TreeParams:
    """The still-air tree of ``R_t = 1`` with no targets (the first-sensing table's canonical tree)."""
    empty = np.zeros(0, dtype=np.float64)
    return TreeParams(tx=empty, ty=empty, dpsi=float(dpsi), chord=float(chord_length(1.0, dpsi)),
                      ds=float(dpsi), half_length=float(length / 2.0), half_width=float(width / 2.0),
                      eps=float(SENSE_EPS), lookback=int(lookback), all_bits=0, drift_x=0.0, drift_y=0.0,
                      turn_radius=1.0)


class MoveError(ValueError):
    """A move string is not a valid branch of the tree (bad letter or look-back broken)."""


def encode_moves(moves: str) -> list[int]:
    """``'LSR'`` -> ``[0, 1, 2]``; raises :class:`MoveError` on any other letter."""
    out = []
    for i, m in enumerate(moves):
        k = MOVE_LETTERS.find(m)
        if k < 0:
            raise MoveError(f"move {i + 1} is {m!r}, not L, S or R")
        out.append(k)
    return out


def decode_moves(codes: Sequence[int] | np.ndarray) -> str:
    """``[0, 1, 2]`` -> ``'LSR'``."""
    return "".join(MOVE_LETTERS[int(m)] for m in codes)


@dataclass(frozen=True)
class Replay:
    """A branch replayed from its moves.

    Attributes
    ----------
    poses : numpy.ndarray, shape (k + 1, 3)
        ``x, y, psi`` at every node from the root (row 0) to the end (ground position, air heading).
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


def replay_moves(scenario: Scenario, moves: str) -> Replay:
    """Replay ``moves`` from the start pose with the tree formulas and the sensing test.

    Raises
    ------
    MoveError
        A letter is not L/S/R, or a turn breaks the look-back rule.
    """
    t = tree_params(scenario)
    codes = encode_moves(moves)
    k = len(codes)
    poses = np.empty((k + 1, 3))
    sensed = np.zeros(k + 1, dtype=np.int64)
    x, y, psi = scenario.start.x, scenario.start.y, scenario.start.heading
    lb = t.lookback
    sl, sr = lb, lb
    poses[0] = (x, y, psi)
    sensed[0] = sense(t, x, y, math.sin(psi), math.cos(psi))
    for d, m in enumerate(codes, start=1):
        if not turn_allowed(m, sl, sr, lb):
            raise MoveError(f"move {d} ({MOVE_LETTERS[m]}) breaks look-back {lb}")
        x, y, psi = child_pose(x, y, psi, m, t)
        sl, sr = next_since(m, sl, sr, lb)
        poses[d] = (x, y, psi)
        sensed[d] = sense(t, x, y, math.sin(psi), math.cos(psi))
    first: list[int | None] = [None] * scenario.n_targets
    for d in range(k + 1):
        b = int(sensed[d])
        for i in range(scenario.n_targets):
            if first[i] is None and (b >> i) & 1:
                first[i] = d
    return Replay(poses=poses, sensed=sensed, first_sensed_depth=tuple(first))


def move_track(tree: TreeParams, x: float, y: float, psi: float, move: int,
               fractions: Sequence[float] | np.ndarray) -> np.ndarray:
    """Ground track of one move from pose ``(x, y, psi)``, sampled at ``fractions`` of its air time.

    At fraction ``f`` of a turn the aircraft has turned ``a = f dpsi`` on the air-relative circle
    of radius ``R_t`` (air displacement ``2 R_t sin(a/2)`` along ``psi -+ a/2``), of a straight it
    has flown ``f dS``; the ground position adds the wind's drift ``f dS w``. On a turn in wind the
    ground track is therefore a trochoid arc, not a circle. ``f = 0`` returns the pose itself and
    ``f = 1`` exactly :func:`child_pose` (the node the tree holds).

    Parameters
    ----------
    tree : TreeParams
        The scenario's tree (:func:`tree_params`).
    x, y, psi : float
        Start pose of the move (ground position, air heading) [length units, rad].
    move : int
        0 L, 1 S, 2 R.
    fractions : sequence of float
        Fractions of the move in [0, 1].

    Returns
    -------
    numpy.ndarray, shape (len(fractions), 3)
        ``x, y, psi`` (ground position, air heading) at each fraction.

    Raises
    ------
    ValueError
        A fraction outside [0, 1] or a move code other than 0, 1, 2.
    """
    if move not in (MOVE_L, MOVE_S, MOVE_R):
        raise ValueError(f"move code must be 0 (L), 1 (S) or 2 (R), not {move!r}")
    f = np.asarray(fractions, dtype=np.float64)
    if f.size and (not np.all(np.isfinite(f)) or f.min() < 0.0 or f.max() > 1.0):
        raise ValueError("fractions must lie in [0, 1]")
    out = np.empty((f.size, 3))
    end = child_pose(x, y, psi, move, tree)
    sign = -1.0 if move == MOVE_L else 1.0
    for k, fk in enumerate(f.tolist()):
        if fk == 0.0:
            out[k] = (x, y, psi)
            continue
        if fk == 1.0:
            out[k] = end
            continue
        if move == MOVE_S:
            ax, ay, p = fk * tree.ds * math.sin(psi), fk * tree.ds * math.cos(psi), psi
        else:
            a = fk * tree.dpsi
            c = 2.0 * tree.turn_radius * math.sin(0.5 * a)
            mid = psi + sign * 0.5 * a
            ax, ay, p = c * math.sin(mid), c * math.cos(mid), psi + sign * a
        out[k] = (x + ax + fk * tree.drift_x, y + ay + fk * tree.drift_y, p)
    return out


def ground_track(scenario: Scenario, moves: str, samples_per_move: int = 8) -> np.ndarray:
    """The whole branch's ground track: every node, and ``samples_per_move - 1`` points inside each move.

    Returns
    -------
    numpy.ndarray, shape (len(moves) * samples_per_move + 1, 3)
        ``x, y, psi`` (ground position, air heading); rows ``k * samples_per_move`` are exactly the
        nodes of :func:`replay_moves`.

    Raises
    ------
    MoveError
        A bad letter or a look-back violation.
    ValueError
        ``samples_per_move < 1``.
    """
    if samples_per_move < 1:
        raise ValueError("samples_per_move must be at least 1")
    rp = replay_moves(scenario, moves)
    t = tree_params(scenario)
    fr = np.arange(1, samples_per_move) / samples_per_move
    rows = [rp.poses[:1]]
    for d, m in enumerate(encode_moves(moves)):
        x, y, psi = rp.poses[d]
        if fr.size:
            rows.append(move_track(t, float(x), float(y), float(psi), m, fr))
        rows.append(rp.poses[d + 1:d + 2])
    return np.concatenate(rows, axis=0)
