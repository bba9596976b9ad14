"""The readable plain-Python reference of LRTA* / NILRTA* and the exact bounds in the compiled kernels.

Same algorithms, same order of children (L, S, R), same tie-breaking, same counters: on the same
inputs it returns the same path, the same node visits and the same trials as
:func:`lrta_mav.planner.lrta.lrta_compiled`, only hundreds of times slower. Tests hold the two
against each other. Tree nodes are small objects here instead of parallel arrays; the tree
formulas, sensing test, look-back rule and heuristic are the very functions the kernels compile.
The plain-Python IDA* is :func:`lrta_mav.planner.exact.ida_reference`.
"""

from __future__ import annotations

import math

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.hvalue import NO_CUT, HeuristicParams, h_and_tie, h_value
from lrta_mav.planner.kernels.records import INF, NodeState
from lrta_mav.planner.lrta import LrtaOutcome, root_h
from lrta_mav.planner.result import (
    STATUS_CONVERGED,
    STATUS_MEMORY,
    STATUS_NO_IMPROVEMENT,
    STATUS_TRIALS,
    Limits,
    PairBounds,
)
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import TreeParams, child_pose, decode_moves, next_since, sense, turn_allowed


class Node:
    """A tree node: pose, targets sensed on the way (bit mask), learned ``h`` [moves], children."""

    __slots__ = ("x", "y", "psi", "sensed", "h", "tie", "children", "paired")

    def __init__(self, x: float, y: float, psi: float, sensed: int, h: int, tie: int = 0) -> None:
        self.x, self.y, self.psi, self.sensed, self.h, self.tie = x, y, psi, sensed, h, tie
        self.paired = False  # h already raised to an exact bound
        self.children: list[Node | None] | None = None  # None: not expanded; slot None: not allowed


def _fmin(node: Node, tie_break: bool = False) -> tuple[int, int]:
    """The smallest ``h + 1`` over the children and the move to it: ties by ``tie`` when ``tie_break``
    (NILRTA*), then by the order L, S, R."""
    best, arg, tmin = INF, 0, 0
    assert node.children is not None
    for m, c in enumerate(node.children):
        if c is not None and c.h < INF and (c.h + 1 < best or (tie_break and c.h + 1 == best and c.tie < tmin)):
            best, arg, tmin = c.h + 1, m, c.tie
    return best, arg


def _count(node: Node) -> int:
    if node.children is None:
        return 0
    return 3 + sum(_count(c) for c in node.children if c is not None)


def _prune(root: Node, keep_blocks: int, levels: int) -> int:
    """Mirror of the ``prune_deep`` kernel: free below the deepest level keeping at most ``keep_blocks``
    expanded nodes; returns the slots freed."""
    counts = [0] * levels
    stack = [(root, 0)]
    while stack:
        n, d = stack.pop()
        if n.children is None or d >= levels:
            continue
        counts[d] += 1
        stack.extend((c, d + 1) for c in n.children if c is not None)
    keep, total = 0, 0
    for d in range(levels):
        if total + counts[d] > keep_blocks:
            break
        total += counts[d]
        keep = d
    freed = 0
    stack = [(root, 0)]
    while stack:
        n, d = stack.pop()
        if n.children is None:
            continue
        if d == keep + 1:
            freed += _count(n)
            n.children = None
            continue
        stack.extend((c, d + 1) for c in n.children if c is not None)
    return freed


class _Budget(Exception):
    """The IDA* visit budget of a bound ran out."""


def subset_bound_reference(node: NodeState, mask: int, lo: int, upper: int, budget: int, tree: TreeParams,
                           heur: HeuristicParams, cull_first: bool = False) -> tuple[int, int]:
    """IDA* lower bound on the moves to sense every target of ``mask``; mirrors the ``exact_bound`` kernel
    (``subset_bound`` without ``cull_first``)."""
    s0 = node.sensed & mask
    if s0 == mask:
        return 0, 0
    visits = 0
    nxt = INF

    def dfs(x: float, y: float, psi: float, sb0: int, sl: int, sr: int, depth: int, bound: int) -> bool:
        nonlocal visits, nxt
        for m in range(3):
            if not turn_allowed(m, sl, sr, tree.lookback):
                continue
            x2, y2, p2 = child_pose(x, y, psi, m, tree)
            s2, c2 = math.sin(p2), math.cos(p2)
            sb = sb0 | (sense(tree, x2, y2, s2, c2) & mask)
            gd = depth + 1
            if sb == mask:
                if gd > bound:
                    nxt = min(nxt, gd)
                    continue
                visits += 1
                return True
            if gd >= bound:
                nxt = min(nxt, gd + 1)
                continue
            hv = h_value(tree, heur, x2, y2, s2, c2, mask & ~sb)
            if gd + hv > bound:
                nxt = min(nxt, gd + hv)
                continue
            visits += 1
            if visits >= budget:  # the compiled loop stops at its next step
                raise _Budget
            sl2, sr2 = next_since(m, sl, sr, tree.lookback)
            if dfs(x2, y2, p2, sb, sl2, sr2, gd, bound):
                return True
        return False

    hv0 = h_value(tree, heur, node.x, node.y, math.sin(node.psi), math.cos(node.psi), mask & ~s0)
    b = max(1, lo, hv0)
    if cull_first and b < upper - 1:  # one pass at upper - 1: can the node beat upper at all?
        nxt = INF
        try:
            if not dfs(node.x, node.y, node.psi, s0, node.since_left, node.since_right, 0, upper - 1):
                return upper, visits
        except _Budget:
            pass  # the loop below returns b at once, as the kernel does
    while True:
        if b >= upper:
            return upper, visits
        if visits >= budget:
            return b, visits
        nxt = INF
        try:
            if dfs(node.x, node.y, node.psi, s0, node.since_left, node.since_right, 0, b):
                return b, visits
        except _Budget:
            return b, visits
        b = max(b + 1, nxt)


def pair_bound_reference(node: NodeState, unsensed: int, lo: int, upper: int, budget: int, tree: TreeParams,
                         heur: HeuristicParams) -> tuple[int, int]:
    """Exact-pair lower bound at a node; mirrors the ``pair_bound`` kernel."""
    idx = [i for i in range(tree.tx.shape[0]) if (unsensed >> i) & 1]
    if not idx:
        return 0, 0
    if len(idx) <= 2:
        return subset_bound_reference(node, unsensed, lo, upper, budget, tree, heur)
    masks = [(1 << i) | (1 << j) for a, i in enumerate(idx) for j in idx[a + 1:]]
    s, c = math.sin(node.psi), math.cos(node.psi)
    hs = [h_value(tree, heur, node.x, node.y, s, c, mk) for mk in masks]
    order = sorted(range(len(masks)), key=lambda q: (-hs[q], q))  # hardest first, ties by index
    low, visits = lo, 0
    for q in order:
        if visits >= budget:
            break
        r, v = subset_bound_reference(node, masks[q], low, upper, budget - visits, tree, heur)
        visits += v
        low = max(low, r)
        if low >= upper:
            break
    return low, visits


def lrta_reference(scenario: Scenario, tree: TreeParams, heur: HeuristicParams, initial_moves: str,
                   limits: Limits, clock: SearchClock, ni_limit: int, pairs: PairBounds,
                   start: NodeState | None = None) -> LrtaOutcome:
    """LRTA* (``ni_limit == 0``) or NILRTA* trials from the root (or from ``start``, as ``lrta_compiled``'s
    ``root``); mirrors the ``lrta_run`` kernel and its driver."""
    bounds_on = pairs.depth >= 0 or pairs.exact_within > 0
    all_bits = tree.all_bits
    lookback = tree.lookback
    if start is None:
        s0 = scenario.start
        start = NodeState(s0.x, s0.y, s0.heading, sense(tree, s0.x, s0.y, math.sin(s0.heading), math.cos(s0.heading)),
                          lookback, lookback)
    root = Node(start.x, start.y, start.psi, start.sensed,
                root_h(tree, heur, start.x, start.y, start.psi, start.sensed))
    tie_break = ni_limit > 0  # NILRTA*'s tie-break (the kernel's LrtaControl.tie_break)
    best = len(initial_moves)
    best_moves = initial_moves
    visits = trials = created = noimp = 0
    v2b = pair_visits = pair_nodes = prunes = 0
    held = peak = 3  # the root's block, as the compiled store counts slots
    t_best = 0.0
    status = ""
    while True:
        if root.h >= best:
            status = STATUS_CONVERGED
            break
        if ni_limit > 0 and noimp >= ni_limit:
            status = STATUS_NO_IMPROVEMENT
            break
        if limits.trials and trials >= limits.trials:
            status = STATUS_TRIALS
            break
        why = clock.exceeded(visits, trials)
        if why:
            status = why
            break
        if limits.on_max_nodes == "prune" and limits.max_nodes // 3 - held // 3 <= best:
            held -= _prune(root, limits.max_nodes // 3 // 2, len(initial_moves) + 2)
            prunes += 1
        trials += 1
        improved = False
        node, depth, sl, sr = root, 0, start.since_left, start.since_right
        path = [root]
        moves: list[int] = []
        while True:
            if node.sensed == all_bits:
                node.h = 0
                if depth < best:
                    best, best_moves, v2b, improved = depth, decode_moves(moves), visits, True
                    t_best = clock.elapsed()
                break
            if bounds_on and not node.paired and visits >= pairs.after and (
                    depth <= pairs.depth or (best - depth <= pairs.exact_within
                                             and bin(all_bits & ~node.sensed).count("1") <= pairs.exact_left)):
                node.paired = True
                pair_nodes += 1
                here = NodeState(node.x, node.y, node.psi, node.sensed, sl, sr)
                if depth <= pairs.depth:
                    pb, pv = pair_bound_reference(here, all_bits & ~node.sensed, node.h, best - depth,
                                                  pairs.budget, tree, heur)
                else:
                    pb, pv = subset_bound_reference(here, all_bits & ~node.sensed, node.h, best - depth,
                                                    pairs.exact_budget, tree, heur, pairs.cull_first)
                visits += pv
                pair_visits += pv
                node.h = max(node.h, pb)
            if depth + node.h >= best:
                break
            if node.children is None:
                if held + 3 > limits.max_nodes:
                    status = STATUS_MEMORY
                    break
                kids: list[Node | None] = []
                for m in range(3):
                    if not turn_allowed(m, sl, sr, lookback):
                        kids.append(None)
                        continue
                    x2, y2, p2 = child_pose(node.x, node.y, node.psi, m, tree)
                    s2, c2 = math.sin(p2), math.cos(p2)
                    sb = node.sensed | sense(tree, x2, y2, s2, c2)
                    h, tie = (0, 0) if sb == all_bits else h_and_tie(tree, heur, x2, y2, s2, c2, all_bits & ~sb,
                                                                     NO_CUT)
                    kids.append(Node(x2, y2, p2, sb, h, tie))
                    created += 1
                node.children = kids
                held += 3
                peak = max(peak, held)
            if bounds_on and visits >= pairs.after:
                for c in node.children:  # pathmax downwards: a child needs one move less at least
                    if c is not None and c.h < node.h - 1:
                        c.h = node.h - 1
            fmin, arg = _fmin(node, tie_break)
            node.h = max(node.h, fmin)
            if node.h >= INF or depth + node.h >= best:
                break
            nxt = node.children[arg]
            assert nxt is not None
            node = nxt
            moves.append(arg)
            sl, sr = next_since(arg, sl, sr, lookback)
            depth += 1
            path.append(node)
            visits += 1
        for d in range(depth, -1, -1):
            n = path[d]
            old = n.h
            if n.children is not None:
                n.h = max(n.h, _fmin(n)[0])
            if n.h < INF and d + n.h >= best:
                n.h = INF
            if n.h >= INF and n.children is not None:
                held -= _count(n)
                n.children = None
            if n.h == old and d < depth:
                break
        noimp = 0 if improved else noimp + 1
        if status:
            break
    return LrtaOutcome(moves=best_moves, root_h=root.h, status=status, node_visits=visits, node_visits_to_best=v2b,
                       trials=trials, nodes_created=created, peak_nodes=peak, bound_visits=pair_visits,
                       bound_nodes=pair_nodes, time_to_best_s=t_best, prunes=prunes)
