"""Small, valid arguments for every kernel entry point: the warm-up calls and the ahead-of-time signatures.

Calling each entry point once with these (:func:`warm_up`) makes just-in-time compilation or cache
loading happen before any search clock starts; their numba types are the signatures the
ahead-of-time build exports (:mod:`.aot`). The types must be exactly those of real calls, so the
records are built with the same constructors the drivers use.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from lrta_mav.planner.hvalue import FAMILY_BOUND, FAMILY_CODES, TABLE_DTYPE, TURNS_DTYPE, HeuristicParams
from lrta_mav.planner.kernels.records import (
    C_BEST,
    C_BLOCKS,
    C_PEAK,
    BoundParams,
    LrtaControl,
    LrtaPath,
    NodeState,
    ida_scratch,
    ida_stack,
    lrta_store,
    trig_memo,
)
from lrta_mav.planner.tree import TreeParams, chord_length, sense, unit_tree


def example_tree() -> TreeParams:
    """Three targets ahead of a vehicle at the origin heading North, ``dpsi = 0.3``, look-back 2."""
    tx = np.array([0.5, 0.0, -0.5])
    ty = np.array([1.0, 1.5, 0.5])
    return TreeParams(tx=tx, ty=ty, dpsi=0.3, chord=float(chord_length(1.0, 0.3)), ds=0.3, half_length=0.6,
                      half_width=0.25, eps=1e-9, lookback=2, all_bits=7, drift_x=0.0, drift_y=0.0,
                      turn_radius=1.0)


def example_heuristic() -> HeuristicParams:
    """The ``reach`` bound (no tables to index) in the record layout of every heuristic."""
    return HeuristicParams(family=FAMILY_CODES[FAMILY_BOUND], first_table=False, ordering=False,
                           rho=math.hypot(0.6, 0.25), width=0.5, hp=np.zeros((1, 1), dtype=np.int32),
                           table=np.zeros((1, 1), dtype=TABLE_DTYPE), table_origin=0.0, table_cell=1.0,
                           table_cap=0, table_top=0)


def example_args() -> dict[str, tuple[Any, ...]]:
    """Arguments for one short, valid call of each entry point (fresh arrays every time)."""
    tree = example_tree()
    heur = example_heuristic()
    best = 12
    store = lrta_store(3 * 1024)
    store.ctr[C_BLOCKS] = 1
    store.ctr[C_PEAK] = 3
    store.ctr[C_BEST] = best
    store.sensed[0] = sense(tree, 0.0, 0.0, 0.0, 1.0)
    path = LrtaPath(best_moves=np.zeros(best + 2, dtype=np.int8), path_nodes=np.zeros(best + 2, dtype=np.int32),
                    path_moves=np.zeros(best + 2, dtype=np.int8), levels=np.zeros(best + 2, dtype=np.int64))
    bounds = BoundParams(pair_depth=1, pair_after=0, pair_budget=50, exact_within=3, exact_budget=50,
                         exact_left=2, cull_first=True)
    control = LrtaControl(visit_budget=200, ni_limit=0, trial_limit=0, can_grow=False, prune=True, tie_break=True,
                          root_sl=tree.lookback, root_sr=tree.lookback)
    node = NodeState(0.0, 0.0, 0.0, 0, 2, 2)
    stack = ida_stack(best + 2)
    stack.snext[0] = 0
    ictr = np.zeros(8, dtype=np.int64)
    ictr[0] = 3
    ictr[6] = 1 << 30
    unit = unit_tree(0.3, 1.2, 0.5, 2)
    clusters = np.zeros((1, 5))
    clusters[0, 3:] = 0.01
    return {
        "lrta_run": (store, path, tree, heur, bounds, control, ida_scratch(best + 2), trig_memo(0.3)),
        "ida_run": (stack, ictr, tree, heur, 7, 100, trig_memo(0.3)),
        "subset_bound": (node, 3, 0, 8, 100, ida_scratch(best + 2), tree, heur, trig_memo(0.3)),
        "pair_bound": (node, 7, 0, 8, 100, ida_scratch(best + 2), tree, heur, trig_memo(0.3)),
        "reach_fill": (np.full((3, 8, 8), 3, dtype=TURNS_DTYPE), -0.1, 0.025, 1, unit, np.zeros((3, 2)),
                       np.zeros((5, 2), dtype=np.int64)),
        "reach_frontier": (1, unit, np.zeros((3, 3)), np.zeros((3, 2)), np.zeros((3, 2), dtype=np.int64)),
        "reach_extend": (np.full((8, 8), 3, dtype=np.int32), np.zeros((8, 8), dtype=np.int32),
                         np.ones((8, 8), dtype=np.bool_), -0.1, 0.025, 1, clusters, 0.3, 0.65, 3, 4.0,
                         np.zeros((8, 8), dtype=np.int64)),
    }


#: Entry points a search calls (warmed up before the clock); the table builders are warmed by their build.
SEARCH_ENTRY_POINTS = ("lrta_run", "ida_run", "subset_bound", "pair_bound")


def warm_up(kernels: Any, names: tuple[str, ...] = SEARCH_ENTRY_POINTS) -> None:
    """Call each named entry point once on its example arguments (compiles or loads it now)."""
    args = example_args()
    for name in names:
        getattr(kernels, name)(*args[name])
