"""Compiled (numba) search loops: LRTA* / NILRTA* trials and IDA*.

Both loops are resumable: all state lives in numpy arrays owned by the caller, and each call
runs until a budget of node visits is spent, so the Python driver (:mod:`lrta_mav.planner.search`)
can check wall time, a stop callback and memory between calls. The tree formulas, the sensing
test, the look-back rule and the heuristics are the compiled functions of :mod:`.tree` and
:mod:`.heuristics`; nothing is re-derived here.

Heuristic values are whole moves; ``INF`` marks a node from which no branch can beat the best
path known (a terminated branch, a dead end, or a culled node, as in the paper).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from lrta_mav.planner.heuristics import h_moves, h_moves_sc
from lrta_mav.planner.tree import child_pose, next_since, sensed_bits_sc, turn_allowed

INF = 1 << 30

# counters (int64 array) shared by the LRTA* state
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
C_PAIR_VISITS = 11  # node visits spent by the pair-bound IDA* runs (included in C_VISITS)
C_PAIR_NODES = 12   # tree nodes whose h was given a pair bound
N_COUNTERS = 16

# return codes
R_BUDGET = 0
R_CONVERGED = 1
R_NO_IMPROVEMENT = 2
R_GROW = 3
R_TRIALS = 4


@njit(cache=True)
def _alloc_block(child_of_free: np.ndarray, freelist: np.ndarray, ctr: np.ndarray, cap_blocks: int) -> int:
    if ctr[C_NFREE] > 0:
        ctr[C_NFREE] -= 1
        return freelist[ctr[C_NFREE]]
    if ctr[C_BLOCKS] >= cap_blocks:
        return -1
    b = ctr[C_BLOCKS]
    ctr[C_BLOCKS] += 1
    return b


@njit(cache=True)
def _free_subtree(node: int, child: np.ndarray, freelist: np.ndarray, stack: np.ndarray,
                  ctr: np.ndarray) -> None:
    """Return every block below ``node`` to the free list and make ``node`` a leaf."""
    if child[node] < 0:
        return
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


@njit(cache=True)
def _popcount(v: int) -> int:
    n = 0
    while v:
        v &= v - 1
        n += 1
    return n


@njit(cache=True)
def lrta_run(px: np.ndarray, py: np.ndarray, ppsi: np.ndarray, sensed: np.ndarray, h: np.ndarray,
             child: np.ndarray, freelist: np.ndarray, stack: np.ndarray, ctr: np.ndarray,
             best_moves: np.ndarray, path_nodes: np.ndarray, path_moves: np.ndarray,
             tx: np.ndarray, ty: np.ndarray, dpsi: float, chord: float, ds: float,
             half_length: float, half_width: float, eps: float, lookback: int, all_bits: int,
             hcode: int, rho: float, width: float, hp: np.ndarray, table: np.ndarray,
             origin: float, cell: float, cap: int,
             visit_budget: int, ni_limit: int, trial_limit: int,
             pflag: np.ndarray, pair_depth: int, pair_after: int, pair_budget: int,
             exact_within: int, exact_budget: int, exact_left: int,
             work: np.ndarray, iwork: np.ndarray, ictr: np.ndarray) -> int:
    """Run LRTA* trials until convergence, a limit, or ``visit_budget`` more node visits.

    Node 0 is the root (block 0). ``ni_limit > 0`` makes it NILRTA* (stop after that many
    consecutive trials without a shorter path). Returns one of the ``R_*`` codes.

    Exact bounds (``pair_depth >= 0`` or ``exact_within > 0``): once ``pair_after`` node visits have
    been made, a trial that reaches a node not yet bounded (``pflag == 0``) raises its ``h``, once,
    to :func:`pair_bound` if the node's depth is ``<= pair_depth`` (at most ``pair_budget`` IDA*
    visits), else to the :func:`subset_bound` of all its unsensed targets (the exact remaining
    depth, at most ``exact_budget`` IDA* visits) if it is within ``exact_within`` moves of the best
    depth and has at most ``exact_left`` targets left; IDA* visits are counted in ``C_VISITS`` and
    in ``C_PAIR_VISITS``. From then on every expanded node also passes ``h - 1`` down to its
    children (pathmax: a child needs at least one move less than its parent), so a raised bound
    reaches the whole subtree. ``work`` (3 rows),
    ``iwork`` (5 rows) and ``ictr`` are IDA* scratch space of at least ``best + 2`` columns.
    """
    cap_blocks = h.shape[0] // 3
    stop_visits = ctr[C_VISITS] + visit_budget
    bounds_on = pair_depth >= 0 or exact_within > 0
    while True:
        best = ctr[C_BEST]
        if h[0] >= best:
            return R_CONVERGED
        if ni_limit > 0 and ctr[C_NOIMP] >= ni_limit:
            return R_NO_IMPROVEMENT
        if trial_limit > 0 and ctr[C_TRIALS] >= trial_limit:
            return R_TRIALS
        if ctr[C_VISITS] >= stop_visits:
            return R_BUDGET
        ctr[C_TRIALS] += 1
        improved = False
        node = 0
        depth = 0
        sl = lookback
        sr = lookback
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
            if bounds_on and pflag[node] == 0 and ctr[C_VISITS] >= pair_after and (
                    depth <= pair_depth or (best - depth <= exact_within
                                            and _popcount(all_bits & ~sensed[node]) <= exact_left)):
                pflag[node] = 1
                ctr[C_PAIR_NODES] += 1
                if depth <= pair_depth:  # pair_depth < 0: no pair bounds
                    pb, pv = pair_bound(px[node], py[node], ppsi[node], sensed[node], sl, sr,
                                        all_bits & ~sensed[node], h[node], best - depth, pair_budget,
                                        work, iwork, ictr, tx, ty, dpsi, chord, ds, half_length,
                                        half_width, eps, lookback, hcode, rho, width, hp, table, origin,
                                        cell, cap)
                else:
                    pb, pv = subset_bound(px[node], py[node], ppsi[node], sensed[node], sl, sr,
                                          all_bits & ~sensed[node], h[node], best - depth, exact_budget,
                                          work, iwork, ictr, tx, ty, dpsi, chord, ds, half_length,
                                          half_width, eps, lookback, hcode, rho, width, hp, table,
                                          origin, cell, cap)
                ctr[C_VISITS] += pv
                ctr[C_PAIR_VISITS] += pv
                if pb > h[node]:
                    h[node] = pb
            if depth + h[node] >= best:
                break
            if child[node] < 0:
                b = _alloc_block(child, freelist, ctr, cap_blocks)
                if b < 0:
                    grow = True
                    break
                for m in range(3):
                    c = 3 * b + m
                    child[c] = -1
                    pflag[c] = 0
                    if not turn_allowed(m, sl, sr, lookback):
                        h[c] = INF
                        sensed[c] = 0
                        continue
                    x2, y2, p2 = child_pose(px[node], py[node], ppsi[node], m, dpsi, chord, ds)
                    px[c] = x2
                    py[c] = y2
                    ppsi[c] = p2
                    s2 = math.sin(p2)
                    c2 = math.cos(p2)
                    sb = sensed[node] | sensed_bits_sc(x2, y2, s2, c2, tx, ty, half_length, half_width, eps)
                    sensed[c] = sb
                    if sb == all_bits:
                        h[c] = 0
                    else:
                        h[c] = h_moves_sc(hcode, x2, y2, s2, c2, all_bits & ~sb, tx, ty, ds, rho, width, hp,
                                       table, origin, cell, cap)
                    ctr[C_CREATED] += 1
                child[node] = 3 * b
                held = 3 * (ctr[C_BLOCKS] - ctr[C_NFREE])
                if held > ctr[C_PEAK]:
                    ctr[C_PEAK] = held
            first = child[node]
            if bounds_on and ctr[C_VISITS] >= pair_after:
                # pathmax downwards: a child needs at least one move less than its parent
                hp1 = h[node] - 1
                for m in range(3):
                    if h[first + m] < hp1:
                        h[first + m] = hp1
            fmin = INF
            arg = 0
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
                _free_subtree(n, child, freelist, stack, ctr)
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


# IDA* state counters
I_BOUND = 0     # current f bound (moves)
I_DEPTH = 1     # current stack depth (-1: iteration finished)
I_VISITS = 2
I_ITER = 3
I_FOUND = 4     # depth of the goal found (0 when none yet; goal at root handled by the driver)
I_CREATED = 5
I_NEXT = 6      # smallest f above the bound seen while pruning: the next iteration's bound
N_ICOUNTERS = 8


@njit(cache=True)
def ida_run(sx: np.ndarray, sy: np.ndarray, spsi: np.ndarray, ssensed: np.ndarray, ssl: np.ndarray,
            ssr: np.ndarray, snext: np.ndarray, smove: np.ndarray, ctr: np.ndarray,
            tx: np.ndarray, ty: np.ndarray, dpsi: float, chord: float, ds: float,
            half_length: float, half_width: float, eps: float, lookback: int, all_bits: int,
            hcode: int, rho: float, width: float, hp: np.ndarray, table: np.ndarray,
            origin: float, cell: float, cap: int, visit_budget: int) -> int:
    """One IDA* iteration (depth-first with ``g + h <= bound``), resumable.

    The goal is a node that has sensed every target of ``all_bits`` (a subset of the targets when
    bounding a pair; targets outside it are ignored). Stack level 0 must hold the root. Returns 1
    when a goal was found (its moves are ``smove[:ctr[I_FOUND]]``), 2 when the iteration ended
    without a goal (then ``ctr[I_NEXT]`` is the smallest ``f`` above the bound that was pruned: no
    goal lies below it), 0 when the budget ran out.
    """
    stop_visits = ctr[I_VISITS] + visit_budget
    bound = ctr[I_BOUND]
    d = ctr[I_DEPTH]
    while d >= 0:
        if ctr[I_VISITS] >= stop_visits:
            ctr[I_DEPTH] = d
            return 0
        m = snext[d]
        if m > 2:
            d -= 1
            continue
        snext[d] = m + 1
        if not turn_allowed(m, ssl[d], ssr[d], lookback):
            continue
        x2, y2, p2 = child_pose(sx[d], sy[d], spsi[d], m, dpsi, chord, ds)
        s2 = math.sin(p2)
        c2 = math.cos(p2)
        sb = ssensed[d] | (sensed_bits_sc(x2, y2, s2, c2, tx, ty, half_length, half_width, eps) & all_bits)
        ctr[I_CREATED] += 1
        g = d + 1
        if sb == all_bits:
            if g > bound:
                if g < ctr[I_NEXT]:
                    ctr[I_NEXT] = g
                continue
            smove[d] = m
            ctr[I_VISITS] += 1
            ctr[I_FOUND] = g
            ctr[I_DEPTH] = -1
            return 1
        if g >= bound:
            # not a goal at the bound: at least one more move, and at least its heuristic
            f = g + 1
            if f < ctr[I_NEXT]:
                ctr[I_NEXT] = f
            continue
        hv = h_moves_sc(hcode, x2, y2, s2, c2, all_bits & ~sb, tx, ty, ds, rho, width, hp, table, origin, cell,
                        cap)
        if g + hv > bound:
            if g + hv < ctr[I_NEXT]:
                ctr[I_NEXT] = g + hv
            continue
        ctr[I_VISITS] += 1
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
    ctr[I_DEPTH] = -1
    return 2


@njit(cache=True)
def subset_bound(x: float, y: float, psi: float, sensed: int, sl: int, sr: int, mask: int, lo: int,
                 upper: int, budget: int, work: np.ndarray, iwork: np.ndarray, ictr: np.ndarray,
                 tx: np.ndarray, ty: np.ndarray, dpsi: float, chord: float, ds: float,
                 half_length: float, half_width: float, eps: float, lookback: int, hcode: int,
                 rho: float, width: float, hp: np.ndarray, table: np.ndarray, origin: float,
                 cell: float, cap: int) -> tuple[int, int]:
    """Lower bound on the moves, from the node ``(x, y, psi, sensed, sl, sr)``, to sense every target of ``mask``.

    IDA* (:func:`ida_run` with the goal "every target of ``mask`` sensed") starting at the bound
    ``max(1, lo, h)``, deepened until a goal is found, the bound reaches ``upper`` or ``budget``
    visits are spent. Returns ``(r, visits)`` with ``lo <= r <= max(lo, exact)`` (``r = exact`` when
    ``lo <= exact < upper`` and the budget sufficed; ``r = upper`` when no branch shallower than
    ``upper`` senses ``mask``), so ``max(lo, r)`` is a lower bound whenever ``lo`` is one.
    """
    s0 = sensed & mask
    if s0 == mask:
        return 0, 0
    hv = h_moves(hcode, x, y, psi, mask & ~s0, tx, ty, ds, rho, width, hp, table, origin, cell, cap)
    b = max(1, max(lo, hv))
    for k in range(ictr.shape[0]):
        ictr[k] = 0
    while True:
        if b >= upper:
            return upper, int(ictr[I_VISITS])
        ictr[I_BOUND] = b
        ictr[I_DEPTH] = 0
        ictr[I_NEXT] = INF
        work[0, 0] = x
        work[1, 0] = y
        work[2, 0] = psi
        iwork[0, 0] = s0
        iwork[1, 0] = sl
        iwork[2, 0] = sr
        iwork[3, 0] = 0
        code = ida_run(work[0], work[1], work[2], iwork[0], iwork[1], iwork[2], iwork[3], iwork[4],
                       ictr, tx, ty, dpsi, chord, ds, half_length, half_width, eps, lookback, mask,
                       hcode, rho, width, hp, table, origin, cell, cap, budget - ictr[I_VISITS])
        if code != 2:  # a goal at this bound (no shallower one), or the budget ran out
            return b, int(ictr[I_VISITS])
        b = max(b + 1, int(ictr[I_NEXT]))


@njit(cache=True)
def pair_bound(x: float, y: float, psi: float, sensed: int, sl: int, sr: int, unsensed: int,
               lo: int, upper: int, budget: int, work: np.ndarray, iwork: np.ndarray, ictr: np.ndarray,
               tx: np.ndarray, ty: np.ndarray, dpsi: float, chord: float, ds: float,
               half_length: float, half_width: float, eps: float, lookback: int, hcode: int,
               rho: float, width: float, hp: np.ndarray, table: np.ndarray, origin: float,
               cell: float, cap: int) -> tuple[int, int]:
    """Exact-pair lower bound [moves] at a node: the most moves any pair of unsensed targets needs.

    Returns ``max(lo, that)``, where ``lo`` is any lower bound on the node's remaining depth (its
    current ``h``): every IDA* starts at the bound ``lo``, which skips the iterations below it.
    With one or two targets left it is the exact remaining depth. Pairs are tried hardest first by
    their heuristic (ties by index, ``i < j`` lexicographic); each IDA* starts at the bound reached
    so far, so an easier pair only costs the proof that it is no harder. Stops at ``upper`` (the
    node cannot beat the best path) and after ``budget`` IDA* visits in all (the bound reached so
    far stays a lower bound). Returns ``(bound, visits)``.
    """
    n = tx.shape[0]
    cnt = 0
    for i in range(n):
        if (unsensed >> i) & 1:
            cnt += 1
    if cnt == 0:
        return 0, 0
    if cnt <= 2:
        return subset_bound(x, y, psi, sensed, sl, sr, unsensed, lo, upper, budget, work, iwork, ictr,
                            tx, ty, dpsi, chord, ds, half_length, half_width, eps, lookback, hcode,
                            rho, width, hp, table, origin, cell, cap)
    npairs = cnt * (cnt - 1) // 2
    masks = np.zeros(npairs, dtype=np.int64)
    hs = np.zeros(npairs, dtype=np.int64)
    k = 0
    for i in range(n):
        if (unsensed >> i) & 1:
            for j in range(i + 1, n):
                if (unsensed >> j) & 1:
                    masks[k] = (1 << i) | (1 << j)
                    hs[k] = h_moves(hcode, x, y, psi, masks[k], tx, ty, ds, rho, width, hp, table,
                                    origin, cell, cap)
                    k += 1
    low = lo
    visits = 0
    done = np.zeros(npairs, dtype=np.bool_)
    for _ in range(npairs):
        arg = -1
        for q in range(npairs):
            if not done[q] and (arg < 0 or hs[q] > hs[arg]):
                arg = q
        done[arg] = True
        if visits >= budget:
            break
        r, v = subset_bound(x, y, psi, sensed, sl, sr, masks[arg], low, upper, budget - visits, work,
                            iwork, ictr, tx, ty, dpsi, chord, ds, half_length, half_width, eps,
                            lookback, hcode, rho, width, hp, table, origin, cell, cap)
        visits += v
        if r > low:
            low = r
        if low >= upper:
            break
    return low, visits
