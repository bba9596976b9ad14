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

import numpy as np
from numba import njit

from lrta_mav.planner.heuristics import h_moves
from lrta_mav.planner.tree import child_pose, next_since, sensed_bits, turn_allowed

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
def lrta_run(px: np.ndarray, py: np.ndarray, ppsi: np.ndarray, sensed: np.ndarray, h: np.ndarray,
             child: np.ndarray, freelist: np.ndarray, stack: np.ndarray, ctr: np.ndarray,
             best_moves: np.ndarray, path_nodes: np.ndarray, path_moves: np.ndarray,
             tx: np.ndarray, ty: np.ndarray, dpsi: float, chord: float, ds: float,
             half_length: float, half_width: float, eps: float, lookback: int, all_bits: int,
             hcode: int, rho: float, width: float, hp: np.ndarray, table: np.ndarray,
             origin: float, cell: float, cap: int,
             visit_budget: int, ni_limit: int, trial_limit: int) -> int:
    """Run LRTA* trials until convergence, a limit, or ``visit_budget`` more node visits.

    Node 0 is the root (block 0). ``ni_limit > 0`` makes it NILRTA* (stop after that many
    consecutive trials without a shorter path). Returns one of the ``R_*`` codes.
    """
    cap_blocks = h.shape[0] // 3
    stop_visits = ctr[C_VISITS] + visit_budget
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
                    if not turn_allowed(m, sl, sr, lookback):
                        h[c] = INF
                        sensed[c] = 0
                        continue
                    x2, y2, p2 = child_pose(px[node], py[node], ppsi[node], m, dpsi, chord, ds)
                    px[c] = x2
                    py[c] = y2
                    ppsi[c] = p2
                    sb = sensed[node] | sensed_bits(x2, y2, p2, tx, ty, half_length, half_width, eps)
                    sensed[c] = sb
                    if sb == all_bits:
                        h[c] = 0
                    else:
                        h[c] = h_moves(hcode, x2, y2, p2, all_bits & ~sb, tx, ty, ds, rho, width, hp,
                                       table, origin, cell, cap)
                    ctr[C_CREATED] += 1
                child[node] = 3 * b
                held = 3 * (ctr[C_BLOCKS] - ctr[C_NFREE])
                if held > ctr[C_PEAK]:
                    ctr[C_PEAK] = held
            first = child[node]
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

    Stack level 0 must hold the root. Returns 1 when a goal was found (its moves are
    ``smove[:ctr[I_FOUND]]``), 2 when the iteration ended without a goal (then ``ctr[I_NEXT]`` is the
    smallest ``f`` above the bound that was pruned: no goal lies below it), 0 when the budget ran out.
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
        sb = ssensed[d] | sensed_bits(x2, y2, p2, tx, ty, half_length, half_width, eps)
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
        hv = h_moves(hcode, x2, y2, p2, all_bits & ~sb, tx, ty, ds, rho, width, hp, table, origin, cell, cap)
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
