"""Initial heuristics: lower bounds on the remaining number of moves to sense every unsensed target.

All heuristics here return whole moves (steps of ``dS``): the remaining path of a branch is a
whole number of moves, so rounding an admissible length bound up to whole moves keeps it
admissible and makes it stronger.

Names and status (PLANNER.md, "Heuristics"):

``zero``
    0 everywhere (admissible, useless; for tests).
``paper-max``
    The paper's first heuristic ``max_i |d_i| - width/2``. **Not always admissible** with the
    paper's footprint; kept to reproduce the paper.
``paper``
    The paper's second heuristic ``min_i |d_i| + max_j |t_j| - 1.5 width - 3 dS`` (the one the
    paper's LRTA* uses). **Not always admissible**; kept to reproduce the paper.
``reach``
    ``max_i (|d_i| - rho)`` over unsensed targets, ``rho`` the footprint reach: admissible.
``mhp``
    Multi-target bound: the larger of ``reach`` and ``min_i [F_i + HP(U, i)]``, with ``F_i`` the
    moves needed to come within ``rho`` of target ``i`` and ``HP(U, i)`` a minimum Hamiltonian path
    over the unsensed set ``U`` starting at ``i`` with edge weights
    ``ceil(max(0, |t_i - t_j| - 2 rho) / dS)`` (precomputed for every subset). Admissible.
``mhp-reach`` (the default)
    ``mhp`` with ``F_i`` also bounded by the first-sensing table of the tree
    (:mod:`lrta_mav.planner.reach`): a lower bound on the moves any branch of the tree needs
    before its footprint can contain a point of the target's cell, in the vehicle's own frame,
    exact (to the cell) up to the enumerated depth ``K`` and extended past it by frontier passes
    (proof in :func:`lrta_mav.planner.reach.build_table`). This accounts for the turn radius and
    look-back (a target close behind or beside needs a loop). Admissible.

The evaluation functions are compiled with numba and callable from plain Python too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from lrta_mav.planner.scenario import Scenario

HEURISTICS = ("zero", "paper-max", "paper", "reach", "mhp", "mhp-reach")
ADMISSIBLE = ("zero", "reach", "mhp", "mhp-reach")
DEFAULT_HEURISTIC = "mhp-reach"

H_ZERO, H_PAPER_MAX, H_PAPER, H_REACH, H_MHP, H_MHP_REACH = range(6)

#: Slack when rounding a length bound up to whole moves, so float noise never overshoots.
ROUND_SLACK = 1e-7


def heuristic_code(name: str) -> int:
    """Numeric code of a heuristic name; raises ``ValueError`` for an unknown one."""
    try:
        return HEURISTICS.index(name)
    except ValueError:
        raise ValueError(f"unknown heuristic {name!r}; choose one of {', '.join(HEURISTICS)}") from None


def moves_for(length: float, ds: float) -> int:
    """Fewest whole moves whose total length is at least ``length`` (0 for negative)."""
    if length <= 0.0:
        return 0
    return int(math.ceil(length / ds - ROUND_SLACK))


@dataclass(frozen=True)
class HeuristicData:
    """Precomputed arrays of one scenario's heuristic (all lengths in scenario units).

    Attributes
    ----------
    code : int
        Heuristic code (index into :data:`HEURISTICS`).
    tx, ty : numpy.ndarray
        Target coordinates.
    ds, rho, width : float
        Move length, footprint reach, footprint width.
    hp : numpy.ndarray of int32, shape (2**n, n)
        ``hp[U, i]``: fewest moves of a Hamiltonian path over ``U`` starting at ``i`` (``i`` in ``U``).
    table : numpy.ndarray of int32, shape (na, nc)
        First-sensing table in the vehicle frame (along, cross) (``mhp-reach`` only; 1x1 else).
    table_origin, table_cell : float
        Along/cross coordinate of the table's first cell edge and the cell size.
    table_cap : int
        Value standing for "more than the table's depth" (``K + 1``).
    """

    code: int
    tx: np.ndarray
    ty: np.ndarray
    ds: float
    rho: float
    width: float
    hp: np.ndarray
    table: np.ndarray
    table_origin: float
    table_cell: float
    table_cap: int


def hamiltonian_table(weights: np.ndarray) -> np.ndarray:
    """``hp[U, i]``: minimum total weight of a path that starts at ``i`` and visits all of ``U``.

    Parameters
    ----------
    weights : numpy.ndarray of int, shape (n, n)
        Symmetric edge weights [moves].
    """
    n = weights.shape[0]
    big = np.int32(1 << 29)
    hp = np.full((1 << n, n), big, dtype=np.int32)
    _hamiltonian_fill(weights.astype(np.int32), hp)
    return hp


@njit(cache=True)
def _hamiltonian_fill(w: np.ndarray, hp: np.ndarray) -> None:
    n = w.shape[0]
    for mask in range(1, 1 << n):
        for i in range(n):
            if not (mask >> i) & 1:
                continue
            rest = mask & ~(1 << i)
            if rest == 0:
                hp[mask, i] = 0
                continue
            best = hp[mask, i]
            for j in range(n):
                if (rest >> j) & 1:
                    v = w[i, j] + hp[rest, j]
                    if v < best:
                        best = v
            hp[mask, i] = best


def prepare(scenario: Scenario, name: str = DEFAULT_HEURISTIC) -> HeuristicData:
    """Precompute the heuristic ``name`` for ``scenario``."""
    code = heuristic_code(name)
    tx = np.array([t[0] for t in scenario.targets], dtype=np.float64)
    ty = np.array([t[1] for t in scenario.targets], dtype=np.float64)
    n = tx.shape[0]
    ds = scenario.ds
    rho = scenario.footprint.reach
    w = np.zeros((n, n), dtype=np.int32)
    for i in range(n):
        for j in range(n):
            if i != j:
                w[i, j] = moves_for(math.hypot(tx[i] - tx[j], ty[i] - ty[j]) - 2.0 * rho, ds)
    hp = hamiltonian_table(w) if code in (H_MHP, H_MHP_REACH) else np.zeros((1, 1), dtype=np.int32)
    table = np.zeros((1, 1), dtype=np.int32)
    origin, cell, cap = 0.0, 1.0, 0
    if code == H_MHP_REACH:
        from lrta_mav.planner.reach import first_sensing_table

        tab = first_sensing_table(scenario.step, scenario.footprint.length / scenario.turn_radius,
                                  scenario.footprint.width / scenario.turn_radius,
                                  scenario.effective_lookback)
        table = tab.table
        origin = tab.origin * scenario.turn_radius
        cell = tab.cell * scenario.turn_radius
        cap = tab.cap
    return HeuristicData(code=code, tx=tx, ty=ty, ds=ds, rho=rho, width=scenario.footprint.width,
                         hp=hp, table=table, table_origin=origin, table_cell=cell, table_cap=cap)


@njit(cache=True)
def first_leg(dx: float, dy: float, psi: float, ds: float, rho: float, table: np.ndarray,
              origin: float, cell: float, cap: int, use_table: bool) -> int:
    """Fewest moves before a target at offset ``(dx, dy)`` from a vehicle with heading ``psi`` can be sensed."""
    return _first_leg_sc(dx, dy, math.sin(psi), math.cos(psi), ds, rho, table, origin, cell, cap,
                         use_table)


@njit(cache=True)
def _first_leg_sc(dx: float, dy: float, s: float, c: float, ds: float, rho: float, table: np.ndarray,
                  origin: float, cell: float, cap: int, use_table: bool) -> int:
    """:func:`first_leg` with the heading given by its sine ``s`` and cosine ``c``."""
    d = math.sqrt(dx * dx + dy * dy)
    f = 0
    if d > rho:
        f = int(math.ceil((d - rho) / ds - ROUND_SLACK))
    if use_table:
        along = dx * s + dy * c
        cross = dx * c - dy * s
        ia = int(math.floor((along - origin) / cell))
        ic = int(math.floor((cross - origin) / cell))
        n = table.shape[0]
        if 0 <= ia < n and 0 <= ic < n:
            t = table[ia, ic]
            if t > f:
                f = t
        elif cap > f:
            f = cap
    return f


@njit(cache=True)
def h_moves(code: int, x: float, y: float, psi: float, unsensed: int, tx: np.ndarray, ty: np.ndarray,
            ds: float, rho: float, width: float, hp: np.ndarray, table: np.ndarray, origin: float,
            cell: float, cap: int) -> int:
    """Initial heuristic [moves] at pose ``(x, y, psi)`` with ``unsensed`` targets (bit mask) left."""
    return h_moves_sc(code, x, y, math.sin(psi), math.cos(psi), unsensed, tx, ty, ds, rho, width, hp, table,
                      origin, cell, cap)


@njit(cache=True)
def h_moves_sc(code: int, x: float, y: float, s: float, c: float, unsensed: int, tx: np.ndarray,
               ty: np.ndarray, ds: float, rho: float, width: float, hp: np.ndarray, table: np.ndarray,
               origin: float, cell: float, cap: int) -> int:
    """:func:`h_moves` with the heading given by ``s = sin psi``, ``c = cos psi`` (shared with sensing)."""
    if unsensed == 0 or code == 0:
        return 0
    n = tx.shape[0]
    if code == 1 or code == 2:
        dmin = 1e300
        dmax = 0.0
        imin = 0
        for i in range(n):
            if (unsensed >> i) & 1:
                d = math.sqrt((tx[i] - x) ** 2 + (ty[i] - y) ** 2)
                if d > dmax:
                    dmax = d
                if d < dmin:
                    dmin = d
                    imin = i
        if code == 1:
            v = dmax - 0.5 * width
        else:
            far = 0.0
            for j in range(n):
                if (unsensed >> j) & 1:
                    d = math.sqrt((tx[j] - tx[imin]) ** 2 + (ty[j] - ty[imin]) ** 2)
                    if d > far:
                        far = d
            v = dmin + far - 1.5 * width - 3.0 * ds
        if v <= 0.0:
            return 0
        return int(math.ceil(v / ds - ROUND_SLACK))
    use_table = code == 5
    best_max = 0
    best_path = 1 << 30
    for i in range(n):
        if (unsensed >> i) & 1:
            f = _first_leg_sc(tx[i] - x, ty[i] - y, s, c, ds, rho, table, origin, cell, cap, use_table)
            if f > best_max:
                best_max = f
            if code >= 4:
                v = f + hp[unsensed, i]
                if v < best_path:
                    best_path = v
    if code >= 4 and best_path > best_max:
        return best_path
    return best_max




def evaluate(data: HeuristicData, x: float, y: float, psi: float, unsensed: int) -> int:
    """Plain-Python evaluation of the prepared heuristic (for tests and the reference search)."""
    return h_moves(data.code, x, y, psi, unsensed, data.tx, data.ty, data.ds, data.rho, data.width,
                   data.hp, data.table, data.table_origin, data.table_cell, data.table_cap)
