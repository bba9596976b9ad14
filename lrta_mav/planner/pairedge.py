"""Heading-aware pair bounds between targets (the ``mhp-pair`` heuristic's tables; issue 13).

The ordering bound's edge ``i -> j`` treats the heading at the moment ``i`` is sensed as free, so
for targets closer than ``2 rho`` it is 0. But a branch that first senses ``i`` at move ``k`` has
turned at most ``k`` times ``dpsi`` from the node's heading. Tables built here bound, per ordered
pair of targets and per heading the vehicle may have when it senses ``i``, the moves until ``j``
can be sensed, and combine that with the heading range reachable in ``k >= F_i`` moves.

Construction (still air; in wind nothing here is used):

*E, the footprint-eroded first-sensing table.* A vehicle that senses ``t_i`` at pose
``(p, psi)`` has ``o = R(-psi) (t_i - p)`` in its footprint ``FP`` (vehicle frame: ``along``,
``cross``). Target ``t_j`` is then at ``R(-psi) (t_j - t_i) + o`` in its frame, and the branches
below that node are a subset of the history-free tree's, so the moves until ``j`` can be sensed are
at least ``T(R(-psi) (t_j - t_i) + o)`` with ``T`` the first-sensing table
(:mod:`lrta_mav.planner.reach`). Hence for ``d = R(-psi) (t_j - t_i)`` at least
``E(d) = min over o in FP of T(d + o)``. Per cell ``c`` of ``T``'s grid, ``E[c]`` is the minimum of
``T`` over every cell that ``c + FP`` can touch (the footprint's half sizes rounded up to whole
cells, plus one), so it is at most the true minimum for every point of ``c``. Outside the table
``T`` is its cap (``K + 1``, valid beyond the table's reach), so the table is padded with the cap
before the minimum is taken.

*G, per ordered pair and heading bin.* Headings are binned into ``NB`` equal bins ``[b beta,
b (beta + 1)]`` of ``[0, 2 pi)``. For heading ``psi`` in bin ``beta`` the point ``d(psi)`` runs over
an arc of radius ``|t_j - t_i|``; it is sampled at spacing at most one cell, so every point of the
arc is within half a cell (per coordinate) of a sample and lies in a cell adjacent to (or equal to)
that sample's cell. ``G[i, j, beta]`` is the minimum of ``E`` over the 3 x 3 cells around every
sample, and at least the free-heading edge ``ceil((|t_j - t_i| - 2 rho) / dS)``.

*P, per node heading bin and first leg.* From a node of heading ``psi0`` (in bin ``beta0``), a
branch that senses ``i`` first at move ``k`` has heading ``psi0 + m dpsi`` with ``|m| <= k``; if that
heading is in bin ``beta``, ``k dpsi`` is at least the circular distance between the bins less one
bin, so ``k >= tm(beta0, beta) = ceil(max(0, (circ(beta0, beta) - 1) b) / dpsi)``. With ``k >= F_i``
as well, ``j`` is sensed no earlier than ``P[i, j, beta0, F_i] = min over beta of [max(F_i,
tm(beta0, beta)) + G[i, j, beta]]``. For ``F_i >= FC`` (``FC >= max tm``) the value is ``F_i +
min G``, i.e. ``P[.., FC] + F_i - FC``.

Both orders of a pair are bounded so (``j`` sensed first is the other order; both at once has
``E = 0``), and ``j`` is never sensed before ``F_j``, so ``min(max(P_ij, F_j), max(P_ji, F_i))``
bounds the moves to sense both; the heuristic uses the hardest pair's value where it exceeds the
existing bound (:func:`lrta_mav.planner.hvalue.pair_part`).
"""

from __future__ import annotations

import math

import numpy as np

from lrta_mav.planner.hvalue import ROUND_SLACK

#: Heading bins per ``dpsi`` (bin width ``dpsi / BINS_PER_STEP``, rounded so that bins tile 2 pi).
BINS_PER_STEP = 4
#: Element type of the ``P`` table.
PAIR_DTYPE = np.int16


def _min_filter_1d(a: np.ndarray, half: int, axis: int) -> np.ndarray:
    """Minimum over the window ``[-half, half]`` along ``axis`` (``a`` already padded by ``half``)."""
    from numpy.lib.stride_tricks import sliding_window_view

    return sliding_window_view(a, 2 * half + 1, axis=axis).min(axis=-1)


def eroded_table(table: np.ndarray, cap: int, cell: float, half_length: float, half_width: float
                 ) -> tuple[np.ndarray, int]:
    """``E`` then its 3 x 3 minimum, on a grid padded by ``pad`` cells each side (returns ``(E3, pad)``).

    Lengths in the table's unit. ``E3[c + pad]`` bounds every point within one cell of cell ``c``.
    """
    ha = int(math.ceil(half_length / cell)) + 1 + 1  # footprint, one for the cell, one for the 3 x 3
    hc = int(math.ceil(half_width / cell)) + 1 + 1
    pad = max(ha, hc) + 1
    t = np.pad(np.asarray(table, dtype=np.int32), pad + max(ha, hc), constant_values=cap)
    e = _min_filter_1d(t, ha, 0)
    e = _min_filter_1d(e, hc, 1)
    # e now has shape (n + 2 pad + 2 max - 2 ha, ...); crop to n + 2 pad on each axis
    sa = max(ha, hc) - ha
    sc = max(ha, hc) - hc
    n = table.shape[0]
    e = e[sa:sa + n + 2 * pad, sc:sc + n + 2 * pad]
    return np.ascontiguousarray(e), pad


def pair_tables(tx: np.ndarray, ty: np.ndarray, dpsi: float, ds: float, rho: float,
                table: np.ndarray, origin: float, cell: float, cap: int, half_length: float, half_width: float
                ) -> tuple[np.ndarray, int, int]:
    """``(P, NB, FC)``: the pair table ``P[i, j, beta0, f]`` (``f`` up to ``FC``), bins and cap.

    Lengths in scenario units (``origin`` and ``cell`` of the first-sensing table scaled).
    """
    n = tx.shape[0]
    nb = int(math.ceil(2.0 * math.pi * BINS_PER_STEP / dpsi))
    b = 2.0 * math.pi / nb
    e3, pad = eroded_table(table, cap, cell, half_length, half_width)
    m = e3.shape[0]
    org = origin - pad * cell
    # tm[beta0, beta]
    idx = np.arange(nb)
    diff = np.abs(idx[:, None] - idx[None, :])
    circ = np.minimum(diff, nb - diff)
    ang = np.maximum(0, circ - 1) * b
    tm = np.ceil(ang / dpsi - ROUND_SLACK).astype(np.int64)
    tm = np.maximum(tm, 0)
    fc = int(tm.max()) + 1
    pt = np.zeros((n, n, nb, fc + 1), dtype=np.int64)
    fs = np.arange(fc + 1)
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            dx = float(tx[j] - tx[i])
            dy = float(ty[j] - ty[i])
            r = math.hypot(dx, dy)
            free = 0
            if r - 2.0 * rho > 0.0:
                free = int(math.ceil((r - 2.0 * rho) / ds - ROUND_SLACK))
            per = max(2, int(math.ceil(r * b / cell)) + 1)  # samples per bin, spacing <= one cell
            ps = (idx[:, None] + np.linspace(0.0, 1.0, per)[None, :]) * b  # (nb, per)
            along = dx * np.sin(ps) + dy * np.cos(ps)
            cross = dx * np.cos(ps) - dy * np.sin(ps)
            ia = np.floor((along - org) / cell).astype(np.int64)
            ic = np.floor((cross - org) / cell).astype(np.int64)
            inside = (ia >= 0) & (ia < m) & (ic >= 0) & (ic < m)
            vals = np.where(inside, e3[np.clip(ia, 0, m - 1), np.clip(ic, 0, m - 1)], cap)
            g = np.maximum(vals.min(axis=1), free)
            # P[beta0, f] = min_beta max(f, tm[beta0, beta]) + g[beta]
            v = np.maximum(fs[None, None, :], tm[:, :, None]) + g[None, :, None]  # (nb, nb, fc+1)
            pt[i, j] = v.min(axis=1)
    return np.ascontiguousarray(np.minimum(pt, np.iinfo(PAIR_DTYPE).max).astype(PAIR_DTYPE)), nb, fc


def footprint_eroded(table: np.ndarray, cap: int, cell: float, half_length: float, half_width: float,
                     eps: float) -> tuple[np.ndarray, int]:
    """``(E, pad)``: the first-sensing table's minimum over every position of a point in the footprint (the
    turn part's table, :func:`lrta_mav.planner.hvalue.turn_order`).

    For a point ``d`` of cell ``c`` (grid of ``table``, padded by ``pad`` cells a side, where the table
    is its cap) and any ``o`` in the footprint (``|along| <= half_length``, ``|cross| <= half_width``),
    ``d + o`` lies in cell ``c + floor(o / cell) + {0, 1}`` on each axis, so ``E[c + pad]``, the
    minimum of ``table`` over those cells, is at most ``T(d + o)`` for every such ``o``: the moves a
    vehicle needs to sense a target at ``d + o`` of its frame, whatever the footprint position
    ``o`` of the point it sensed (the footprint grown by the sensing tolerance ``eps``). (Unlike
    :func:`eroded_table` it is read at one exact point, so it needs no margin for a heading bin.)
    Lengths in the table's unit; values of TURNS_DTYPE.
    """
    from lrta_mav.planner.hvalue import TURNS_DTYPE

    a0 = int(math.floor(-(half_length + eps) / cell))
    a1 = int(math.floor((half_length + eps) / cell)) + 1
    c0 = int(math.floor(-(half_width + eps) / cell))
    c1 = int(math.floor((half_width + eps) / cell)) + 1
    reach = max(-a0, a1, -c0, c1)
    pad = reach + 1
    n = table.shape[0]
    big = pad + reach
    t = np.pad(np.asarray(table, dtype=np.int32), big, constant_values=cap)
    m = n + 2 * pad
    # E[e] = min over da in [a0, a1], dc in [c0, c1] of t[e + reach + da, e' + reach + dc] (t is offset by big)
    rows = np.full((m, t.shape[1]), np.iinfo(np.int32).max, dtype=np.int32)
    for da in range(a0, a1 + 1):
        rows = np.minimum(rows, t[reach + da:reach + da + m, :])
    e = np.full((m, m), np.iinfo(np.int32).max, dtype=np.int32)
    for dc in range(c0, c1 + 1):
        e = np.minimum(e, rows[:, reach + dc:reach + dc + m])
    return np.ascontiguousarray(e.astype(TURNS_DTYPE)), pad
