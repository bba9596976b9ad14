"""First-sensing table of the tree, in the vehicle's own frame (for the ``mhp-reach`` heuristic).

For a vehicle at the origin heading along ``+along``, cell ``(ia, ic)`` of the table holds a lower
bound on the fewest moves after which some branch of the tree (same ``dpsi``, footprint and
look-back, from a node with no turn history, which allows a superset of any node's branches) can
sense a point of that cell. It is therefore a lower bound on the moves needed to sense any target
in that cell, from any node of any tree with the same parameters.

Built in two stages (:func:`build_table` proves both admissible):

1. exact enumeration of the tree to the largest depth ``K`` whose node count stays within a
   budget; cell tests are conservative (a cell is marked when its centre lies in the footprint
   grown by half the cell's diagonal), which can only lower the values. Cells no branch reaches
   within ``K`` moves get ``K + 1``; targets outside the table get ``K + 1`` too.
2. frontier extension of those cells: a branch that needs more than ``K`` moves passes through a
   node of a shallower frontier level ``kf`` and still needs, from there, at least the table's
   value seen from that node; repeated passes carry exact-enumeration information to about
   ``K + 2 kf`` moves (at ``dpsi = 0.2``: ``K = 15``, ``kf = 10``, values up to about 31, where
   the first stage stopped at 16).

Lengths here are in turn-radius units (``R_t = 1``). Tables are cached in memory per parameter
set, and on disk (``$XDG_CACHE_HOME/lrta-mav`` or ``~/.cache/lrta-mav``) so that later processes
load them instead of rebuilding.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numba import njit

from lrta_mav.planner.tree import child_pose, chord_length, next_since, turn_allowed

#: Tree nodes enumerated at most to build one table.
NODE_BUDGET = 400_000
#: Cell size [R_t].
CELL = 0.025
#: Nodes of the frontier level used to extend the table beyond its enumerated depth.
FRONTIER_BUDGET = 5_000
#: Only cells within this distance of the vehicle are extended [R_t] (beyond it the
#: straight-line bound is close to the truth).
EXTEND_RADIUS = 4.0
#: Frontier-extension passes (each reaches about the frontier depth further).
EXTEND_PASSES = 4
TABLE_VERSION = 2


@dataclass(frozen=True)
class ReachTable:
    """A first-sensing table.

    Attributes
    ----------
    table : numpy.ndarray of int32, shape (n, n)
        Moves lower bound, indexed ``[along cell, cross cell]``.
    origin : float
        Coordinate of the first cell's lower edge on both axes [R_t].
    cell : float
        Cell size [R_t].
    cap : int
        ``K + 1``, the value outside the enumerated depth.
    depth : int
        ``K``, the depth enumerated.
    """

    table: np.ndarray
    origin: float
    cell: float
    cap: int
    depth: int


def _depth_for_budget(dpsi: float, lookback: int, budget: int) -> int:
    """Largest depth whose tree (root included) has at most ``budget`` nodes."""
    counts = _level_counts(lookback, 60)
    total = 0
    depth = 0
    for d, c in enumerate(counts):
        total += c
        if total > budget:
            break
        depth = d
    return depth


def _level_counts(lookback: int, levels: int) -> list[int]:
    """Nodes per level of a tree with look-back ``lookback`` (state: moves since last L / R)."""
    states = {(lookback, lookback): 1}
    out = [1]
    for _ in range(levels):
        nxt: dict[tuple[int, int], int] = {}
        for (sl, sr), c in states.items():
            for m in (0, 1, 2):
                if turn_allowed(m, sl, sr, lookback):
                    key = next_since(m, sl, sr, lookback)
                    nxt[key] = nxt.get(key, 0) + c
        states = nxt
        out.append(sum(states.values()))
    return out


@njit(cache=True)
def _fill(table: np.ndarray, origin: float, cell: float, depth: int, dpsi: float, chord: float,
          ds: float, half_length: float, half_width: float, lookback: int) -> None:
    n = table.shape[0]
    grow = cell * 0.7072  # half the cell diagonal, rounded up
    hl = half_length + 1e-9 + grow
    hw = half_width + 1e-9 + grow
    # explicit DFS stack
    sx = np.zeros(depth + 1)
    sy = np.zeros(depth + 1)
    spsi = np.zeros(depth + 1)
    ssl = np.zeros(depth + 1, dtype=np.int64)
    ssr = np.zeros(depth + 1, dtype=np.int64)
    snext = np.zeros(depth + 1, dtype=np.int64)
    sturned = np.zeros(depth + 1, dtype=np.bool_)
    ssl[0] = lookback
    ssr[0] = lookback
    d = 0
    mark = True
    while d >= 0:
        if mark:
            # rasterise the footprint of the node at depth d (vehicle frame: along = y, cross = x)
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
                    if table[ia, jc] <= d:
                        continue
                    cx = origin + (jc + 0.5) * cell
                    dx = cx - x
                    dy = cy - y
                    along = dx * s + dy * c
                    cross = dx * c - dy * s
                    if abs(along) <= hl and abs(cross) <= hw:
                        table[ia, jc] = d
            mark = False
        if d == depth or snext[d] > 2:
            d -= 1
            continue
        m = snext[d]
        snext[d] += 1
        if m == 2 and not sturned[d]:
            continue  # first turn R: the mirror image of a first-turn-L branch (see build_table)
        if not turn_allowed(m, ssl[d], ssr[d], lookback):
            continue
        x2, y2, p2 = child_pose(sx[d], sy[d], spsi[d], m, dpsi, chord, ds)
        sl2, sr2 = next_since(m, ssl[d], ssr[d], lookback)
        d += 1
        sx[d] = x2
        sy[d] = y2
        spsi[d] = p2
        ssl[d] = sl2
        ssr[d] = sr2
        snext[d] = 0
        sturned[d] = sturned[d - 1] or m != 1
        mark = True


@njit(cache=True)
def _frontier(depth: int, dpsi: float, chord: float, ds: float, lookback: int, out: np.ndarray) -> int:
    """Write the pose ``(x, y, psi)`` of every depth-``depth`` node of the history-free tree into ``out``."""
    sx = np.zeros(depth + 1)
    sy = np.zeros(depth + 1)
    spsi = np.zeros(depth + 1)
    ssl = np.zeros(depth + 1, dtype=np.int64)
    ssr = np.zeros(depth + 1, dtype=np.int64)
    snext = np.zeros(depth + 1, dtype=np.int64)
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
        x2, y2, p2 = child_pose(sx[d], sy[d], spsi[d], m, dpsi, chord, ds)
        sl2, sr2 = next_since(m, ssl[d], ssr[d], lookback)
        d += 1
        sx[d] = x2
        sy[d] = y2
        spsi[d] = p2
        ssl[d] = sl2
        ssr[d] = sr2
        snext[d] = 0
    return n


def frontier_clusters(depth: int, dpsi: float, lookback: int, grid: float) -> np.ndarray:
    """Depth-``depth`` nodes of the history-free tree, grouped by heading and a ``grid`` position cell.

    Returns
    -------
    numpy.ndarray, shape (m, 5)
        Per group: centre ``x, y`` of the members' bounding box, heading ``psi`` (the members'
        headings agree to rounding: every heading is the root's plus a whole number of ``dpsi``),
        and the box's half sizes ``ex, ey`` [R_t]. Every member lies inside its group's box.
    """
    count = _level_counts(lookback, depth)[depth]
    poses = np.zeros((count, 3))
    n = _frontier(depth, dpsi, chord_length(1.0, dpsi), dpsi, lookback, poses)
    poses = poses[:n]
    k = np.rint(poses[:, 2] / dpsi).astype(np.int64)
    gx = np.floor(poses[:, 0] / grid).astype(np.int64)
    gy = np.floor(poses[:, 1] / grid).astype(np.int64)
    _, inv = np.unique(np.stack([k, gx, gy], axis=1), axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    m = int(inv.max()) + 1
    lo_x = np.full(m, np.inf)
    hi_x = np.full(m, -np.inf)
    lo_y = np.full(m, np.inf)
    hi_y = np.full(m, -np.inf)
    np.minimum.at(lo_x, inv, poses[:, 0])
    np.maximum.at(hi_x, inv, poses[:, 0])
    np.minimum.at(lo_y, inv, poses[:, 1])
    np.maximum.at(hi_y, inv, poses[:, 1])
    psi = np.zeros(m)
    psi[inv] = poses[:, 2]
    return np.stack([(lo_x + hi_x) / 2, (lo_y + hi_y) / 2, psi, (hi_x - lo_x) / 2 + 1e-12,
                     (hi_y - lo_y) / 2 + 1e-12], axis=1)


@njit(cache=True)
def _extend(src: np.ndarray, dst: np.ndarray, todo: np.ndarray, origin: float, cell: float,
            kf: int, clusters: np.ndarray, ds: float, rho: float, out_value: int,
            radius: float) -> int:
    """One frontier-extension pass: ``dst[p] = max(src[p], kf + min over groups of a bound)``.

    For every cell ``p`` with ``todo[p]`` (no branch senses it within the table's depth), the
    bound of a frontier group is the larger of ``src``'s minimum over every cell that the
    group's nodes can see the cell ``p`` in (in their own frame) and the straight-line bound
    from the nearest point of the group's box. Only the half ``cross >= 0`` is computed; the
    mirror cell gets the same value (the tree is mirror-symmetric). Returns the number of
    cells raised.

    ``todo`` is cleared for cells whose minimum came from a value below ``out_value``: source
    cells below it are never raised (only cells at ``out_value`` or above are), so a later pass
    would give the same value.
    """
    n = src.shape[0]
    half = 0.5 * cell
    big = 1 << 29
    best = np.full((n, n), big, dtype=np.int64)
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


def build_table(dpsi: float, length: float, width: float, lookback: int,
                budget: int = NODE_BUDGET, cell: float = CELL,
                frontier_budget: int = FRONTIER_BUDGET, passes: int = EXTEND_PASSES) -> ReachTable:
    """Enumerate the tree and build the table (no caching). Lengths in R_t units.

    Stage 1 marks, for every cell, the fewest moves after which some branch's footprint
    (grown by half a cell diagonal) touches it, enumerating the tree to depth ``K``.

    Stage 2 (frontier extension) raises the cells no branch reaches within ``K`` moves.
    Proof of admissibility: let ``kf <= K`` be the frontier depth. A branch that senses a point
    of cell ``p`` first at depth ``D > K >= kf`` passes through a depth-``kf`` node ``n`` and from
    there needs ``D - kf`` more moves. The branches below ``n`` form a subtree of the
    history-free tree rooted at ``n``'s pose (a turn history only removes branches), so
    ``D - kf`` is at least the table's value at the point's position in ``n``'s frame,
    which is at least the table's minimum over every cell that the cell ``p``, seen from any
    pose of ``n``'s group (same heading, position in the group's box), can fall into; and at
    least ``ceil((r - rho) / dS)`` with ``r`` the distance between the cell and the box, as every
    move displaces the vehicle by at most ``dS`` and sensing needs a distance within ``rho``.
    Points outside the table are at a distance that needs more than ``K`` moves (the table
    covers ``K dS + rho``), so ``K + 1`` bounds them. Hence ``kf + min over groups`` of those
    bounds is a lower bound on ``D``, and ``max`` of it with the stage-1 value is too. Each pass
    uses the previous pass's table (itself a lower bound from a history-free node), so the
    passes can be repeated; each reaches about ``kf`` moves deeper.
    """
    depth = _depth_for_budget(dpsi, lookback, budget)
    ds = dpsi
    rho = math.hypot(length / 2, width / 2)
    extent = depth * ds + rho + 2 * cell
    n = int(math.ceil(2 * extent / cell))
    origin = -n * cell / 2
    cap = depth + 1
    table = np.full((n, n), cap, dtype=np.int32)
    _fill(table, origin, cell, depth, dpsi, chord_length(1.0, dpsi), ds, length / 2, width / 2, lookback)
    table = np.minimum(table, table[:, ::-1])  # add the mirror images of the skipped branches
    kf = min(depth, _depth_for_level(lookback, frontier_budget))
    if passes > 0 and kf > 0:
        clusters = frontier_clusters(kf, dpsi, lookback, cell)
        todo = table >= cap
        for _ in range(passes):
            nxt = table.copy()
            if _extend(table, nxt, todo, origin, cell, kf, clusters, ds, rho, cap, EXTEND_RADIUS) == 0:
                break
            table = nxt
    return ReachTable(table=table, origin=origin, cell=cell, cap=cap, depth=depth)


def _depth_for_level(lookback: int, budget: int) -> int:
    """Largest depth whose level holds at most ``budget`` nodes."""
    counts = _level_counts(lookback, 60)
    depth = 0
    for d, c in enumerate(counts):
        if c > budget:
            break
        depth = d
    return depth


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lrta-mav"


@lru_cache(maxsize=32)
def first_sensing_table(dpsi: float, length: float, width: float, lookback: int) -> ReachTable:
    """The table for these parameters (R_t units), from memory, the disk cache, or built anew."""
    key = (f"v{TABLE_VERSION}|{dpsi!r}|{length!r}|{width!r}|{lookback}|{NODE_BUDGET}|{CELL!r}|"
           f"{FRONTIER_BUDGET}|{EXTEND_PASSES}|{EXTEND_RADIUS!r}")
    name = hashlib.sha1(key.encode()).hexdigest()[:20] + ".npz"
    path = _cache_dir() / name
    try:
        with np.load(path) as z:
            if str(z["key"]) == key:
                return ReachTable(table=z["table"], origin=float(z["origin"]), cell=float(z["cell"]),
                                  cap=int(z["cap"]), depth=int(z["depth"]))
    except (OSError, KeyError, ValueError):
        pass
    tab = build_table(dpsi, length, width, lookback)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(tmp, key=key, table=tab.table, origin=tab.origin, cell=tab.cell, cap=tab.cap,
                 depth=tab.depth)
        os.replace(tmp, path)
    except OSError:
        pass  # a read-only home: the table is rebuilt next time, nothing else changes
    return tab
