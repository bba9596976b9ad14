"""The typed records the compiled kernels take and the counters they keep (plain Python, no compiler).

Each kernel takes a handful of these records (numba compiles named tuples of arrays and scalars
into plain structures), so a new parameter touches one record and the code that reads it, not
every call. Tree and heuristic constants are :class:`lrta_mav.planner.tree.TreeParams` and
:class:`lrta_mav.planner.hvalue.HeuristicParams`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: ``h`` of a node from which no branch can beat the best path known (terminated, dead end, culled).
INF = 1 << 30

#: The kernels callable from Python (:mod:`.source` defines them; the rest there are helpers they call).
ENTRY_POINTS = ("lrta_run", "ida_run", "subset_bound", "pair_bound", "reach_fill", "reach_frontier",
                "reach_extend")

# LRTA* counters (the int64 array LrtaStore.ctr)
C_BLOCKS = 0        # blocks of 3 slots ever allocated (high-water mark)
C_NFREE = 1         # blocks on the free list
C_VISITS = 2        # node visits (moves from node to node)
C_TRIALS = 3        # trials started from the root
C_CREATED = 4       # tree nodes created (allowed children)
C_PEAK = 5          # peak slots held
C_BEST = 6          # best depth found (moves)
C_V2B = 7           # node visits when the best was found
C_NOIMP = 8         # consecutive trials without improvement
C_IMPROVED = 9      # set to 1 when a call improved the best path
C_BACKUPS = 10      # h updates made while backing values up a trial's path
C_PAIR_VISITS = 11  # node visits spent by the exact-bound IDA* runs (included in C_VISITS)
C_PAIR_NODES = 12   # tree nodes whose h was given an exact bound
C_PRUNES = 13       # times the full store was pruned (memory-bounded LRTA*)
N_COUNTERS = 16

# lrta_run return codes
R_BUDGET = 0
R_CONVERGED = 1
R_NO_IMPROVEMENT = 2
R_GROW = 3
R_TRIALS = 4

# IDA* counters (IdaScratch.ictr and the driver's counter array)
I_BOUND = 0     # current f bound (moves)
I_DEPTH = 1     # current stack depth (-1: iteration finished)
I_VISITS = 2
I_ITER = 3
I_FOUND = 4     # depth of the goal found (0 when none yet; a goal at the root is the driver's)
I_CREATED = 5
I_NEXT = 6      # smallest f above the bound seen while pruning: the next iteration's bound
N_ICOUNTERS = 8

# ida_run return codes
IDA_BUDGET = 0
IDA_FOUND = 1
IDA_EXHAUSTED = 2


class NodeState(NamedTuple):
    """A tree node as a search sees it: ground position, air heading, sensed set, turn history."""

    x: float
    y: float
    psi: float
    sensed: int
    since_left: int
    since_right: int


class LrtaStore(NamedTuple):
    """LRTA*'s learned tree: parallel arrays over node slots (blocks of 3 siblings) and its counters.

    ``px, py, ppsi`` pose, ``sensed`` cumulative sensed set, ``h`` learned value [moves], ``child``
    first slot of the children's block (-1: not expanded), ``pflag`` 1 once the node got an exact
    bound, ``tie`` the tie-break value of :func:`lrta_mav.planner.hvalue.h_and_tie` (written only
    when the search breaks ties by it), ``freelist`` / ``stack`` block indices (free blocks; scratch
    for freeing subtrees), ``ctr`` the ``C_*`` counters. Slot 0 is the root.
    """

    px: np.ndarray
    py: np.ndarray
    ppsi: np.ndarray
    sensed: np.ndarray
    h: np.ndarray
    child: np.ndarray
    pflag: np.ndarray
    tie: np.ndarray
    freelist: np.ndarray
    stack: np.ndarray
    ctr: np.ndarray


class LrtaPath(NamedTuple):
    """The best branch found (``best_moves``, move codes), the current trial's path (nodes and moves), and
    ``levels``, a count per depth (pruning's scratch; all three at least the initial best depth + 2 long)."""

    best_moves: np.ndarray
    path_nodes: np.ndarray
    path_moves: np.ndarray
    levels: np.ndarray


class BoundParams(NamedTuple):
    """When LRTA* raises node values to exact IDA* bounds (see :class:`lrta_mav.planner.result.PairBounds`)."""

    pair_depth: int
    pair_after: int
    pair_budget: int
    exact_within: int
    exact_budget: int
    exact_left: int
    cull_first: bool


class LrtaControl(NamedTuple):
    """Stops of one ``lrta_run`` call.

    ``visit_budget`` node visits to spend, ``ni_limit`` NILRTA*'s non-improving trials (0: LRTA*),
    ``trial_limit`` trials in all (0: none); ``can_grow``: the store may be enlarged, so a trial
    is not started unless the store has room for a whole trial (``R_GROW`` instead). At the cap,
    ``prune``: free the deep part of the learned tree (memory-bounded LRTA*, see ``lrta_run``) and
    go on; else (or if that does not make room) a trial that finds the store full stops there
    (``R_GROW`` too: memory is full). ``tie_break``: of children with the same ``h``, a trial moves to
    the one with the smallest ``tie`` (NILRTA*'s rule); else to the first in the order L, S, R.
    ``root_sl`` / ``root_sr``: the root's moves since the last L / R (``lookback`` at the tree's root;
    less when the root is a node after a prefix of moves).
    """

    visit_budget: int
    ni_limit: int
    trial_limit: int
    can_grow: bool
    prune: bool
    tie_break: bool
    root_sl: int
    root_sr: int


class IdaStack(NamedTuple):
    """IDA*'s explicit depth-first stack, one entry a level: pose, sensed set, turn history, next move, move made."""

    sx: np.ndarray
    sy: np.ndarray
    spsi: np.ndarray
    ssensed: np.ndarray
    ssl: np.ndarray
    ssr: np.ndarray
    snext: np.ndarray
    smove: np.ndarray


#: Most pairs of targets a pair bound considers (16 targets: 120 pairs).
MAX_PAIRS = 120


class IdaScratch(NamedTuple):
    """Scratch space of the exact bounds: ``work`` (3 float rows) and ``iwork`` (5 int rows) hold an
    :class:`IdaStack` of at least ``depth + 2`` levels, ``ictr`` its ``I_*`` counters; ``pairs`` (3
    int rows of :data:`MAX_PAIRS`) the pair bound's masks, heuristic values and done flags. (The
    kernels allocate nothing: they run without numba's reference counting.)"""

    work: np.ndarray
    iwork: np.ndarray
    ictr: np.ndarray
    pairs: np.ndarray


#: Slots of a :class:`TrigMemo` (a power of two).
MEMO_SLOTS = 1024


class TrigMemo(NamedTuple):
    """Sines and cosines of the angles a search meets, keyed by the exact angle.

    A tree's headings are the root's plus whole numbers of ``dpsi`` (up to rounding: a few distinct
    doubles per heading), so a search meets only some hundreds of distinct angles; the kernels look
    ``sin`` and ``cos`` up here instead of computing them for every child. The value stored is the
    very ``math.sin`` / ``math.cos`` of the exact key, so results are unchanged. ``key`` is NaN in
    an empty slot; ``scale`` maps an angle to its home slot (``2 / dpsi`` slots a radian).
    """

    key: np.ndarray
    sin: np.ndarray
    cos: np.ndarray
    scale: float


def trig_memo(dpsi: float) -> TrigMemo:
    """An empty :class:`TrigMemo` for a tree of step ``dpsi``."""
    return TrigMemo(key=np.full(MEMO_SLOTS, np.nan), sin=np.zeros(MEMO_SLOTS), cos=np.zeros(MEMO_SLOTS),
                    scale=float(2.0 / dpsi))


def ida_stack(levels: int) -> IdaStack:
    """A zeroed :class:`IdaStack` of ``levels`` levels."""
    f = [np.zeros(levels) for _ in range(3)]
    i = [np.zeros(levels, dtype=np.int64) for _ in range(5)]
    return IdaStack(*f, *i)


def ida_scratch(levels: int) -> IdaScratch:
    """A zeroed :class:`IdaScratch` for stacks of ``levels`` levels."""
    return IdaScratch(work=np.zeros((3, levels)), iwork=np.zeros((5, levels), dtype=np.int64),
                      ictr=np.zeros(N_ICOUNTERS, dtype=np.int64), pairs=np.zeros((3, MAX_PAIRS), dtype=np.int64))


def lrta_store(slots: int) -> LrtaStore:
    """An empty :class:`LrtaStore` of ``slots`` node slots (a multiple of 3)."""
    return LrtaStore(px=np.zeros(slots), py=np.zeros(slots), ppsi=np.zeros(slots),
                     sensed=np.zeros(slots, dtype=np.int64), h=np.zeros(slots, dtype=np.int32),
                     child=np.full(slots, -1, dtype=np.int32), pflag=np.zeros(slots, dtype=np.int8),
                     tie=np.zeros(slots, dtype=np.int16),
                     freelist=np.zeros(slots // 3, dtype=np.int32), stack=np.zeros(slots // 3, dtype=np.int32),
                     ctr=np.zeros(N_COUNTERS, dtype=np.int64))


def grown(store: LrtaStore, slots: int) -> LrtaStore:
    """``store`` with room for ``slots`` node slots (contents kept; new children slots unexpanded)."""
    n = store.px.shape[0]
    child = np.concatenate([store.child, np.full(slots - n, -1, dtype=np.int32)])
    return LrtaStore(px=np.resize(store.px, slots), py=np.resize(store.py, slots),
                     ppsi=np.resize(store.ppsi, slots), sensed=np.resize(store.sensed, slots),
                     h=np.resize(store.h, slots), child=child, pflag=np.resize(store.pflag, slots),
                     tie=np.resize(store.tie, slots),
                     freelist=np.resize(store.freelist, slots // 3), stack=np.resize(store.stack, slots // 3),
                     ctr=store.ctr)
