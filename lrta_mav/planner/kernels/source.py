"""The search kernels: LRTA* / NILRTA* trials, IDA*, the exact bounds and the first-sensing table loops.

Plain Python over numpy arrays and the records of :mod:`.records`; :mod:`.jit` compiles these
functions with numba just in time and :mod:`.aot` ahead of time, into the same machine code. The
tree formulas, the sensing test, the look-back rule and the heuristic are the functions of
:mod:`lrta_mav.planner.tree` and :mod:`lrta_mav.planner.hvalue`, called, not re-derived.

All kernels are resumable where they can run long: their state lives in arrays owned by the
caller, and each call stops after a budget of node visits, so the driver can check the clock,
a stop callback and memory between calls. Heuristic values are whole moves; ``INF`` marks a node
from which no branch can beat the best path known (a terminated branch, a dead end, a culled node).
"""

from __future__ import annotations

import math

import numpy as np

from lrta_mav.planner.hvalue import HeuristicParams, h_and_tie, h_bounded, h_value
from lrta_mav.planner.kernels.records import (
    C_BACKUPS,
    C_BEST,
    C_BLOCKS,
    C_CREATED,
    C_IMPROVED,
    C_NFREE,
    C_NOIMP,
    C_PAIR_NODES,
    C_PAIR_VISITS,
    C_PEAK,
    C_PRUNES,
    C_TRIALS,
    C_V2B,
    C_VISITS,
    I_BOUND,
    I_CREATED,
    I_DEPTH,
    I_FOUND,
    I_NEXT,
    I_VISITS,
    IDA_BUDGET,
    IDA_EXHAUSTED,
    IDA_FOUND,
    INF,
    R_BUDGET,
    R_CONVERGED,
    R_GROW,
    R_NO_IMPROVEMENT,
    R_TRIALS,
    BoundParams,
    IdaScratch,
    IdaStack,
    LrtaControl,
    LrtaPath,
    LrtaStore,
    NodeState,
    TrigMemo,
)
from lrta_mav.planner.tree import (
    TreeParams,
    child_pose,
    child_pose_sc,
    move_angle,
    next_since,
    sense_new,
    senses_all,
    turn_allowed,
)


def _alloc_block(store: LrtaStore, cap_blocks: int) -> int:
    ctr = store.ctr
    if ctr[C_NFREE] > 0:
        ctr[C_NFREE] -= 1
        return int(store.freelist[ctr[C_NFREE]])
    if ctr[C_BLOCKS] >= cap_blocks:
        return -1
    b = int(ctr[C_BLOCKS])
    ctr[C_BLOCKS] += 1
    return b


def _free_subtree(node: int, store: LrtaStore) -> None:
    """Return every block below ``node`` to the free list and make ``node`` a leaf."""
    child = store.child
    if child[node] < 0:
        return
    stack = store.stack
    freelist = store.freelist
    ctr = store.ctr
    top = 0
    stack[top] = child[node] // 3
    top += 1
    child[node] = -1
    while top > 0:
        top -= 1
        b = stack[top]
        for k in range(3):
            c = 3 * b + k
            if child[c] >= 0:
                stack[top] = child[c] // 3
                top += 1
                child[c] = -1
        freelist[ctr[C_NFREE]] = b
        ctr[C_NFREE] += 1


def sincos(memo: TrigMemo, a: float) -> tuple[float, float]:
    """``(sin a, cos a)``, from ``memo`` when ``a`` was met before (linear probing over 8 slots)."""
    mask = memo.key.shape[0] - 1
    k = int(math.floor(a * memo.scale + 0.5)) & mask
    for probe in range(8):
        j = (k + probe) & mask
        key = memo.key[j]
        if key == a:
            return memo.sin[j], memo.cos[j]
        if key != key:  # an empty slot (NaN): remember this angle here
            s = math.sin(a)
            c = math.cos(a)
            memo.key[j] = a
            memo.sin[j] = s
            memo.cos[j] = c
            return s, c
    return math.sin(a), math.cos(a)


def prune_deep(store: LrtaStore, path: LrtaPath, keep_blocks: int) -> int:
    """Free the learned tree below the deepest level that keeps at most ``keep_blocks`` expanded nodes.

    Counts the expanded nodes per depth, finds the largest ``k`` with at most ``keep_blocks`` of them
    at depths ``0..k``, and frees the subtrees of the expanded nodes at depth ``k + 1``: those nodes
    (and everything above) keep their learned values, the ones below are dropped and relearned if
    trials come back. Returns ``k``. Uses ``path``'s arrays as its depth-first stack.
    """
    child = store.child
    counts = path.levels
    nodes = path.path_nodes
    nxt = path.path_moves
    nd = counts.shape[0]
    for d in range(nd):
        counts[d] = 0
    if child[0] < 0:
        return 0
    # pass 1: expanded nodes per depth
    d = 0
    nodes[0] = 0
    nxt[0] = 0
    counts[0] = 1
    while d >= 0:
        if nxt[d] > 2:
            d -= 1
            continue
        c = child[nodes[d]] + nxt[d]
        nxt[d] += 1
        if child[c] >= 0 and d + 1 < nd:
            d += 1
            nodes[d] = c
            nxt[d] = 0
            counts[d] += 1
    keep = 0
    total = 0
    for d in range(nd):
        if total + counts[d] > keep_blocks:
            break
        total += counts[d]
        keep = d
    # pass 2: free below the expanded nodes at depth keep + 1
    d = 0
    nodes[0] = 0
    nxt[0] = 0
    while d >= 0:
        if nxt[d] > 2:
            d -= 1
            continue
        c = child[nodes[d]] + nxt[d]
        nxt[d] += 1
        if child[c] < 0:
            continue
        if d + 1 == keep + 1:
            _free_subtree(c, store)
        else:
            d += 1
            nodes[d] = c
            nxt[d] = 0
    return keep


def popcount(v: int) -> int:
    """Number of set bits of ``v``."""
    n = 0
    while v:
        v &= v - 1
        n += 1
    return n


def lrta_run(store: LrtaStore, path: LrtaPath, tree: TreeParams, heur: HeuristicParams, bounds: BoundParams,
             control: LrtaControl, scratch: IdaScratch, memo: TrigMemo) -> int:
    """Run LRTA* trials until convergence, a limit, or ``control.visit_budget`` more node visits.

    Slot 0 is the root (block 0), with the turn history ``control.root_sl``, ``control.root_sr``.
    ``control.ni_limit > 0`` makes it NILRTA* (stop after that many
    consecutive trials without a shorter path). Returns one of the ``R_*`` codes; ``R_GROW`` when
    the store is full (the driver grows it or stops).

    Exact bounds (``bounds.pair_depth >= 0`` or ``bounds.exact_within > 0``): once
    ``bounds.pair_after`` node visits have been made, a trial that reaches a node not yet bounded
    (``pflag == 0``) raises its ``h``, once, to :func:`pair_bound` if the node's depth is
    ``<= pair_depth`` (at most ``pair_budget`` IDA* visits), else to the :func:`subset_bound` of all
    its unsensed targets (the exact remaining depth, at most ``exact_budget`` IDA* visits) if it is
    within ``exact_within`` moves of the best depth and has at most ``exact_left`` targets left;
    IDA* visits are counted in ``C_VISITS`` and in ``C_PAIR_VISITS``. From then on every expanded
    node also passes ``h - 1`` down to its children (pathmax), so a raised bound reaches the whole
    subtree. ``scratch`` holds stacks of at least ``best + 2`` levels.

    Memory-bounded (``control.prune``): when, at the cap, the store has no room for a whole trial, the
    learned tree is cut below the deepest level that keeps at most half the store
    (:func:`prune_deep`); values from there up are kept, so no bound is lost, and the ones below are
    relearned as trials return. The cap then never ends the search.

    A new child's ``h`` is exact only up to ``best - depth - 2``: above it the child is culled at
    once, and stays culled (``best`` only falls), and a parent's minimum over children comes from an
    exactly valued child unless all are culled; so decisions, and every counter, are those of exact
    values (the plain-Python twin computes exact ones, and the tests compare the two).
    """
    px = store.px
    py = store.py
    ppsi = store.ppsi
    sensed = store.sensed
    h = store.h
    child = store.child
    pflag = store.pflag
    tie = store.tie
    tie_break = control.tie_break
    ctr = store.ctr
    best_moves = path.best_moves
    path_nodes = path.path_nodes
    path_moves = path.path_moves
    all_bits = tree.all_bits
    lookback = tree.lookback
    cap_blocks = h.shape[0] // 3
    stop_visits = ctr[C_VISITS] + control.visit_budget
    bounds_on = bounds.pair_depth >= 0 or bounds.exact_within > 0
    while True:
        best = ctr[C_BEST]
        if h[0] >= best:
            return R_CONVERGED
        if control.ni_limit > 0 and ctr[C_NOIMP] >= control.ni_limit:
            return R_NO_IMPROVEMENT
        if control.trial_limit > 0 and ctr[C_TRIALS] >= control.trial_limit:
            return R_TRIALS
        if ctr[C_VISITS] >= stop_visits:
            return R_BUDGET
        if cap_blocks - ctr[C_BLOCKS] + ctr[C_NFREE] <= best:
            # a trial allocates at most one block a level: make room before it, never inside one
            if control.can_grow:
                return R_GROW
            if control.prune:
                prune_deep(store, path, cap_blocks // 2)
                ctr[C_PRUNES] += 1
        ctr[C_TRIALS] += 1
        improved = False
        node = 0
        depth = 0
        sl = control.root_sl
        sr = control.root_sr
        path_nodes[0] = 0
        grow = False
        while True:
            if sensed[node] == all_bits:
                h[node] = 0
                if depth < best:
                    best = depth
                    ctr[C_BEST] = depth
                    ctr[C_V2B] = ctr[C_VISITS]
                    for k in range(depth):
                        best_moves[k] = path_moves[k]
                    improved = True
                break
            if bounds_on and ctr[C_VISITS] >= bounds.pair_after and pflag[node] == 0 and (
                    depth <= bounds.pair_depth or (best - depth <= bounds.exact_within
                                                   and popcount(all_bits & ~sensed[node]) <= bounds.exact_left)):
                pflag[node] = 1
                ctr[C_PAIR_NODES] += 1
                here = NodeState(px[node], py[node], ppsi[node], sensed[node], sl, sr)
                if depth <= bounds.pair_depth:  # pair_depth < 0: no pair bounds
                    pb, pv = pair_bound(here, all_bits & ~sensed[node], h[node], best - depth,
                                        bounds.pair_budget, scratch, tree, heur, memo)
                else:
                    pb, pv = exact_bound(here, all_bits & ~sensed[node], h[node], best - depth,
                                         bounds.exact_budget, scratch, tree, heur, memo, bounds.cull_first)
                ctr[C_VISITS] += pv
                ctr[C_PAIR_VISITS] += pv
                if pb > h[node]:
                    h[node] = pb
            if depth + h[node] >= best:
                break
            if child[node] < 0:
                b = _alloc_block(store, cap_blocks)
                if b < 0:
                    grow = True
                    break
                psi = ppsi[node]
                known = sensed[node]
                for m in range(3):
                    c = 3 * b + m
                    child[c] = -1
                    pflag[c] = 0
                    if not turn_allowed(m, sl, sr, lookback):
                        h[c] = INF
                        sensed[c] = 0
                        continue
                    sa, ca = sincos(memo, move_angle(psi, m, tree))
                    x2, y2, p2 = child_pose_sc(px[node], py[node], psi, m, tree, sa, ca)
                    px[c] = x2
                    py[c] = y2
                    ppsi[c] = p2
                    if m == 1:
                        s2, c2 = sa, ca  # a straight keeps the heading: the same angle
                    else:
                        s2, c2 = sincos(memo, p2)
                    sb = known | sense_new(tree, x2, y2, s2, c2, known)
                    sensed[c] = sb
                    if sb == all_bits:
                        h[c] = 0
                        tie[c] = 0
                    elif tie_break:
                        hv, tv = h_and_tie(tree, heur, x2, y2, s2, c2, all_bits & ~sb, best - depth - 2)
                        h[c] = hv
                        tie[c] = tv
                    else:
                        # exact only where it matters: a child needing more than best - depth - 2
                        # moves is culled whatever its value (see docs in lrta_run)
                        h[c] = h_bounded(tree, heur, x2, y2, s2, c2, all_bits & ~sb, best - depth - 2)
                    ctr[C_CREATED] += 1
                child[node] = 3 * b
                held = 3 * (ctr[C_BLOCKS] - ctr[C_NFREE])
                if held > ctr[C_PEAK]:
                    ctr[C_PEAK] = held
            first = child[node]
            if bounds_on and ctr[C_VISITS] >= bounds.pair_after:
                # pathmax downwards: a child needs at least one move less than its parent
                hp1 = h[node] - 1
                for m in range(3):
                    if h[first + m] < hp1:
                        h[first + m] = hp1
            fmin = INF
            arg = 0
            if tie_break:
                tmin = 0
                for m in range(3):
                    hc = h[first + m]
                    if hc < INF and (hc + 1 < fmin or (hc + 1 == fmin and tie[first + m] < tmin)):
                        fmin = hc + 1
                        arg = m
                        tmin = tie[first + m]
            else:
                for m in range(3):
                    hc = h[first + m]
                    if hc < INF and hc + 1 < fmin:
                        fmin = hc + 1
                        arg = m
            if fmin > h[node]:
                h[node] = fmin
            if h[node] >= INF or depth + h[node] >= best:
                break
            node = first + arg
            path_moves[depth] = arg
            sl, sr = next_since(arg, sl, sr, lookback)
            depth += 1
            path_nodes[depth] = node
            ctr[C_VISITS] += 1
        # back the learned values up the trial's path; terminate what cannot beat the best
        for d in range(depth, -1, -1):
            n = path_nodes[d]
            old = h[n]
            if child[n] >= 0:
                first = child[n]
                fmin = INF
                for m in range(3):
                    hc = h[first + m]
                    if hc < INF and hc + 1 < fmin:
                        fmin = hc + 1
                if fmin > h[n]:
                    h[n] = fmin
            if h[n] < INF and d + h[n] >= best:
                h[n] = INF
            if h[n] >= INF:
                _free_subtree(n, store)
            if h[n] != old:
                ctr[C_BACKUPS] += 1
            elif d < depth:
                break
        if improved:
            ctr[C_NOIMP] = 0
            ctr[C_IMPROVED] = 1
        else:
            ctr[C_NOIMP] += 1
        if grow:
            return R_GROW


def ida_run(stack: IdaStack, ctr: np.ndarray, tree: TreeParams, heur: HeuristicParams, goal: int,
            visit_budget: int, memo: TrigMemo) -> int:
    """One IDA* iteration (depth-first with ``g + h <= bound``), resumable.

    The goal is a node that has sensed every target of ``goal`` (a subset of the targets when
    bounding a pair; targets outside it are ignored). Stack level 0 must hold the root, ``ctr``
    the ``I_*`` counters. Returns ``IDA_FOUND`` when a goal was found (its moves are
    ``stack.smove[:ctr[I_FOUND]]``), ``IDA_EXHAUSTED`` when the iteration ended without a goal (then
    ``ctr[I_NEXT]`` is the smallest ``f`` above the bound that was pruned: no goal lies below it),
    ``IDA_BUDGET`` when the budget ran out.
    """
    sx = stack.sx
    sy = stack.sy
    spsi = stack.spsi
    ssensed = stack.ssensed
    ssl = stack.ssl
    ssr = stack.ssr
    snext = stack.snext
    smove = stack.smove
    lookback = tree.lookback
    # the counters live in locals (registers) inside the loop and go back to ``ctr`` on every return
    visits = ctr[I_VISITS]
    created = ctr[I_CREATED]
    nxt = ctr[I_NEXT]
    stop_visits = visits + visit_budget
    bound = ctr[I_BOUND]
    d = ctr[I_DEPTH]
    while d >= 0:
        if visits >= stop_visits:
            ctr[I_VISITS] = visits
            ctr[I_CREATED] = created
            ctr[I_NEXT] = nxt
            ctr[I_DEPTH] = d
            return IDA_BUDGET
        m = snext[d]
        if m > 2:
            d -= 1
            continue
        snext[d] = m + 1
        if not turn_allowed(m, ssl[d], ssr[d], lookback):
            continue
        psi = spsi[d]
        sa, ca = sincos(memo, move_angle(psi, m, tree))
        x2, y2, p2 = child_pose_sc(sx[d], sy[d], psi, m, tree, sa, ca)
        if m == 1:
            s2, c2 = sa, ca
        else:
            s2, c2 = sincos(memo, p2)
        created += 1
        g = d + 1
        if g >= bound:
            # at the bound only "is it a goal" matters: the sensing test stops at the first target
            # of the goal left outside the footprint
            if not senses_all(tree, x2, y2, s2, c2, goal & ~ssensed[d]):
                # not a goal at the bound: at least one more move, and at least its heuristic
                f = g + 1
                if f < nxt:
                    nxt = f
                continue
            if g > bound:
                if g < nxt:
                    nxt = g
                continue
            sb = goal
        else:
            sb = ssensed[d] | sense_new(tree, x2, y2, s2, c2, ssensed[d] | ~goal)
        if sb == goal:
            smove[d] = m
            visits += 1
            ctr[I_VISITS] = visits
            ctr[I_CREATED] = created
            ctr[I_NEXT] = nxt
            ctr[I_FOUND] = g
            ctr[I_DEPTH] = -1
            return IDA_FOUND
        # exact only below the smallest pruned f so far: a larger value changes neither the pruning
        # nor the next iteration's bound
        hv = h_bounded(tree, heur, x2, y2, s2, c2, goal & ~sb, nxt - g - 1)
        if g + hv > bound:
            if g + hv < nxt:
                nxt = g + hv
            continue
        visits += 1
        smove[d] = m
        sl2, sr2 = next_since(m, ssl[d], ssr[d], lookback)
        d = g
        sx[d] = x2
        sy[d] = y2
        spsi[d] = p2
        ssensed[d] = sb
        ssl[d] = sl2
        ssr[d] = sr2
        snext[d] = 0
    ctr[I_VISITS] = visits
    ctr[I_CREATED] = created
    ctr[I_NEXT] = nxt
    ctr[I_DEPTH] = -1
    return IDA_EXHAUSTED


def subset_bound(node: NodeState, mask: int, lo: int, upper: int, budget: int, scratch: IdaScratch,
                 tree: TreeParams, heur: HeuristicParams, memo: TrigMemo) -> tuple[int, int]:
    """Lower bound on the moves, from ``node``, to sense every target of ``mask``: :func:`exact_bound`
    without ``cull_first``."""
    return exact_bound(node, mask, lo, upper, budget, scratch, tree, heur, memo, False)


def _ida_pass(stack: IdaStack, ictr: np.ndarray, node: NodeState, s0: int, bound: int, tree: TreeParams,
              heur: HeuristicParams, mask: int, budget: int, memo: TrigMemo) -> int:
    """One IDA* iteration from ``node`` (sensed ``s0``) at ``bound`` [moves], with what is left of
    ``budget`` after the visits ``ictr`` has counted; returns :func:`ida_run`'s code."""
    ictr[I_BOUND] = bound
    ictr[I_DEPTH] = 0
    ictr[I_NEXT] = INF
    stack.sx[0] = node.x
    stack.sy[0] = node.y
    stack.spsi[0] = node.psi
    stack.ssensed[0] = s0
    stack.ssl[0] = node.since_left
    stack.ssr[0] = node.since_right
    stack.snext[0] = 0
    return ida_run(stack, ictr, tree, heur, mask, budget - ictr[I_VISITS], memo)


def exact_bound(node: NodeState, mask: int, lo: int, upper: int, budget: int, scratch: IdaScratch,
                tree: TreeParams, heur: HeuristicParams, memo: TrigMemo, cull_first: bool) -> tuple[int, int]:
    """Lower bound on the moves, from ``node``, to sense every target of ``mask``.

    IDA* (:func:`ida_run` with the goal "every target of ``mask`` sensed") starting at the bound
    ``max(1, lo, h)``, deepened until a goal is found, the bound reaches ``upper`` or ``budget``
    visits are spent. Returns ``(r, visits)`` with ``lo <= r <= max(lo, exact)`` (``r = exact`` when
    ``lo <= exact < upper`` and the budget sufficed; ``r = upper`` when no branch shallower than
    ``upper`` senses ``mask``), so ``max(lo, r)`` is a lower bound whenever ``lo`` is one.

    ``cull_first``: before deepening, one depth-first pass at the bound ``upper - 1`` asks whether any
    branch shallower than ``upper`` senses ``mask``; if none does, ``(upper, visits)`` at once (the
    iterations below ``upper - 1`` are skipped: they could only prove less). Else (a goal, or the
    budget ran out) the deepening runs as without it, with the budget left and the pass's visits
    counted. The bound returned is the same either way, or ``upper``.
    """
    s0 = node.sensed & mask
    if s0 == mask:
        return 0, 0
    hv = h_value(tree, heur, node.x, node.y, math.sin(node.psi), math.cos(node.psi), mask & ~s0)
    b = max(1, max(lo, hv))
    ictr = scratch.ictr
    for k in range(ictr.shape[0]):
        ictr[k] = 0
    work = scratch.work
    iwork = scratch.iwork
    stack = IdaStack(work[0], work[1], work[2], iwork[0], iwork[1], iwork[2], iwork[3], iwork[4])
    if cull_first and b < upper - 1:
        if _ida_pass(stack, ictr, node, s0, upper - 1, tree, heur, mask, budget, memo) == IDA_EXHAUSTED:
            return upper, int(ictr[I_VISITS])
    while True:
        if b >= upper:
            return upper, int(ictr[I_VISITS])
        code = _ida_pass(stack, ictr, node, s0, b, tree, heur, mask, budget, memo)
        if code != IDA_EXHAUSTED:  # a goal at this bound (no shallower one), or the budget ran out
            return b, int(ictr[I_VISITS])
        b = max(b + 1, int(ictr[I_NEXT]))


def pair_bound(node: NodeState, unsensed: int, lo: int, upper: int, budget: int, scratch: IdaScratch,
               tree: TreeParams, heur: HeuristicParams, memo: TrigMemo) -> tuple[int, int]:
    """Exact-pair lower bound [moves] at ``node``: the most moves any pair of unsensed targets needs.

    Returns ``max(lo, that)``, where ``lo`` is any lower bound on the node's remaining depth (its
    current ``h``): every IDA* starts at the bound ``lo``, which skips the iterations below it.
    With one or two targets left it is the exact remaining depth. Pairs are tried hardest first by
    their heuristic (ties by index, ``i < j`` lexicographic); each IDA* starts at the bound reached
    so far, so an easier pair only costs the proof that it is no harder. Stops at ``upper`` (the
    node cannot beat the best path) and after ``budget`` IDA* visits in all (the bound reached so
    far stays a lower bound). Returns ``(bound, visits)``.
    """
    n = tree.tx.shape[0]
    cnt = popcount(unsensed)
    if cnt == 0:
        return 0, 0
    if cnt <= 2:
        return subset_bound(node, unsensed, lo, upper, budget, scratch, tree, heur, memo)
    npairs = cnt * (cnt - 1) // 2
    masks = scratch.pairs[0]
    hs = scratch.pairs[1]
    done = scratch.pairs[2]
    s = math.sin(node.psi)
    c = math.cos(node.psi)
    k = 0
    for i in range(n):
        if (unsensed >> i) & 1:
            for j in range(i + 1, n):
                if (unsensed >> j) & 1:
                    masks[k] = (1 << i) | (1 << j)
                    hs[k] = h_value(tree, heur, node.x, node.y, s, c, masks[k])
                    k += 1
    low = lo
    visits = 0
    for q in range(npairs):
        done[q] = 0
    for _ in range(npairs):
        arg = -1
        for q in range(npairs):
            if done[q] == 0 and (arg < 0 or hs[q] > hs[arg]):
                arg = q
        done[arg] = 1
        if visits >= budget:
            break
        r, v = subset_bound(node, masks[arg], low, upper, budget - visits, scratch, tree, heur, memo)
        visits += v
        if r > low:
            low = r
        if low >= upper:
            break
    return low, visits


# ------------------------------------------------------------------ first-sensing table builders
def reach_fill(table: np.ndarray, origin: float, cell: float, depth: int, tree: TreeParams, work: np.ndarray,
               iwork: np.ndarray) -> None:
    """Mark, in ``table[depth + m]``, the fewest moves after which a branch's grown footprint touches each
    cell with the branch's net turn ``m`` (R moves less L moves, ``|m| <= depth``) at that moment.

    Enumerates the still-air tree ``tree`` (no targets) from the origin, heading 0 (+along = North,
    the table's second axis; cross = East, its third), to ``depth``, skipping branches whose first
    turn is R (the mirror images of first-turn-L branches; the caller adds them). A cell is marked
    when its centre lies in the footprint grown by half the cell's diagonal. Lengths in R_t.
    ``table`` has ``2 depth + 1`` planes; ``work`` (3 rows) and ``iwork`` (5 rows) of zeros, at least
    ``depth + 1`` wide, are the DFS stack. The minimum over the planes is the first-sensing table.
    """
    n = table.shape[1]
    grow = cell * 0.7072  # half the cell diagonal, rounded up
    hl = tree.half_length + 1e-9 + grow
    hw = tree.half_width + 1e-9 + grow
    lookback = tree.lookback
    sx = work[0]
    sy = work[1]
    spsi = work[2]
    ssl = iwork[0]
    ssr = iwork[1]
    snext = iwork[2]
    sturned = iwork[3]
    sturn = iwork[4]
    ssl[0] = lookback
    ssr[0] = lookback
    sturn[0] = 0
    d = 0
    mark = True
    while d >= 0:
        if mark:
            # rasterise the footprint of the node at depth d (vehicle frame: along = y, cross = x)
            plane = table[depth + sturn[d]]
            x = sx[d]
            y = sy[d]
            psi = spsi[d]
            s = math.sin(psi)
            c = math.cos(psi)
            ext = hl * abs(s) + hw * abs(c)  # half extent on the cross (x) axis
            eyt = hl * abs(c) + hw * abs(s)  # half extent on the along (y) axis
            i0 = max(0, int(math.floor((y - eyt - origin) / cell)))
            i1 = min(n - 1, int(math.floor((y + eyt - origin) / cell)))
            j0 = max(0, int(math.floor((x - ext - origin) / cell)))
            j1 = min(n - 1, int(math.floor((x + ext - origin) / cell)))
            for ia in range(i0, i1 + 1):
                cy = origin + (ia + 0.5) * cell
                for jc in range(j0, j1 + 1):
                    if plane[ia, jc] <= d:
                        continue
                    cx = origin + (jc + 0.5) * cell
                    dx = cx - x
                    dy = cy - y
                    along = dx * s + dy * c
                    cross = dx * c - dy * s
                    if abs(along) <= hl and abs(cross) <= hw:
                        plane[ia, jc] = d
            mark = False
        if d == depth or snext[d] > 2:
            d -= 1
            continue
        m = snext[d]
        snext[d] += 1
        if m == 2 and sturned[d] == 0:
            continue  # first turn R: the mirror image of a first-turn-L branch
        if not turn_allowed(m, ssl[d], ssr[d], lookback):
            continue
        x2, y2, p2 = child_pose(sx[d], sy[d], spsi[d], m, tree)
        sl2, sr2 = next_since(m, ssl[d], ssr[d], lookback)
        d += 1
        sx[d] = x2
        sy[d] = y2
        spsi[d] = p2
        ssl[d] = sl2
        ssr[d] = sr2
        snext[d] = 0
        sturned[d] = 1 if (sturned[d - 1] == 1 or m != 1) else 0
        sturn[d] = sturn[d - 1] + m - 1
        mark = True


def reach_frontier(depth: int, tree: TreeParams, out: np.ndarray, work: np.ndarray, iwork: np.ndarray) -> int:
    """Write the pose ``(x, y, psi)`` of every depth-``depth`` node of the history-free tree into ``out``.

    ``work`` (3 rows) and ``iwork`` (3 rows) of zeros, at least ``depth + 1`` wide: the DFS stack.
    """
    lookback = tree.lookback
    sx = work[0]
    sy = work[1]
    spsi = work[2]
    ssl = iwork[0]
    ssr = iwork[1]
    snext = iwork[2]
    ssl[0] = lookback
    ssr[0] = lookback
    d = 0
    n = 0
    while d >= 0:
        if d == depth:
            out[n, 0] = sx[d]
            out[n, 1] = sy[d]
            out[n, 2] = spsi[d]
            n += 1
            d -= 1
            continue
        if snext[d] > 2:
            d -= 1
            continue
        m = snext[d]
        snext[d] += 1
        if not turn_allowed(m, ssl[d], ssr[d], lookback):
            continue
        x2, y2, p2 = child_pose(sx[d], sy[d], spsi[d], m, tree)
        sl2, sr2 = next_since(m, ssl[d], ssr[d], lookback)
        d += 1
        sx[d] = x2
        sy[d] = y2
        spsi[d] = p2
        ssl[d] = sl2
        ssr[d] = sr2
        snext[d] = 0
    return n


def reach_extend(src: np.ndarray, dst: np.ndarray, todo: np.ndarray, origin: float, cell: float,
                 kf: int, clusters: np.ndarray, ds: float, rho: float, out_value: int,
                 radius: float, best: np.ndarray) -> int:
    """One frontier-extension pass: ``dst[p] = max(src[p], kf + min over groups of a bound)``.

    For every cell ``p`` with ``todo[p]`` (no branch senses it within the table's depth), the
    bound of a frontier group is the larger of ``src``'s minimum over every cell that the
    group's nodes can see the cell ``p`` in (in their own frame) and the straight-line bound
    from the nearest point of the group's box. Only the half ``cross >= 0`` is computed; the
    mirror cell gets the same value (the tree is mirror-symmetric). Returns the number of
    cells raised.

    ``todo`` is cleared for cells whose minimum came from a value below ``out_value``: source
    cells below it are never raised (only cells at ``out_value`` or above are), so a later pass
    would give the same value. ``best`` is an int64 scratch array of ``src``'s shape.
    """
    n = src.shape[0]
    half = 0.5 * cell
    big = 1 << 29
    for ia in range(n):
        for jc in range(n):
            best[ia, jc] = big
    r2 = radius * radius
    for ia in range(n):
        py = origin + (ia + 0.5) * cell
        for jc in range(n // 2, n):
            px = origin + (jc + 0.5) * cell
            if todo[ia, jc] and px * px + py * py > r2:
                todo[ia, jc] = False
                todo[ia, n - 1 - jc] = False
    for q in range(clusters.shape[0]):
        cx = clusters[q, 0]
        cy = clusters[q, 1]
        ex = clusters[q, 3] + half
        ey = clusters[q, 4] + half
        psi = clusters[q, 2]
        s = math.sin(psi)
        c = math.cos(psi)
        da = ex * abs(s) + ey * abs(c)
        dc = ex * abs(c) + ey * abs(s)
        for ia in range(n):
            dy = origin + (ia + 0.5) * cell - cy
            gy = max(0.0, abs(dy) - ey)
            for jc in range(n // 2, n):
                if not todo[ia, jc]:
                    continue
                dx = origin + (jc + 0.5) * cell - cx
                gx = max(0.0, abs(dx) - ex)
                b = best[ia, jc]
                r = math.sqrt(gx * gx + gy * gy)
                lb = 0
                if r > rho:
                    lb = int(math.ceil((r - rho) / ds - 1e-7))
                if lb >= b:
                    continue
                along = dx * s + dy * c
                cross = dx * c - dy * s
                i0 = int(math.floor((along - da - origin) / cell))
                i1 = int(math.floor((along + da - origin) / cell))
                j0 = int(math.floor((cross - dc - origin) / cell))
                j1 = int(math.floor((cross + dc - origin) / cell))
                v = big
                if i0 < 0 or j0 < 0 or i1 >= n or j1 >= n:
                    v = out_value
                for i in range(max(0, i0), min(n - 1, i1) + 1):
                    for j in range(max(0, j0), min(n - 1, j1) + 1):
                        t = src[i, j]
                        if t < v:
                            v = t
                if lb > v:
                    v = lb
                if v < b:
                    best[ia, jc] = v
    raised = 0
    for ia in range(n):
        for jc in range(n // 2, n):
            jm = n - 1 - jc
            cur = src[ia, jc]
            dst[ia, jc] = cur
            dst[ia, jm] = cur
            if not todo[ia, jc]:
                continue
            b = best[ia, jc]
            if b < out_value:
                todo[ia, jc] = False  # the minimum comes from a settled cell: final
                todo[ia, jm] = False
            if kf + b > cur:
                dst[ia, jc] = kf + b
                dst[ia, jm] = kf + b
                raised += 1
    return raised


def jitable_functions() -> tuple:  # type: ignore[type-arg]
    """Every plain function the kernels call (compiled into them): the tree's, the heuristic's and the helpers."""
    from lrta_mav.planner import hvalue, tree

    return (tree.child_pose, tree.child_pose_sc, tree.move_angle, tree.sense, tree.sense_new, tree.sensed_mask,
            tree.sensed_bits_sc, tree.senses_all, tree.turn_allowed, tree.next_since, hvalue.h_value,
            hvalue.h_bounded, hvalue.h_and_tie, hvalue.first_leg, hvalue.first_leg_still, hvalue.quotient,
            hvalue.pair_value, hvalue.pair_part, hvalue.table_value, hvalue.turn_index, hvalue.turn_order,
            hvalue.turn_term, hvalue.turn_part, hvalue.drift_moves, sincos,
            _alloc_block, _free_subtree, prune_deep, popcount, ida_run, _ida_pass, subset_bound, exact_bound,
            pair_bound)
