"""The LRTA* / NILRTA* driver of the compiled kernel: the learned tree's store, growth, the clock.

The trials themselves run in ``lrta_run`` (:mod:`lrta_mav.planner.kernels.source`); this module
allocates the store (or reuses the one the last search of the process left, see
:data:`POOL_MAX_SLOTS`), hands the kernel chunks of node visits sized to the clock, grows the store
between trials up to the memory cap, and reads the outcome. :mod:`lrta_mav.planner.reference`
is the plain-Python twin with identical results.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.hvalue import HeuristicParams, h_value
from lrta_mav.planner.kernels import Kernels
from lrta_mav.planner.kernels.records import (
    C_BEST,
    C_BLOCKS,
    C_CREATED,
    C_IMPROVED,
    C_PAIR_NODES,
    C_PAIR_VISITS,
    C_PEAK,
    C_PRUNES,
    C_TRIALS,
    C_V2B,
    C_VISITS,
    R_CONVERGED,
    R_GROW,
    R_NO_IMPROVEMENT,
    R_TRIALS,
    BoundParams,
    LrtaControl,
    LrtaPath,
    LrtaStore,
    NodeState,
    grown,
    ida_scratch,
    lrta_store,
    trig_memo,
)
from lrta_mav.planner.result import (
    STATUS_CONVERGED,
    STATUS_MEMORY,
    STATUS_NO_IMPROVEMENT,
    STATUS_TRIALS,
    Limits,
    PairBounds,
)
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import TreeParams, decode_moves, encode_moves, sense

#: Node slots of a fresh store (grown by doubling up to the cap).
FIRST_SLOTS = 3 * (1 << 16)
#: The largest store kept for the next search of this process (about 32 MB): a search's fresh
#: memory costs page faults and growth copies, measured at about a sixth of NILRTA*'s CPU time on
#: 8 targets; larger stores (long LRTA* runs) are given back to the system.
POOL_MAX_SLOTS = 3 * (1 << 18)

_pool: list[LrtaStore] = []
_pool_lock = threading.Lock()


def _take_store(first: int, cap_slots: int) -> LrtaStore:
    """A store of at least ``first`` and at most ``cap_slots`` slots holding only the root's block.

    The one kept by :func:`_give_back` when it fits (the kernel writes every slot of a block when it
    allocates it, so a used store needs only its counters and root block reset), else a fresh one.
    """
    with _pool_lock:
        store = _pool.pop() if _pool else None
    if store is not None and store.px.shape[0] > cap_slots:
        _give_back(store)  # too large for this search's cap: keep it for another
        store = None
    if store is None or store.px.shape[0] < first:
        return lrta_store(first)
    store.ctr[:] = 0
    for a in (store.px, store.py, store.ppsi, store.sensed, store.h, store.pflag):
        a[:3] = 0
    store.child[:3] = -1
    return store


def _give_back(store: LrtaStore) -> None:
    """Keep ``store`` for the next search if it is no larger than :data:`POOL_MAX_SLOTS` and larger than
    the one kept (one store at most)."""
    n = store.px.shape[0]
    if n <= POOL_MAX_SLOTS:
        with _pool_lock:
            if not _pool or _pool[0].px.shape[0] < n:
                _pool[:] = [store]


def release_memory() -> None:
    """Give the kept store back to the system (the next search allocates a fresh one)."""
    with _pool_lock:
        _pool.clear()


@dataclass
class LrtaOutcome:
    """What an LRTA* / NILRTA* run ended with.

    Attributes
    ----------
    moves : str
        The best branch found.
    root_h : int
        The root's learned value at the end (a lower bound on ``k*`` with an admissible heuristic).
    status : str
        ``converged`` (the root's value reached the best depth), ``no_improvement``, or a stop.
    node_visits, node_visits_to_best, trials, nodes_created, peak_nodes, bound_visits, bound_nodes, prunes : int
        Counters (``bound_*``: the exact IDA* bounds' visits, included in ``node_visits``, and nodes;
        ``prunes``: times the full store was cut back).
    time_to_best_s : float
        Seconds from the search's start to the best branch.
    """

    moves: str
    root_h: int
    status: str
    node_visits: int
    node_visits_to_best: int
    trials: int
    nodes_created: int
    peak_nodes: int
    bound_visits: int
    bound_nodes: int
    time_to_best_s: float
    prunes: int = 0


def bound_params(pairs: PairBounds) -> BoundParams:
    """The kernel record of ``pairs``."""
    return BoundParams(pair_depth=int(pairs.depth), pair_after=int(pairs.after), pair_budget=int(pairs.budget),
                       exact_within=int(pairs.exact_within), exact_budget=int(pairs.exact_budget),
                       exact_left=int(pairs.exact_left), cull_first=bool(pairs.cull_first))


def root_h(tree: TreeParams, heur: HeuristicParams, x: float, y: float, psi: float, sensed: int) -> int:
    """The initial heuristic at a node with ``sensed`` targets (0 when every one is)."""
    if sensed == tree.all_bits:
        return 0
    return int(h_value(tree, heur, x, y, math.sin(psi), math.cos(psi), tree.all_bits & ~sensed))


def lrta_compiled(kernels: Kernels, scenario: Scenario, tree: TreeParams, heur: HeuristicParams,
                  initial_moves: str, limits: Limits, clock: SearchClock, ni_limit: int,
                  pairs: PairBounds, root: NodeState | None = None) -> LrtaOutcome:
    """LRTA* (``ni_limit == 0``) or NILRTA* from the root of ``scenario``'s tree, seeded with ``initial_moves``.

    NILRTA* breaks ties between children of equal ``h`` by their summed first legs
    (:func:`~lrta_mav.planner.hvalue.h_and_tie`), LRTA* by the order L, S, R.

    ``root``: search the subtree of this node instead (a node of the tree after some prefix of
    moves: its pose, sensed set and turn history); ``initial_moves`` is then only a bound (its
    length; the branch returned is from ``root``, and is ``initial_moves`` itself when no shorter
    one was found).
    """
    best = len(initial_moves)
    cap_slots = 3 * (limits.max_nodes // 3)
    store = _take_store(min(FIRST_SLOTS, cap_slots), cap_slots)
    path = LrtaPath(best_moves=np.zeros(best + 2, dtype=np.int8), path_nodes=np.zeros(best + 2, dtype=np.int32),
                    path_moves=np.zeros(best + 2, dtype=np.int8), levels=np.zeros(best + 2, dtype=np.int64))
    for k, m in enumerate(encode_moves(initial_moves)):
        path.best_moves[k] = m
    scratch = ida_scratch(best + 2)
    memo = trig_memo(tree.dpsi)
    bounds = bound_params(pairs)
    if root is None:
        s0 = scenario.start
        root = NodeState(s0.x, s0.y, s0.heading, sense(tree, s0.x, s0.y, math.sin(s0.heading), math.cos(s0.heading)),
                         tree.lookback, tree.lookback)
    ctr = store.ctr
    store.px[0], store.py[0], store.ppsi[0] = root.x, root.y, root.psi
    store.sensed[0] = root.sensed
    store.h[0] = root_h(tree, heur, root.x, root.y, root.psi, int(root.sensed))
    ctr[C_BLOCKS] = 1
    ctr[C_PEAK] = 3
    ctr[C_BEST] = best
    status = ""
    t_best = 0.0
    while True:
        control = LrtaControl(visit_budget=clock.chunk(int(ctr[C_VISITS])), ni_limit=int(ni_limit),
                              trial_limit=int(limits.trials or 0),
                              can_grow=bool(store.px.shape[0] < cap_slots),
                              prune=limits.on_max_nodes == "prune", tie_break=ni_limit > 0,
                              root_sl=int(root.since_left), root_sr=int(root.since_right))
        code = kernels.lrta_run(store, path, tree, heur, bounds, control, scratch, memo)
        if ctr[C_IMPROVED]:
            ctr[C_IMPROVED] = 0
            t_best = clock.elapsed()
        if code == R_CONVERGED:
            status = STATUS_CONVERGED
            break
        if code == R_NO_IMPROVEMENT:
            status = STATUS_NO_IMPROVEMENT
            break
        if code == R_TRIALS:
            status = STATUS_TRIALS
            break
        if code == R_GROW:
            n = store.px.shape[0]
            if n >= cap_slots:
                status = STATUS_MEMORY  # the store is at the cap and a trial found it full
                break
            store = grown(store, min(2 * n, cap_slots))
            ctr = store.ctr
        why = clock.exceeded(int(ctr[C_VISITS]), int(ctr[C_TRIALS]))
        if why:
            status = why
            break
    best = int(ctr[C_BEST])
    out = LrtaOutcome(moves=decode_moves(path.best_moves[:best]), root_h=int(store.h[0]), status=status,
                       node_visits=int(ctr[C_VISITS]), node_visits_to_best=int(ctr[C_V2B]),
                       trials=int(ctr[C_TRIALS]), nodes_created=int(ctr[C_CREATED]), peak_nodes=int(ctr[C_PEAK]),
                       bound_visits=int(ctr[C_PAIR_VISITS]), bound_nodes=int(ctr[C_PAIR_NODES]),
                       time_to_best_s=t_best, prunes=int(ctr[C_PRUNES]))
    _give_back(store)
    return out
