"""Exact first-sensing table of the tree, in the vehicle's own frame (for the ``mhp-reach`` heuristic).

For a vehicle at the origin heading along ``+along``, cell ``(ia, ic)`` of the table holds the
fewest moves after which some branch of the tree (same ``dpsi``, footprint and look-back, from a
node with no turn history, which allows a superset of any node's branches) has a footprint that
intersects the cell. It is therefore a lower bound on the moves needed to sense any target in
that cell, from any node of any tree with the same parameters. Cells no branch reaches within the
table's depth ``K`` hold ``K + 1``; targets outside the table get ``K + 1`` too.

The tree is enumerated to the largest depth whose node count stays within a budget; cell tests
are conservative (a cell is marked when its centre lies in the footprint grown by half the
cell's diagonal), which can only lower the values, so the bound stays admissible.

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
TABLE_VERSION = 1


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
        mark = True


def build_table(dpsi: float, length: float, width: float, lookback: int,
                budget: int = NODE_BUDGET, cell: float = CELL) -> ReachTable:
    """Enumerate the tree and build the table (no caching). Lengths in R_t units."""
    depth = _depth_for_budget(dpsi, lookback, budget)
    ds = dpsi
    extent = depth * ds + math.hypot(length / 2, width / 2) + 2 * cell
    n = int(math.ceil(2 * extent / cell))
    origin = -n * cell / 2
    cap = depth + 1
    table = np.full((n, n), cap, dtype=np.int32)
    _fill(table, origin, cell, depth, dpsi, chord_length(1.0, dpsi), ds, length / 2, width / 2, lookback)
    return ReachTable(table=table, origin=origin, cell=cell, cap=cap, depth=depth)


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lrta-mav"


@lru_cache(maxsize=32)
def first_sensing_table(dpsi: float, length: float, width: float, lookback: int) -> ReachTable:
    """The table for these parameters (R_t units), from memory, the disk cache, or built anew."""
    key = f"v{TABLE_VERSION}|{dpsi!r}|{length!r}|{width!r}|{lookback}|{NODE_BUDGET}|{CELL!r}"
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
