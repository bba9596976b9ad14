"""The heuristic's value: the formulas the search kernels compile, and the record they read.

Plain Python over numpy arrays; :mod:`lrta_mav.planner.kernels` compiles these very functions
(as it does those of :mod:`lrta_mav.planner.tree`), and the Python engines call them directly.
Values are whole moves (steps of ``dS``): the remaining path of a branch is a whole number of
moves, so rounding an admissible length bound up to whole moves keeps it admissible. Which
heuristic, and the tables it needs, are chosen and built by :mod:`lrta_mav.planner.heuristics`
(above the kernels: building the first-sensing table runs them).

Parts (``U`` the unsensed targets; docs/PLANNER.md, "Heuristics"):

*reach* ``F_i``
    The fewest moves before target ``i`` can be inside the footprint. In still air
    ``ceil((|d_i| - rho) / dS)`` (``rho`` the footprint's half diagonal: a sensed target is within
    ``rho`` of the vehicle, and a move displaces it by at most ``dS``). In wind the air mass
    carries the vehicle ``dS * w`` a move, so in the air mass's frame the target moves by
    ``-dS * w`` a move: ``F_i`` is the smallest ``k`` with ``|d_i - k dS w| <= k dS + rho``.
*first-sensing table*
    ``F_i`` also bounded by the table of the tree (:mod:`lrta_mav.planner.reach`, built in the
    still-air frame of a vehicle with no turn history): a lower bound on the moves any branch
    needs before its footprint can contain a point of the target's cell. In wind, the smallest
    ``k >= F_i`` at which the table allows the target's air-frame position after ``k`` moves.
*pair* (``mhp-pair``, still air)
    The hardest pair's heading-aware bound ``min(max(P_ij, F_j), max(P_ji, F_i))``, ``P`` tabulated
    per ordered pair, heading bin and first leg by :mod:`lrta_mav.planner.pairedge` (:func:`pair_part`).
*ordering*
    ``min_i [F_i + HP(U, i)]`` where ``HP(U, i)`` is a minimum Hamiltonian path over ``U`` from
    ``i`` with directed edge weights: the fewest moves ``m`` between sensing ``i`` and sensing
    ``j``, the smallest ``m`` with ``|t_j - t_i - m dS w| <= m dS + 2 rho`` (in still air
    ``ceil(max(0, |t_i - t_j| - 2 rho) / dS)``); precomputed for every subset.

The paper's two heuristics (``paper-max``, ``paper``) are the families of the same names.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from lrta_mav.planner.tree import TreeParams

#: Formula families (what :func:`h_value` computes); the parts of the bound family are flags.
FAMILY_ZERO = "zero"
FAMILY_PAPER_MAX = "paper-max"
FAMILY_PAPER = "paper"
FAMILY_BOUND = "bound"
#: The compiled record holds the family as a small integer; this is its one definition.
FAMILY_CODES = {FAMILY_ZERO: 0, FAMILY_PAPER_MAX: 1, FAMILY_PAPER: 2, FAMILY_BOUND: 3}
_F_ZERO = 0
_F_PAPER_MAX = 1
_F_PAPER = 2

#: Slack when rounding a length bound up to whole moves, so float noise never overshoots.
ROUND_SLACK = 1e-7
#: Stands for "no bound" in the Hamiltonian-path table.
HP_BIG = 1 << 29
#: Element type of the first-sensing table as the kernels read it. Its values are moves (below the
#: tree's depth budget, far below 2**15); half the bytes of int32 keep more of the table in the
#: processor's cache (profiled: its loads were about 15 % of NILRTA*'s kernel time with int32).
TABLE_DTYPE = np.int16
#: Element type of the first-sensing table by net turn and of its footprint-eroded twin (the turn part).
TURNS_DTYPE = np.int16


class HeuristicParams(NamedTuple):
    """A prepared heuristic: the record :func:`h_value` evaluates (lengths in scenario units).

    Attributes
    ----------
    family : int
        ``FAMILY_CODES`` of the registry entry's family.
    first_table, ordering : bool
        The registry entry's parts.
    rho, width : float
        Footprint reach (half diagonal) and width.
    hp : numpy.ndarray of int32, shape (2**n, n)
        ``hp[U, i]``: fewest moves of a directed Hamiltonian path over ``U`` from ``i`` (ordering only; 1x1 else).
    table : numpy.ndarray of TABLE_DTYPE (int16), shape (m, m)
        First-sensing table ``[along cell, cross cell]`` (first_table only; 1x1 else).
    table_origin, table_cell : float
        Along/cross coordinate of the table's first cell edge and the cell size.
    table_cap : int
        The value of every point outside the table (``K + 1``).
    table_top : int
        No table value exceeds it (``max(table.max(), cap)``).
    pair : bool
        The heading-aware pair part (:mod:`lrta_mav.planner.pairedge`; still air only).
    pair_table : numpy.ndarray of int16, shape (n, n, pair_bins, pair_fcap + 1)
        ``P[i, j, beta0, f]``: fewest moves until ``j`` can be sensed after ``i`` is sensed first, from
        a node of heading bin ``beta0`` whose first leg to ``i`` is ``f`` (pair only; 1x1x1x1 else).
    pair_bins, pair_fcap : int
        Heading bins of ``[0, 2 pi)`` and the last first leg tabulated (beyond it ``P`` grows by one a move).
    fbuf : numpy.ndarray of int64, shape (n,)
        Scratch: the first legs of the node being evaluated (pair and turn only). Written by every
        evaluation, so one prepared record serves one search at a time (``prepare`` makes a new
        one per call; the kernels hold the GIL).
    turn : bool
        The turn-pair part (:func:`turn_part`; still air only).
    turn_table : numpy.ndarray of TURNS_DTYPE, shape (m, m, 2 K + 1)
        The first-sensing table by net turn (:attr:`lrta_mav.planner.reach.ReachTable.turns`), on the
        grid of ``table``, indexed ``[along cell, cross cell, K + net turn]`` (turn only; 1x1x1 else).
    turn_half : int
        ``K``: ``turn_table[K + j]`` is net turn ``j``.
    turn_erode : numpy.ndarray of TURNS_DTYPE, shape (p, p)
        The first-sensing table's minimum over a footprint placed anywhere on the cell
        (:func:`lrta_mav.planner.pairedge.footprint_eroded`), cell ``table_cell``, first edge at
        ``turn_erode_origin`` (turn only; 1x1 else).
    turn_erode_origin : float
        Along/cross coordinate of ``turn_erode``'s first cell edge.
    turn_cos, turn_sin : numpy.ndarray of float64, shape (M,)
        ``cos(j dpsi)``, ``sin(j dpsi)`` for ``j = 0 .. M - 1`` (turn only).
    turn_left : int
        The turn part is evaluated at nodes with 2 to ``turn_left`` targets left.
    turn_last : numpy.ndarray of int64, shape (n, n)
        Scratch: per ordered pair, the net turn of its last minimum (tried first next time; turn
        only). Written by evaluations, as ``fbuf``; it changes which terms are computed, never a value
        that matters (:func:`turn_order`).
    """

    family: int
    first_table: bool
    ordering: bool
    rho: float
    width: float
    hp: np.ndarray
    table: np.ndarray
    table_origin: float
    table_cell: float
    table_cap: int
    table_top: int
    pair: bool = False
    pair_table: np.ndarray = np.zeros((1, 1, 1, 1), dtype=np.int16)
    pair_bins: int = 1
    pair_fcap: int = 0
    fbuf: np.ndarray = np.zeros(1, dtype=np.int64)
    turn: bool = False
    turn_table: np.ndarray = np.zeros((1, 1, 1), dtype=TURNS_DTYPE)
    turn_half: int = 0
    turn_erode: np.ndarray = np.zeros((1, 1), dtype=TURNS_DTYPE)
    turn_erode_origin: float = 0.0
    turn_cos: np.ndarray = np.ones(1)
    turn_sin: np.ndarray = np.zeros(1)
    turn_left: int = 0
    turn_last: np.ndarray = np.zeros((1, 1), dtype=np.int64)


def moves_for(length: float, ds: float) -> int:
    """Fewest whole moves whose total length is at least ``length`` (0 for negative)."""
    if length <= 0.0:
        return 0
    return int(math.ceil(length / ds - ROUND_SLACK))


def drift_moves(dx: float, dy: float, vx: float, vy: float, ds: float, reach: float) -> int:
    """Smallest ``k >= 0`` with ``|(dx, dy) - k (vx, vy)| <= k ds + reach`` (``|v| < ds``).

    The fewest moves before a point at offset ``(dx, dy)`` can come within ``reach`` of a vehicle
    that moves at most ``ds`` a move through an air mass drifting ``(vx, vy)`` a move. ``g(k) =
    |d - k v| - k ds`` decreases strictly, so the answer is the ceiling of the positive root of
    ``(ds^2 - |v|^2) k^2 + 2 (ds reach + d.v) k + reach^2 - |d|^2 = 0``.
    """
    d2 = dx * dx + dy * dy
    if d2 <= reach * reach:
        return 0
    a = ds * ds - (vx * vx + vy * vy)
    b = ds * reach + dx * vx + dy * vy
    c = reach * reach - d2
    k = (-b + math.sqrt(b * b - a * c)) / a
    if k <= 0.0:
        return 0
    return int(math.ceil(k - ROUND_SLACK))


def quotient(a: float, b: float) -> float:
    """``a / b`` (``b != 0``; here ``dS`` and the table's cell, both positive).

    The compiled kernels take it as numpy's ``true_divide`` (:mod:`lrta_mav.planner.kernels.jit`):
    the same correctly rounded quotient, without the test of the divisor that numba's ``/`` makes
    to raise ``ZeroDivisionError`` (three tests per target in the heuristic's inner loop).
    """
    return a / b


def table_value(heur: HeuristicParams, along: float, cross: float) -> int:
    """The first-sensing table at vehicle-frame offset ``(along, cross)`` (``table_cap`` outside it)."""
    ia = int(math.floor(quotient(along - heur.table_origin, heur.table_cell)))
    ic = int(math.floor(quotient(cross - heur.table_origin, heur.table_cell)))
    n = heur.table.shape[0]
    if 0 <= ia < n and 0 <= ic < n:
        return int(heur.table[ia, ic])
    return heur.table_cap


def first_leg_still(tree: TreeParams, heur: HeuristicParams, dx: float, dy: float, s: float, c: float) -> int:
    """:func:`first_leg` in still air (``tree.drift_x == tree.drift_y == 0``)."""
    d = math.sqrt(dx * dx + dy * dy)
    f = 0
    if d > heur.rho:
        f = int(math.ceil(quotient(d - heur.rho, tree.ds) - ROUND_SLACK))
    if heur.first_table:
        t = table_value(heur, dx * s + dy * c, dx * c - dy * s)
        if t > f:
            f = t
    return f


def first_leg(tree: TreeParams, heur: HeuristicParams, dx: float, dy: float, s: float, c: float) -> int:
    """``F_i``: fewest moves before a target at ground offset ``(dx, dy)`` can be sensed.

    ``s``, ``c`` are the sine and cosine of the vehicle's (air) heading.
    """
    rho = heur.rho
    ds = tree.ds
    vx = tree.drift_x
    vy = tree.drift_y
    if vx == 0.0 and vy == 0.0:
        return first_leg_still(tree, heur, dx, dy, s, c)
    f = drift_moves(dx, dy, vx, vy, ds, rho)
    if heur.first_table:
        # the target's position in the air mass's frame after k moves is d - k v; a branch that
        # senses it at move k has it in the table's reach by k
        while f < heur.table_top:
            qx = dx - f * vx
            qy = dy - f * vy
            if table_value(heur, qx * s + qy * c, qx * c - qy * s) <= f:
                break
            f += 1
    return f


def h_value(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float,
            unsensed: int) -> int:
    """The heuristic [moves] at ground position ``(x, y)``, air heading given by ``s = sin psi``, ``c = cos psi``.

    ``unsensed`` is the bit mask of the targets left. Plain Python; the compiled kernels compile
    this very function.
    """
    return h_bounded(tree, heur, x, y, s, c, unsensed, NO_CUT)


#: A cut no heuristic value reaches: :func:`h_bounded` then computes the exact value.
NO_CUT = 1 << 30


#: Largest tie-break value (:func:`h_and_tie`; the store keeps it as int16).
TIE_MAX = (1 << 15) - 1


def h_bounded(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float,
              unsensed: int, cut: int) -> int:
    """:func:`h_value` where only values up to ``cut`` need to be exact.

    Returns ``h`` when ``h <= cut``, else some value in ``(cut, h]`` (the first part found to exceed
    ``cut``): still a lower bound, and enough for a search that only compares ``h`` with ``cut``.
    """
    return h_and_tie(tree, heur, x, y, s, c, unsensed, cut)[0]


def h_and_tie(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float,
              unsensed: int, cut: int) -> tuple[int, int]:
    """:func:`h_bounded` and NILRTA*'s tie-break value: the first legs ``F_i`` summed over ``unsensed``.

    Of two children with the same ``h``, the one with the smaller sum is nearer to the targets left
    as a whole. The sum is exact (capped at :data:`TIE_MAX`) whenever ``h <= cut``; above the cut it
    is a partial sum, which never matters (such a child is culled). 0 for the paper's families.
    """
    if unsensed == 0 or heur.family == _F_ZERO:
        return 0, 0
    tx = tree.tx
    ty = tree.ty
    n = tx.shape[0]
    if heur.family == _F_PAPER_MAX or heur.family == _F_PAPER:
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
        if heur.family == _F_PAPER_MAX:
            v = dmax - 0.5 * heur.width
        else:
            far = 0.0
            for j in range(n):
                if (unsensed >> j) & 1:
                    d = math.sqrt((tx[j] - tx[imin]) ** 2 + (ty[j] - ty[imin]) ** 2)
                    if d > far:
                        far = d
            v = dmin + far - 1.5 * heur.width - 3.0 * tree.ds
        if v <= 0.0:
            return 0, 0
        return int(math.ceil(v / tree.ds - ROUND_SLACK)), 0
    best_max = 0
    best_path = 1 << 30
    total = 0
    count = 0
    fbuf = heur.fbuf
    still = tree.drift_x == 0.0 and tree.drift_y == 0.0
    for i in range(n):
        if (unsensed >> i) & 1:
            if still:
                f = first_leg_still(tree, heur, tx[i] - x, ty[i] - y, s, c)
            else:
                f = first_leg(tree, heur, tx[i] - x, ty[i] - y, s, c)
            if f > cut:
                return f, min(total + f, TIE_MAX)
            total += f
            count += 1
            if heur.pair or heur.turn:
                fbuf[i] = f
            if f > best_max:
                best_max = f
            if heur.ordering:
                v = f + heur.hp[unsensed, i]
                if v < best_path:
                    best_path = v
    total = min(total, TIE_MAX)
    best = best_max
    if heur.ordering and best_path > best:
        best = best_path
    if heur.pair and count >= 2 and best <= cut:
        v = pair_part(heur, s, c, unsensed, n, cut)
        if v > best:
            best = v
    if heur.turn and 2 <= count <= heur.turn_left and best <= cut:
        v = turn_part(tree, heur, x, y, s, c, unsensed, best, cut)
        if v > best:
            best = v
    return best, total


def turn_index(heur: HeuristicParams, along: float, cross: float, origin: float, n: int) -> tuple[int, int, bool]:
    """Cell ``(ia, ic)`` of vehicle-frame offset ``(along, cross)`` on a grid of ``n`` cells a side of cell
    ``heur.table_cell`` whose first edge is at ``origin``, and whether it lies on the grid."""
    ia = int(math.floor(quotient(along - origin, heur.table_cell)))
    ic = int(math.floor(quotient(cross - origin, heur.table_cell)))
    return ia, ic, 0 <= ia < n and 0 <= ic < n


def turn_order(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float, a: int,
               b: int, lo: int, cut: int) -> int:
    """Fewest moves [lower bound] until ``b`` is sensed on a branch that senses ``a`` no later than ``b``.

    ``a`` is first sensed at a node with net turn ``m`` (R moves less L moves) after at least
    ``T_m(a)`` moves (the first-sensing table by net turn at ``a``'s offset) and at least ``F_a``;
    that node's heading is ``psi + m dpsi`` and ``a`` lies in its footprint, so ``b`` then needs at
    least ``E(R(-psi - m dpsi) (t_b - t_a))`` more (the table's minimum over every footprint
    position of ``a``). The bound is ``max(F_b, min over m of [max(T_m(a), F_a) + E(...)])``; net
    turns are tried by ``|m|`` upwards, stopping once ``|m|`` reaches the minimum so far (every term
    is at least ``|m|``), the value falls to ``lo`` (it can no longer matter) or ``|m|`` exceeds
    ``cut`` (the value is then above ``cut``: some value in ``(cut, bound]`` is returned).
    """
    tx = tree.tx
    ty = tree.ty
    dx = tx[a] - x
    dy = ty[a] - y
    t3 = heur.turn_table
    half = heur.turn_half
    ia, ic, inside = turn_index(heur, dx * s + dy * c, dx * c - dy * s, heur.table_origin, t3.shape[0])
    wx = tx[b] - tx[a]
    wy = ty[b] - ty[a]
    al0 = wx * s + wy * c
    cr0 = wx * c - wy * s
    er = heur.turn_erode
    ne = er.shape[0]
    fa = heur.fbuf[a]
    far = half + 1
    mmax = heur.turn_cos.shape[0]
    # first the net turn that gave this order's minimum last time (siblings and neighbours share it):
    # one term is an upper bound on the minimum, so it often settles ``v <= lo`` at once
    last = heur.turn_last
    jbest = int(last[a, b])
    v = turn_term(heur, ia, ic, inside, fa, jbest, al0, cr0)
    if v <= lo:
        return v
    am = 0
    while am < mmax:
        if am >= v or v <= lo:
            break
        if am > cut:
            v = am  # every term left is at least am, and so is v: the bound exceeds cut
            break
        for sgn in range(2):
            if am == 0 and sgn == 1:
                break
            j = am if sgn == 0 else -am
            if am <= half and inside:
                tv = int(t3[ia, ic, half + j])
            else:
                tv = far if am <= half else am
            if tv < fa:
                tv = fa
            if tv >= v:
                continue
            cp = heur.turn_cos[am]
            sp = heur.turn_sin[am] if sgn == 0 else -heur.turn_sin[am]
            ea, ec, on = turn_index(heur, cp * al0 + sp * cr0, cp * cr0 - sp * al0, heur.turn_erode_origin, ne)
            e = int(er[ea, ec]) if on else heur.table_cap
            if tv + e < v:
                v = tv + e
                jbest = j
        am += 1
    if am >= mmax and mmax < v:
        v = mmax  # net turns beyond the cosines kept: every such term is at least mmax
    last[a, b] = jbest
    fb = heur.fbuf[b]
    if v < fb:
        v = fb
    return v


def turn_term(heur: HeuristicParams, ia: int, ic: int, inside: bool, fa: int, j: int, al0: float,
              cr0: float) -> int:
    """One term of :func:`turn_order`: net turn ``j`` (``|j|`` below ``len(heur.turn_cos)``), for ``a`` in
    cell ``(ia, ic)`` of the turn table and ``t_b - t_a`` at ``(al0, cr0)`` in the node's frame."""
    half = heur.turn_half
    am = j if j >= 0 else -j
    if am <= half and inside:
        tv = int(heur.turn_table[ia, ic, half + j])
    else:
        tv = half + 1 if am <= half else am
    if tv < fa:
        tv = fa
    cp = heur.turn_cos[am]
    sp = heur.turn_sin[am] if j >= 0 else -heur.turn_sin[am]
    ea, ec, on = turn_index(heur, cp * al0 + sp * cr0, cp * cr0 - sp * al0, heur.turn_erode_origin,
                            heur.turn_erode.shape[0])
    e = int(heur.turn_erode[ea, ec]) if on else heur.table_cap
    return tv + e


def turn_part(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float,
              unsensed: int, lo: int, cut: int) -> int:
    """The turn-pair part: the hardest pair of ``unsensed``, each pair the easier of its two orders
    (:func:`turn_order`); ``lo`` is the value of the other parts (pairs at or below it are not
    refined). Reads the first legs from ``heur.fbuf``. Returns as soon as a pair exceeds ``cut``."""
    n = tree.tx.shape[0]
    pm = lo
    for i in range(n):
        if (unsensed >> i) & 1:
            for j in range(i + 1, n):
                if (unsensed >> j) & 1:
                    v = turn_order(tree, heur, x, y, s, c, i, j, pm, cut)
                    if v <= pm:
                        continue
                    w = turn_order(tree, heur, x, y, s, c, j, i, pm, cut)
                    if w < v:
                        v = w
                    if v > pm:
                        pm = v
                        if pm > cut:
                            return pm
    return pm


def pair_value(heur: HeuristicParams, i: int, j: int, b0: int, f: int) -> int:
    """``P[i, j, b0, f]`` (:mod:`lrta_mav.planner.pairedge`), extended by one a move beyond ``pair_fcap``."""
    if f <= heur.pair_fcap:
        return int(heur.pair_table[i, j, b0, f])
    return int(heur.pair_table[i, j, b0, heur.pair_fcap]) + f - heur.pair_fcap


def pair_part(heur: HeuristicParams, s: float, c: float, unsensed: int, n: int, cut: int) -> int:
    """The heading-aware pair part: the hardest pair of ``unsensed`` (:mod:`lrta_mav.planner.pairedge`).

    Reads the first legs of ``unsensed`` from ``heur.fbuf`` (written by :func:`h_and_tie`). ``j``
    sensed after ``i`` is sensed no earlier than ``max(P_ij, F_j)``; a pair needs the smaller of
    that over both orders. Returns as soon as a pair exceeds ``cut`` (a value in ``(cut, h]``, as
    :func:`h_bounded` allows). (Using ``P_ij`` as the first edge of the ordering bound as well,
    ``min over i != j of [P_ij + HP(U - i, j)]``, never decided the value at 600 random 8-target
    nodes and doubled the part's cost, so it is not done.)
    """
    a = math.atan2(s, c)
    if a < 0.0:
        a += 2.0 * math.pi
    nb = heur.pair_bins
    b0 = int(a * nb / (2.0 * math.pi))
    if b0 >= nb:
        b0 = nb - 1
    fbuf = heur.fbuf
    pm = 0
    for i in range(n):
        if (unsensed >> i) & 1:
            fi = fbuf[i]
            for j in range(i + 1, n):
                if (unsensed >> j) & 1:
                    fj = fbuf[j]
                    pij = pair_value(heur, i, j, b0, fi)
                    if pij < fj:
                        pij = fj
                    if pij <= pm:
                        continue  # the pair's value, min(pij, pji), cannot exceed pm
                    pji = pair_value(heur, j, i, b0, fj)
                    if pji < fi:
                        pji = fi
                    v = pij if pij < pji else pji
                    if v > pm:
                        pm = v
                        if pm > cut:
                            return pm
    return pm


def evaluate(tree: TreeParams, heur: HeuristicParams, x: float, y: float, psi: float, unsensed: int) -> int:
    """The heuristic [moves] at pose ``(x, y, psi)`` with ``unsensed`` targets left (bit mask)."""
    return int(h_value(tree, heur, x, y, math.sin(psi), math.cos(psi), unsensed))
