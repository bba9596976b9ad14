"""Initial heuristics: lower bounds on the remaining number of moves to sense every unsensed target.

All heuristics return whole moves (steps of ``dS``): the remaining path of a branch is a whole
number of moves, so rounding an admissible length bound up to whole moves keeps it admissible.

Heuristics are chosen by name from :data:`REGISTRY`; each entry says whether it is admissible and
which parts it combines, and :func:`prepare` turns an entry and a scenario into the one record
(:class:`HeuristicParams`) that :func:`h_value` (plain Python, and compiled unchanged by
:mod:`lrta_mav.planner.kernels`) evaluates. A new heuristic is one registry entry (and, if it
needs one, a new part in :func:`h_value`).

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
*ordering*
    ``min_i [F_i + HP(U, i)]`` where ``HP(U, i)`` is a minimum Hamiltonian path over ``U`` from
    ``i`` with directed edge weights: the fewest moves ``m`` between sensing ``i`` and sensing
    ``j``, the smallest ``m`` with ``|t_j - t_i - m dS w| <= m dS + 2 rho`` (in still air
    ``ceil(max(0, |t_i - t_j| - 2 rho) / dS)``); precomputed for every subset.

The paper's two heuristics (``paper-max``: ``max_i |d_i| - width/2``; ``paper``:
``min_i |d_i| + max_j |t_j - t_nearest| - 1.5 width - 3 dS``, the one its LRTA* uses) are kept to
reproduce the paper and are **not admissible** with the paper's footprint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from lrta_mav.planner.tree import TreeParams, tree_params

if TYPE_CHECKING:
    from lrta_mav.planner.kernels import Kernels
    from lrta_mav.planner.scenario import Scenario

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


@dataclass(frozen=True)
class HeuristicSpec:
    """One named heuristic.

    Attributes
    ----------
    name : str
        The name users give (``--heuristic``).
    admissible : bool
        Never exceeds the true remaining depth (tested against exact search); only admissible
        heuristics may back a claim of optimality.
    family : str
        :data:`FAMILY_ZERO`, :data:`FAMILY_PAPER_MAX`, :data:`FAMILY_PAPER` or :data:`FAMILY_BOUND`.
    first_table : bool
        Bound family: ``F_i`` also from the first-sensing table.
    ordering : bool
        Bound family: add the ordering part ``min_i [F_i + HP(U, i)]``.
    summary : str
        One line for help texts.
    """

    name: str
    admissible: bool
    family: str
    first_table: bool = False
    ordering: bool = False
    summary: str = ""


#: Every heuristic, by name. The default is :data:`DEFAULT_HEURISTIC`.
REGISTRY: dict[str, HeuristicSpec] = {s.name: s for s in (
    HeuristicSpec("zero", True, FAMILY_ZERO, summary="0 everywhere (admissible, useless; for tests)"),
    HeuristicSpec("paper-max", False, FAMILY_PAPER_MAX,
                  summary="the paper's first: farthest target less half the width (not admissible)"),
    HeuristicSpec("paper", False, FAMILY_PAPER,
                  summary="the paper's second, used by its LRTA* (not admissible)"),
    HeuristicSpec("reach", True, FAMILY_BOUND, summary="farthest target less the footprint reach"),
    HeuristicSpec("mhp", True, FAMILY_BOUND, ordering=True,
                  summary="reach plus the ordering bound (minimum Hamiltonian path)"),
    HeuristicSpec("mhp-reach", True, FAMILY_BOUND, first_table=True, ordering=True,
                  summary="mhp with the tree's first-sensing table (the default)"),
)}
HEURISTICS = tuple(REGISTRY)
ADMISSIBLE = tuple(n for n, s in REGISTRY.items() if s.admissible)
DEFAULT_HEURISTIC = "mhp-reach"


def heuristic_spec(name: str) -> HeuristicSpec:
    """The registry entry ``name``; raises ``ValueError`` for an unknown one."""
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown heuristic {name!r}; choose one of {', '.join(HEURISTICS)}") from None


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
    table : numpy.ndarray of int32, shape (m, m)
        First-sensing table ``[along cell, cross cell]`` (first_table only; 1x1 else).
    table_origin, table_cell : float
        Along/cross coordinate of the table's first cell edge and the cell size.
    table_cap : int
        The value of every point outside the table (``K + 1``).
    table_top : int
        No table value exceeds it (``max(table.max(), cap)``).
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


def table_value(heur: HeuristicParams, along: float, cross: float) -> int:
    """The first-sensing table at vehicle-frame offset ``(along, cross)`` (``table_cap`` outside it)."""
    ia = int(math.floor((along - heur.table_origin) / heur.table_cell))
    ic = int(math.floor((cross - heur.table_origin) / heur.table_cell))
    n = heur.table.shape[0]
    if 0 <= ia < n and 0 <= ic < n:
        return int(heur.table[ia, ic])
    return heur.table_cap


def first_leg(tree: TreeParams, heur: HeuristicParams, dx: float, dy: float, s: float, c: float) -> int:
    """``F_i``: fewest moves before a target at ground offset ``(dx, dy)`` can be sensed.

    ``s``, ``c`` are the sine and cosine of the vehicle's (air) heading.
    """
    rho = heur.rho
    ds = tree.ds
    vx = tree.drift_x
    vy = tree.drift_y
    if vx == 0.0 and vy == 0.0:
        d = math.sqrt(dx * dx + dy * dy)
        f = 0
        if d > rho:
            f = int(math.ceil((d - rho) / ds - ROUND_SLACK))
        if heur.first_table:
            t = table_value(heur, dx * s + dy * c, dx * c - dy * s)
            if t > f:
                f = t
        return f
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


def h_bounded(tree: TreeParams, heur: HeuristicParams, x: float, y: float, s: float, c: float,
              unsensed: int, cut: int) -> int:
    """:func:`h_value` where only values up to ``cut`` need to be exact.

    Returns ``h`` when ``h <= cut``, else some value in ``(cut, h]`` (the first part found to exceed
    ``cut``): still a lower bound, and enough for a search that only compares ``h`` with ``cut``.
    """
    if unsensed == 0 or heur.family == _F_ZERO:
        return 0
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
            return 0
        return int(math.ceil(v / tree.ds - ROUND_SLACK))
    best_max = 0
    best_path = 1 << 30
    for i in range(n):
        if (unsensed >> i) & 1:
            f = first_leg(tree, heur, tx[i] - x, ty[i] - y, s, c)
            if f > cut:
                return f
            if f > best_max:
                best_max = f
            if heur.ordering:
                v = f + heur.hp[unsensed, i]
                if v < best_path:
                    best_path = v
    if heur.ordering and best_path > best_max:
        return best_path
    return best_max


def evaluate(tree: TreeParams, heur: HeuristicParams, x: float, y: float, psi: float, unsensed: int) -> int:
    """The heuristic [moves] at pose ``(x, y, psi)`` with ``unsensed`` targets left (bit mask)."""
    return int(h_value(tree, heur, x, y, math.sin(psi), math.cos(psi), unsensed))


def edge_weights(tree: TreeParams, rho: float) -> np.ndarray:
    """Directed ordering-bound edges [moves]: ``w[i, j]``, fewest moves from sensing ``i`` to sensing ``j``."""
    n = tree.tx.shape[0]
    w = np.zeros((n, n), dtype=np.int64)
    still = tree.drift_x == 0.0 and tree.drift_y == 0.0
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            if still:
                w[i, j] = moves_for(math.hypot(tree.tx[i] - tree.tx[j], tree.ty[i] - tree.ty[j]) - 2.0 * rho,
                                    tree.ds)
            else:
                w[i, j] = drift_moves(float(tree.tx[j] - tree.tx[i]), float(tree.ty[j] - tree.ty[i]),
                                      tree.drift_x, tree.drift_y, tree.ds, 2.0 * rho)
    return w


def hamiltonian_table(weights: np.ndarray) -> np.ndarray:
    """``hp[U, i]``: minimum total weight of a path that starts at ``i`` and visits all of ``U``.

    Parameters
    ----------
    weights : numpy.ndarray of int, shape (n, n)
        Directed edge weights [moves]: ``weights[i, j]`` for going from ``i`` to ``j``.

    Returns
    -------
    numpy.ndarray of int32, shape (2**n, n)
        :data:`HP_BIG` where ``i`` is not in ``U``. Filled subset size by subset size with numpy.
    """
    w = np.asarray(weights, dtype=np.int64)
    n = w.shape[0]
    hp = np.full((1 << n, n), HP_BIG, dtype=np.int64)
    masks = np.arange(1 << n, dtype=np.int64)
    count = np.zeros(1 << n, dtype=np.int64)
    for i in range(n):
        count += (masks >> i) & 1
        hp[1 << i, i] = 0
    for size in range(2, n + 1):
        group = masks[count == size]
        for i in range(n):
            with_i = group[((group >> i) & 1) == 1]
            rest = with_i & ~(1 << i)
            hp[with_i, i] = (hp[rest, :] + w[i, :][None, :]).min(axis=1)
    return np.minimum(hp, HP_BIG).astype(np.int32)


def prepare(scenario: Scenario, name: str = DEFAULT_HEURISTIC, kernels: Kernels | None = None) -> HeuristicParams:
    """Precompute the heuristic ``name`` for ``scenario``.

    The first-sensing table is loaded from its cache or built (with ``kernels``, default
    :func:`lrta_mav.planner.kernels.load`'s).
    """
    spec = heuristic_spec(name)
    tree = tree_params(scenario)
    rho = scenario.footprint.reach
    if spec.ordering:
        hp = hamiltonian_table(edge_weights(tree, rho))
    else:
        hp = np.zeros((1, 1), dtype=np.int32)
    table = np.zeros((1, 1), dtype=np.int32)
    origin, cell, cap, top = 0.0, 1.0, 0, 0
    if spec.first_table:
        from lrta_mav.planner.reach import first_sensing_table

        tab = first_sensing_table(scenario.step, scenario.footprint.length / scenario.turn_radius,
                                  scenario.footprint.width / scenario.turn_radius,
                                  scenario.effective_lookback, kernels)
        table = tab.table
        origin = tab.origin * scenario.turn_radius
        cell = tab.cell * scenario.turn_radius
        cap = tab.cap
        top = max(int(table.max()), cap)
    return HeuristicParams(family=FAMILY_CODES[spec.family], first_table=spec.first_table,
                           ordering=spec.ordering, rho=float(rho), width=float(scenario.footprint.width),
                           hp=np.ascontiguousarray(hp, dtype=np.int32),
                           table=np.ascontiguousarray(table, dtype=np.int32), table_origin=float(origin),
                           table_cell=float(cell), table_cap=int(cap), table_top=int(top))
