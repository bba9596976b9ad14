"""Exact IDA*: iterative deepening on ``g + h`` from any node, compiled or in plain Python.

Used as the ``astar`` algorithm, by the initial path (a leg to one target that pursuit missed) and
by tests (the exact remaining depth from a node). The compiled driver calls the resumable
``ida_run`` kernel chunk by chunk; :func:`ida_reference` is its plain-Python twin with the same
child order, pruning, counters and next-bound rule.
"""

from __future__ import annotations

from dataclasses import dataclass

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.hvalue import HeuristicParams, h_value
from lrta_mav.planner.kernels import Kernels
from lrta_mav.planner.kernels.records import (
    I_BOUND,
    I_CREATED,
    I_DEPTH,
    I_FOUND,
    I_ITER,
    I_NEXT,
    I_VISITS,
    IDA_BUDGET,
    IDA_FOUND,
    INF,
    N_ICOUNTERS,
    NodeState,
    ida_stack,
    trig_memo,
)
from lrta_mav.planner.result import STATUS_CONVERGED, STATUS_NODE_VISITS
from lrta_mav.planner.tree import TreeParams, child_pose, next_since, sense, turn_allowed

#: Node visits per compiled call when no clock decides.
CHUNK_VISITS = 200_000


@dataclass
class IdaOutcome:
    """What an exact search found.

    Attributes
    ----------
    moves : list of int or None
        An optimal branch's move codes from the root, or ``None`` (no goal shallower than
        ``upper``, or stopped before one was found).
    lower_bound : int
        Proven lower bound on the depth of a goal [moves] (``upper`` when none is shallower).
    status : str
        ``converged`` (the search finished) or the limit that stopped it.
    node_visits, iterations, nodes_created, peak_nodes : int
        Counters.
    """

    moves: list[int] | None
    lower_bound: int
    status: str
    node_visits: int
    iterations: int
    nodes_created: int
    peak_nodes: int


def _root_h(tree: TreeParams, heur: HeuristicParams, root: NodeState, goal: int) -> int:
    import math

    if root.sensed & goal == goal:
        return 0
    return int(h_value(tree, heur, root.x, root.y, math.sin(root.psi), math.cos(root.psi), goal & ~root.sensed))


def ida_compiled(kernels: Kernels, tree: TreeParams, heur: HeuristicParams, root: NodeState, upper: int,
                 clock: SearchClock | None, max_visits: int | None = None, goal: int | None = None) -> IdaOutcome:
    """Exact search for a node shallower than ``upper`` that has sensed every target of ``goal``.

    ``goal`` defaults to every target. Stops early at the ``clock``'s limits or after
    ``max_visits`` node visits (then ``moves`` is ``None`` and ``lower_bound`` the bound reached).
    """
    import numpy as np

    goal = tree.all_bits if goal is None else goal
    st = ida_stack(upper + 2)
    memo = trig_memo(tree.dpsi)
    ctr = np.zeros(N_ICOUNTERS, dtype=np.int64)
    bound = max(1, _root_h(tree, heur, root, goal))
    found: list[int] | None = None
    while bound < upper:
        ctr[I_BOUND] = bound
        ctr[I_DEPTH] = 0
        ctr[I_NEXT] = INF
        ctr[I_ITER] += 1
        st.sx[0], st.sy[0], st.spsi[0] = root.x, root.y, root.psi
        st.ssensed[0], st.ssl[0], st.ssr[0], st.snext[0] = root.sensed & goal, root.since_left, root.since_right, 0
        code = IDA_BUDGET
        while code == IDA_BUDGET:
            budget = CHUNK_VISITS if clock is None else clock.chunk(int(ctr[I_VISITS]))
            if max_visits is not None:
                budget = min(budget, max(1, max_visits - int(ctr[I_VISITS])))
            code = kernels.ida_run(st, ctr, tree, heur, goal, budget, memo)
            if code == IDA_BUDGET:
                why = clock.exceeded(int(ctr[I_VISITS]), int(ctr[I_ITER])) if clock else None
                if max_visits is not None and ctr[I_VISITS] >= max_visits:
                    why = STATUS_NODE_VISITS
                if why:
                    return IdaOutcome(None, bound, why, int(ctr[I_VISITS]), int(ctr[I_ITER]),
                                      int(ctr[I_CREATED]), bound + 1)
        if code == IDA_FOUND:
            found = [int(v) for v in st.smove[:int(ctr[I_FOUND])]]
            break
        bound = max(bound + 1, int(ctr[I_NEXT]))
    lb = len(found) if found is not None else upper
    return IdaOutcome(found, lb, STATUS_CONVERGED, int(ctr[I_VISITS]), int(ctr[I_ITER]), int(ctr[I_CREATED]),
                      min(bound, upper) + 1)


def ida_reference(tree: TreeParams, heur: HeuristicParams, root: NodeState, upper: int,
                  clock: SearchClock | None, max_visits: int | None = None, goal: int | None = None) -> IdaOutcome:
    """Plain-Python twin of :func:`ida_compiled` (same results and counters)."""
    import math

    goal = tree.all_bits if goal is None else goal
    caps = [c for c in (max_visits, clock.limits.node_visits if clock else None) if c is not None]
    cap = min(caps) if caps else None
    counters = {"visits": 0, "created": 0, "iters": 0, "next": INF}
    moves: list[int] = []

    class _Stop(Exception):
        pass

    def pruned(f: int) -> None:  # the smallest f above the bound becomes the next bound
        counters["next"] = min(counters["next"], f)

    def dfs(x: float, y: float, psi: float, sensed: int, sl: int, sr: int, depth: int, bound: int) -> bool:
        for m in range(3):
            if cap is not None and counters["visits"] >= cap:  # where the compiled loop checks its budget
                raise _Stop
            if not turn_allowed(m, sl, sr, tree.lookback):
                continue
            x2, y2, p2 = child_pose(x, y, psi, m, tree)
            s2, c2 = math.sin(p2), math.cos(p2)
            sb = sensed | (sense(tree, x2, y2, s2, c2) & goal)
            counters["created"] += 1
            gd = depth + 1
            if sb == goal:
                if gd > bound:
                    pruned(gd)
                    continue
                moves.append(m)
                counters["visits"] += 1
                return True
            if gd >= bound:
                pruned(gd + 1)
                continue
            hv = h_value(tree, heur, x2, y2, s2, c2, goal & ~sb)
            if gd + hv > bound:
                pruned(gd + hv)
                continue
            counters["visits"] += 1
            moves.append(m)
            sl2, sr2 = next_since(m, sl, sr, tree.lookback)
            if dfs(x2, y2, p2, sb, sl2, sr2, gd, bound):
                return True
            moves.pop()
        return False

    bound = max(1, _root_h(tree, heur, root, goal))
    while bound < upper:
        counters["iters"] += 1
        why = clock.exceeded(counters["visits"], counters["iters"]) if clock else None
        if why:
            return IdaOutcome(None, bound, why, counters["visits"], counters["iters"], counters["created"],
                              bound + 1)
        moves.clear()
        counters["next"] = INF
        try:
            hit = dfs(root.x, root.y, root.psi, root.sensed & goal, root.since_left, root.since_right, 0, bound)
        except _Stop:
            return IdaOutcome(None, bound, STATUS_NODE_VISITS, counters["visits"], counters["iters"],
                              counters["created"], bound + 1)
        if hit:
            return IdaOutcome(list(moves), len(moves), STATUS_CONVERGED, counters["visits"], counters["iters"],
                              counters["created"], bound + 1)
        bound = max(bound + 1, counters["next"])
    return IdaOutcome(None, upper, STATUS_CONVERGED, counters["visits"], counters["iters"], counters["created"],
                      upper + 1)
