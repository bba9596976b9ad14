"""Initial heuristics: lower bounds on the remaining number of moves to sense every unsensed target.

All heuristics return whole moves (steps of ``dS``): the remaining path of a branch is a whole
number of moves, so rounding an admissible length bound up to whole moves keeps it admissible.

Heuristics are chosen by name from :data:`REGISTRY`; each entry says whether it is admissible and
which parts it combines, and :func:`prepare` turns an entry and a scenario into the one record
(:class:`~lrta_mav.planner.hvalue.HeuristicParams`) that
:func:`lrta_mav.planner.hvalue.h_value` (plain Python, and compiled unchanged by
:mod:`lrta_mav.planner.kernels`) evaluates. A new heuristic is one registry entry (and, if it
needs one, a new part in ``h_value``). This module is above the kernels (the first-sensing
table is built by them); the formulas they compile are below them, in :mod:`lrta_mav.planner.hvalue`.

The parts and their formulas are in :mod:`lrta_mav.planner.hvalue` (docs/PLANNER.md, "Heuristics").

The paper's two heuristics (``paper-max``: ``max_i |d_i| - width/2``; ``paper``:
``min_i |d_i| + max_j |t_j - t_nearest| - 1.5 width - 3 dS``, the one its LRTA* uses) are kept to
reproduce the paper and are **not admissible** with the paper's footprint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from lrta_mav.planner.hvalue import (
    FAMILY_BOUND,
    FAMILY_CODES,
    FAMILY_PAPER,
    FAMILY_PAPER_MAX,
    FAMILY_ZERO,
    HP_BIG,
    TABLE_DTYPE,
    HeuristicParams,
    drift_moves,
    moves_for,
)
from lrta_mav.planner.tree import TreeParams, tree_params

if TYPE_CHECKING:
    from lrta_mav.planner.kernels import Kernels
    from lrta_mav.planner.scenario import Scenario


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
    pair : bool
        Bound family: add the heading-aware pair part (:mod:`lrta_mav.planner.pairedge`; still air
        only, in wind the entry is its other parts).
    turn : bool
        Bound family: add the turn-pair part (:func:`lrta_mav.planner.hvalue.turn_part`; still air
        only) at nodes with 2 to :data:`TURN_LEFT` targets left.
    summary : str
        One line for help texts.
    """

    name: str
    admissible: bool
    family: str
    first_table: bool = False
    ordering: bool = False
    pair: bool = False
    turn: bool = False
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
    HeuristicSpec("mhp-pair", True, FAMILY_BOUND, first_table=True, ordering=True, pair=True,
                  summary="mhp-reach with heading-aware pair bounds between targets (still air)"),
    HeuristicSpec("mhp-turn", True, FAMILY_BOUND, first_table=True, ordering=True, turn=True,
                  summary="mhp-reach with pair bounds by net turn at nodes with few targets left "
                          "(still air; LRTA*'s and IDA*'s default)"),
)}
HEURISTICS = tuple(REGISTRY)
ADMISSIBLE = tuple(n for n, s in REGISTRY.items() if s.admissible)
DEFAULT_HEURISTIC = "mhp-reach"
#: The default of the searches that prove ``k*`` (LRTA* and the exact IDA*): a stronger bound whose cost
#: per node pays where a proof is the work; NILRTA* (and so ``plan``) keeps :data:`DEFAULT_HEURISTIC`
#: (with NILRTA*'s loop seeds ``mhp-turn`` ends a little nearer ``k*`` on 8 targets at about the same
#: work, but costs NILRTA* 3 times the CPU on 3 targets: benchmarks/results/nilrta_variants.md).
PROOF_HEURISTIC = "mhp-turn"
#: The turn-pair part is evaluated at nodes with 2 to this many targets left.
TURN_LEFT = 3
#: Net turns the turn-pair part tries at most (``|m|`` below it; larger ones are bounded by ``|m|``).
TURN_STEPS = 256


def default_heuristic(algorithm: str) -> str:
    """The heuristic an algorithm uses unless told: :data:`PROOF_HEURISTIC` for ``lrta`` and ``astar``,
    :data:`DEFAULT_HEURISTIC` else."""
    return PROOF_HEURISTIC if algorithm in ("lrta", "astar") else DEFAULT_HEURISTIC


def heuristic_spec(name: str) -> HeuristicSpec:
    """The registry entry ``name``; raises ``ValueError`` for an unknown one."""
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown heuristic {name!r}; choose one of {', '.join(HEURISTICS)}") from None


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
    table = np.zeros((1, 1), dtype=TABLE_DTYPE)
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
        if top >= np.iinfo(TABLE_DTYPE).max:  # pragma: no cover - far beyond any depth budget
            raise ValueError(f"first-sensing table values up to {top} do not fit {np.dtype(TABLE_DTYPE).name}")
    heur = HeuristicParams(family=FAMILY_CODES[spec.family], first_table=spec.first_table,
                           ordering=spec.ordering, rho=float(rho), width=float(scenario.footprint.width),
                           hp=np.ascontiguousarray(hp, dtype=np.int32),
                           table=np.ascontiguousarray(table, dtype=TABLE_DTYPE), table_origin=float(origin),
                           table_cell=float(cell), table_cap=int(cap), table_top=int(top))
    if spec.pair and spec.first_table and tree.drift_x == 0.0 and tree.drift_y == 0.0 and tree.tx.shape[0] >= 2:
        from lrta_mav.planner.pairedge import pair_tables

        pt, nb, fc = pair_tables(tree.tx, tree.ty, tree.dpsi, tree.ds, float(rho), table, origin, cell, cap,
                                 tree.half_length, tree.half_width)
        heur = heur._replace(pair=True, pair_table=pt, pair_bins=int(nb), pair_fcap=int(fc),
                             fbuf=np.zeros(tree.tx.shape[0], dtype=np.int64),
                             turn_last=np.zeros((tree.tx.shape[0], tree.tx.shape[0]), dtype=np.int64))
    if spec.turn and spec.first_table and tree.drift_x == 0.0 and tree.drift_y == 0.0 and tree.tx.shape[0] >= 2:
        from lrta_mav.planner.pairedge import footprint_eroded
        from lrta_mav.planner.reach import turn_table

        turns = turn_table(scenario.step, scenario.footprint.length / scenario.turn_radius,
                           scenario.footprint.width / scenario.turn_radius, scenario.effective_lookback, kernels)
        er, pad = footprint_eroded(table, cap, cell, tree.half_length, tree.half_width, tree.eps)
        steps = np.arange(TURN_STEPS) * tree.dpsi
        heur = heur._replace(turn=True, turn_table=turns, turn_half=(turns.shape[2] - 1) // 2, turn_erode=er,
                             turn_erode_origin=float(origin - pad * cell), turn_cos=np.cos(steps),
                             turn_sin=np.sin(steps), turn_left=TURN_LEFT,
                             fbuf=np.zeros(tree.tx.shape[0], dtype=np.int64),
                             turn_last=np.zeros((tree.tx.shape[0], tree.tx.shape[0]), dtype=np.int64))
    return heur
