"""The readable plain-Python reference of the searches in :mod:`.compiled`.

Same algorithms, same order of children (L, S, R), same tie-breaking, same counters: on the same
inputs it returns the same path, the same node visits and the same trials, only hundreds of times
slower. Tests hold the two against each other. Tree nodes are small objects here instead of
parallel arrays; the tree formulas, sensing test, look-back rule and heuristics are the very same
functions the compiled loops call.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from lrta_mav.planner.heuristics import HeuristicData, h_moves
from lrta_mav.planner.result import (
    STATUS_CONVERGED,
    STATUS_MEMORY,
    STATUS_NO_IMPROVEMENT,
    STATUS_TRIALS,
    Limits,
)
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import TreeGeometry, child_pose, next_since, sensed_bits, turn_allowed

if TYPE_CHECKING:
    from lrta_mav.planner.search import PairBounds

INF = 1 << 30


class Node:
    """A tree node: pose, targets sensed on the way (bit mask), learned ``h`` [moves], children."""

    __slots__ = ("x", "y", "psi", "sensed", "h", "children", "paired")

    def __init__(self, x: float, y: float, psi: float, sensed: int, h: int) -> None:
        self.x, self.y, self.psi, self.sensed, self.h = x, y, psi, sensed, h
        self.paired = False  # h already raised to the pair bound
        self.children: list[Node | None] | None = None  # None: not expanded; slot None: not allowed


def _h0(g: TreeGeometry, hd: HeuristicData, x: float, y: float, psi: float, sensed: int) -> int:
    if sensed == g.all_bits:
        return 0
    return int(h_moves(hd.code, x, y, psi, g.all_bits & ~sensed, g.tx, g.ty, g.ds, hd.rho, hd.width, hd.hp,
                       hd.table, hd.table_origin, hd.table_cell, hd.table_cap))


def _fmin(node: Node) -> tuple[int, int]:
    best, arg = INF, 0
    assert node.children is not None
    for m, c in enumerate(node.children):
        if c is not None and c.h < INF and c.h + 1 < best:
            best, arg = c.h + 1, m
    return best, arg


def _count(node: Node) -> int:
    if node.children is None:
        return 0
    return 3 + sum(_count(c) for c in node.children if c is not None)


class _Budget(Exception):
    """The IDA* visit budget of a bound ran out."""


def subset_bound_reference(g: TreeGeometry, hd: HeuristicData, x: float, y: float, psi: float, sensed: int,
                           sl: int, sr: int, mask: int, lo: int, upper: int, budget: int) -> tuple[int, int]:
    """IDA* lower bound on the moves to sense every target of ``mask``; mirrors :func:`compiled.subset_bound`."""
    s0 = sensed & mask
    if s0 == mask:
        return 0, 0
    visits = 0
    nxt = INF

    def dfs(x: float, y: float, psi: float, sb0: int, sl: int, sr: int, depth: int, bound: int) -> bool:
        nonlocal visits, nxt
        for m in range(3):
            if not turn_allowed(m, sl, sr, g.lookback):
                continue
            x2, y2, p2 = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
            sb = sb0 | (sensed_bits(x2, y2, p2, g.tx, g.ty, g.half_length, g.half_width, g.eps) & mask)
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
            hv = int(h_moves(hd.code, x2, y2, p2, mask & ~sb, g.tx, g.ty, g.ds, hd.rho, hd.width, hd.hp,
                             hd.table, hd.table_origin, hd.table_cell, hd.table_cap))
            if gd + hv > bound:
                nxt = min(nxt, gd + hv)
                continue
            visits += 1
            if visits >= budget:  # the compiled loop stops at its next step
                raise _Budget
            sl2, sr2 = next_since(m, sl, sr, g.lookback)
            if dfs(x2, y2, p2, sb, sl2, sr2, gd, bound):
                return True
        return False

    hv0 = int(h_moves(hd.code, x, y, psi, mask & ~s0, g.tx, g.ty, g.ds, hd.rho, hd.width, hd.hp, hd.table,
                      hd.table_origin, hd.table_cell, hd.table_cap))
    b = max(1, lo, hv0)
    while True:
        if b >= upper:
            return upper, visits
        if visits >= budget:
            return b, visits
        nxt = INF
        try:
            if dfs(x, y, psi, s0, sl, sr, 0, b):
                return b, visits
        except _Budget:
            return b, visits
        b = max(b + 1, nxt)


def pair_bound_reference(g: TreeGeometry, hd: HeuristicData, x: float, y: float, psi: float, sensed: int,
                         sl: int, sr: int, unsensed: int, lo: int, upper: int, budget: int) -> tuple[int, int]:
    """Exact-pair lower bound at a node; mirrors :func:`compiled.pair_bound`."""
    idx = [i for i in range(g.tx.shape[0]) if (unsensed >> i) & 1]
    if not idx:
        return 0, 0
    if len(idx) <= 2:
        return subset_bound_reference(g, hd, x, y, psi, sensed, sl, sr, unsensed, lo, upper, budget)
    masks = [(1 << i) | (1 << j) for a, i in enumerate(idx) for j in idx[a + 1:]]
    hs = [int(h_moves(hd.code, x, y, psi, mk, g.tx, g.ty, g.ds, hd.rho, hd.width, hd.hp, hd.table,
                      hd.table_origin, hd.table_cell, hd.table_cap)) for mk in masks]
    order = sorted(range(len(masks)), key=lambda q: (-hs[q], q))  # hardest first, ties by index
    low, visits = lo, 0
    for q in order:
        if visits >= budget:
            break
        r, v = subset_bound_reference(g, hd, x, y, psi, sensed, sl, sr, masks[q], low, upper, budget - visits)
        visits += v
        low = max(low, r)
        if low >= upper:
            break
    return low, visits


def lrta_reference(scenario: Scenario, g: TreeGeometry, hd: HeuristicData, initial_moves: str,
                   limits: Limits, clock: Any, ni_limit: int,
                   pairs: PairBounds | None = None) -> tuple[str, int, str, dict]:
    """LRTA* (``ni_limit == 0``) or NILRTA* trials from the root; mirrors :func:`compiled.lrta_run`."""
    if pairs is None:
        from lrta_mav.planner.search import NO_PAIR_BOUNDS

        pairs = NO_PAIR_BOUNDS
    bounds_on = pairs.depth >= 0 or pairs.exact_within > 0
    s0 = scenario.start
    root_sensed = sensed_bits(s0.x, s0.y, s0.heading, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    root = Node(s0.x, s0.y, s0.heading, root_sensed, _h0(g, hd, s0.x, s0.y, s0.heading, root_sensed))
    best = len(initial_moves)
    best_moves = initial_moves
    visits = trials = created = noimp = 0
    v2b = pair_visits = pair_nodes = 0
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
        trials += 1
        improved = False
        node, depth, sl, sr = root, 0, g.lookback, g.lookback
        path = [root]
        moves: list[int] = []
        while True:
            if node.sensed == g.all_bits:
                node.h = 0
                if depth < best:
                    best, best_moves, v2b, improved = depth, "".join("LSR"[m] for m in moves), visits, True
                    t_best = time.perf_counter() - clock.t0
                break
            if bounds_on and not node.paired and visits >= pairs.after and (
                    depth <= pairs.depth or (best - depth <= pairs.exact_within
                                             and bin(g.all_bits & ~node.sensed).count("1") <= pairs.exact_left)):
                node.paired = True
                pair_nodes += 1
                if depth <= pairs.depth:
                    pb, pv = pair_bound_reference(g, hd, node.x, node.y, node.psi, node.sensed, sl, sr,
                                                  g.all_bits & ~node.sensed, node.h, best - depth,
                                                  pairs.budget)
                else:
                    pb, pv = subset_bound_reference(g, hd, node.x, node.y, node.psi, node.sensed, sl, sr,
                                                    g.all_bits & ~node.sensed, node.h, best - depth,
                                                    pairs.exact_budget)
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
                    if not turn_allowed(m, sl, sr, g.lookback):
                        kids.append(None)
                        continue
                    x2, y2, p2 = child_pose(node.x, node.y, node.psi, m, g.dpsi, g.chord, g.ds)
                    sb = node.sensed | sensed_bits(x2, y2, p2, g.tx, g.ty, g.half_length, g.half_width, g.eps)
                    kids.append(Node(x2, y2, p2, sb, _h0(g, hd, x2, y2, p2, sb)))
                    created += 1
                node.children = kids
                held += 3
                peak = max(peak, held)
            if bounds_on and visits >= pairs.after:
                for c in node.children:  # pathmax downwards: a child needs one move less at least
                    if c is not None and c.h < node.h - 1:
                        c.h = node.h - 1
            fmin, arg = _fmin(node)
            node.h = max(node.h, fmin)
            if node.h >= INF or depth + node.h >= best:
                break
            nxt = node.children[arg]
            assert nxt is not None
            node = nxt
            moves.append(arg)
            sl, sr = next_since(arg, sl, sr, g.lookback)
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
    lb = best if status == STATUS_CONVERGED else min(best, root.h)
    return best_moves, lb, status, dict(node_visits=visits, node_visits_to_best=v2b, trials=trials,
                                        nodes_created=created, peak_nodes=peak, time_to_best_s=t_best,
                                        pair_visits=pair_visits, pair_nodes=pair_nodes)


def ida_reference(scenario: Scenario, g: TreeGeometry, hd: HeuristicData, upper: int,
                  clock: Any) -> tuple[list[int] | None, int, str, dict]:
    """IDA* for a goal shallower than ``upper``; mirrors :func:`compiled.ida_run` and its driver."""
    s0 = scenario.start
    root_sensed = sensed_bits(s0.x, s0.y, s0.heading, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    counters = {"visits": 0, "created": 0, "iters": 0, "next": INF}
    moves: list[int] = []

    def pruned(f: int) -> None:  # the smallest f above the bound becomes the next bound
        counters["next"] = min(counters["next"], f)

    def dfs(x: float, y: float, psi: float, sensed: int, sl: int, sr: int, depth: int, bound: int) -> bool:
        for m in range(3):
            if not turn_allowed(m, sl, sr, g.lookback):
                continue
            x2, y2, p2 = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
            sb = sensed | sensed_bits(x2, y2, p2, g.tx, g.ty, g.half_length, g.half_width, g.eps)
            counters["created"] += 1
            gd = depth + 1
            if sb == g.all_bits:
                if gd > bound:
                    pruned(gd)
                    continue
                moves.append(m)
                counters["visits"] += 1
                return True
            if gd >= bound:
                pruned(gd + 1)
                continue
            hv = _h0(g, hd, x2, y2, p2, sb)
            if gd + hv > bound:
                pruned(gd + hv)
                continue
            counters["visits"] += 1
            moves.append(m)
            sl2, sr2 = next_since(m, sl, sr, g.lookback)
            if dfs(x2, y2, p2, sb, sl2, sr2, gd, bound):
                return True
            moves.pop()
        return False

    bound = max(1, _h0(g, hd, s0.x, s0.y, s0.heading, root_sensed))
    while bound < upper:
        counters["iters"] += 1
        why = clock.exceeded(counters["visits"], counters["iters"])
        if why:
            return None, bound, why, dict(node_visits=counters["visits"], trials=counters["iters"],
                                          nodes_created=counters["created"], peak_nodes=bound + 1)
        moves.clear()
        counters["next"] = INF
        if dfs(s0.x, s0.y, s0.heading, root_sensed, g.lookback, g.lookback, 0, bound):
            return list(moves), len(moves), STATUS_CONVERGED, dict(
                node_visits=counters["visits"], trials=counters["iters"],
                nodes_created=counters["created"], peak_nodes=bound + 1)
        bound = max(bound + 1, counters["next"])
    return None, upper, STATUS_CONVERGED, dict(node_visits=counters["visits"], trials=counters["iters"],
                                               nodes_created=counters["created"], peak_nodes=upper + 1)
