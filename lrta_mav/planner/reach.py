"""First-sensing table of the tree, in the vehicle's own frame (for the ``mhp-reach`` heuristic), and the same
table split by the branch's net turn (:attr:`ReachTable.turns`, for ``mhp-turn``).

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
load them instead of rebuilding. A cache file records the table format's version, the digest of
the sources that built it and a checksum of its contents; one that does not load, or whose
records disagree, is rebuilt (with one warning) and rewritten.

The enumeration loops are the kernels ``reach_fill``, ``reach_frontier`` and ``reach_extend``
(:mod:`lrta_mav.planner.kernels.source`).
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import zipfile
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from lrta_mav.planner.hvalue import TURNS_DTYPE
from lrta_mav.planner.tree import next_since, turn_allowed, unit_tree

if TYPE_CHECKING:
    from lrta_mav.planner.kernels import Kernels

#: Tree nodes enumerated at most to build one table.
NODE_BUDGET = 400_000
#: Cell size [R_t] (the smallest; larger footprints or extents get coarser cells, see :func:`cell_size`).
CELL = 0.025
#: Most cells a side of the table may have.
MAX_SIDE = 1024
#: Most cells one footprint may cover (the enumeration rasterises every node's footprint).
MAX_FOOTPRINT_CELLS = 4000
#: Nodes of the frontier level used to extend the table beyond its enumerated depth.
FRONTIER_BUDGET = 5_000
#: Only cells within this distance of the vehicle are extended [R_t] (beyond it the
#: straight-line bound is close to the truth).
EXTEND_RADIUS = 4.0
#: Frontier-extension passes (each reaches about the frontier depth further).
EXTEND_PASSES = 4
#: Version of the table's construction and cache format (raise it when either changes).
TABLE_VERSION = 4

_log = logging.getLogger(__name__)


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
    turns : numpy.ndarray of TURNS_DTYPE (int16), shape (n, n, 2 K + 1), or shape (0, 0, 0)
        The table by net turn: ``turns[ia, ic, K + m]`` is a lower bound on the moves after which a
        branch can sense a point of the cell with its net turn (R moves less L moves) equal to ``m``
        at that moment (at least ``table``; ``|m| > K`` needs more than ``K`` moves). A cell's net
        turns lie side by side in memory (the heuristic reads them in a row). Empty when loaded from
        the cache without it (:func:`turn_table` loads it).
    """

    table: np.ndarray
    origin: float
    cell: float
    cap: int
    depth: int
    turns: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 0), dtype=TURNS_DTYPE))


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


def cell_size(depth: int, dpsi: float, length: float, width: float) -> float:
    """The table's cell [R_t]: :data:`CELL`, coarser when the table or one footprint would have too many cells.

    A coarser cell only lowers the table's values (the cell tests are conservative), so it stays
    admissible.
    """
    rho = math.hypot(length / 2, width / 2)
    extent = depth * dpsi + rho
    return max(CELL, 2.0 * (extent + 2 * CELL) / (MAX_SIDE - 8), math.sqrt(length * width / MAX_FOOTPRINT_CELLS))


def frontier_clusters(depth: int, dpsi: float, lookback: int, grid: float, kernels: Kernels | None = None
                      ) -> np.ndarray:
    """Depth-``depth`` nodes of the history-free tree, grouped by heading and a ``grid`` position cell.

    Returns
    -------
    numpy.ndarray, shape (m, 5)
        Per group: centre ``x, y`` of the members' bounding box, heading ``psi`` (the members'
        headings agree to rounding: every heading is the root's plus a whole number of ``dpsi``),
        and the box's half sizes ``ex, ey`` [R_t]. Every member lies inside its group's box.
    """
    from lrta_mav.planner.kernels import load

    count = _level_counts(lookback, depth)[depth]
    poses = np.zeros((count, 3))
    n = (kernels or load()).reach_frontier(depth, unit_tree(dpsi, 0.0, 0.0, lookback), poses,
                                           np.zeros((3, depth + 1)), np.zeros((3, depth + 1), dtype=np.int64))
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


def build_table(dpsi: float, length: float, width: float, lookback: int,
                budget: int = NODE_BUDGET, cell: float | None = None,
                frontier_budget: int = FRONTIER_BUDGET, passes: int = EXTEND_PASSES,
                kernels: Kernels | None = None) -> ReachTable:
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
    from lrta_mav.planner.kernels import load

    k = kernels or load()
    depth = _depth_for_budget(dpsi, lookback, budget)
    if cell is None:
        cell = cell_size(depth, dpsi, length, width)
    ds = dpsi
    rho = math.hypot(length / 2, width / 2)
    extent = depth * ds + rho + 2 * cell
    n = int(math.ceil(2 * extent / cell))
    origin = -n * cell / 2
    cap = depth + 1
    turns = np.full((2 * depth + 1, n, n), cap, dtype=TURNS_DTYPE)
    k.reach_fill(turns, origin, cell, depth, unit_tree(dpsi, length, width, lookback), np.zeros((3, depth + 1)),
                 np.zeros((5, depth + 1), dtype=np.int64))
    turns = np.minimum(turns, turns[::-1, :, ::-1])  # add the skipped mirror images (net turn -m, cross -c)
    table = np.ascontiguousarray(turns.min(axis=0).astype(np.int32))
    kf = min(depth, _depth_for_level(lookback, frontier_budget))
    if passes > 0 and kf > 0:
        clusters = frontier_clusters(kf, dpsi, lookback, cell, k)
        todo = table >= cap
        scratch = np.zeros(table.shape, dtype=np.int64)
        for _ in range(passes):
            nxt = table.copy()
            if k.reach_extend(table, nxt, todo, origin, cell, kf, clusters, ds, rho, cap, EXTEND_RADIUS,
                              scratch) == 0:
                break
            table = nxt
    # a branch that senses the point with net turn m is one that senses it: never below the table
    turns = np.ascontiguousarray(np.maximum(turns, table[None, :, :]).astype(TURNS_DTYPE).transpose(1, 2, 0))
    return ReachTable(table=table, origin=origin, cell=cell, cap=cap, depth=depth, turns=turns)


def _depth_for_level(lookback: int, budget: int) -> int:
    """Largest depth whose level holds at most ``budget`` nodes."""
    counts = _level_counts(lookback, 60)
    depth = 0
    for d, c in enumerate(counts):
        if c > budget:
            break
        depth = d
    return depth


def _builder_digest() -> str:
    """Digest of the sources that build a table (the kernels' sources and this file)."""
    from lrta_mav.planner.kernels import source_digest

    h = hashlib.sha1(source_digest().encode())
    h.update(Path(__file__).read_bytes())
    return h.hexdigest()


def _checksum(tab: ReachTable) -> str:
    h = hashlib.sha1(np.ascontiguousarray(tab.table, dtype=np.int32).tobytes())
    h.update(f"{tab.origin!r}|{tab.cell!r}|{tab.cap}|{tab.depth}|{tab.table.shape}".encode())
    return h.hexdigest()


def table_key(dpsi: float, length: float, width: float, lookback: int) -> str:
    """What a table is built from: its parameters and the construction's constants."""
    return (f"v{TABLE_VERSION}|{dpsi!r}|{length!r}|{width!r}|{lookback}|{NODE_BUDGET}|{CELL!r}|{MAX_SIDE}|"
            f"{MAX_FOOTPRINT_CELLS}|{FRONTIER_BUDGET}|{EXTEND_PASSES}|{EXTEND_RADIUS!r}")


def cache_path(dpsi: float, length: float, width: float, lookback: int, builder: str | None = None) -> Path:
    """The disk-cache file of a table built by ``builder`` (default: these sources).

    The name covers the builder too, so two installed versions sharing one cache folder keep a
    table each instead of rebuilding the other's on every run.
    """
    from lrta_mav.planner.kernels import cache_root

    b = _builder_digest() if builder is None else builder
    name = hashlib.sha1(f"{table_key(dpsi, length, width, lookback)}|{b}".encode()).hexdigest()[:20] + ".npz"
    return cache_root() / name


def _load_cached(path: Path, key: str, builder: str) -> ReachTable | None:
    """The table in ``path`` if it is complete and was built from ``key`` by ``builder``; else ``None``.

    Raises
    ------
    ValueError
        The file exists but is damaged or disagrees with its records (the caller rebuilds it).
    """
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            if int(z["version"]) != TABLE_VERSION or str(z["key"]) != key:
                raise ValueError("built for other parameters or another version")
            if str(z["builder"]) != builder:
                return None  # built by other sources: rebuild quietly (an upgrade, not damage)
            tab = ReachTable(table=np.ascontiguousarray(z["table"], dtype=np.int32), origin=float(z["origin"]),
                             cell=float(z["cell"]), cap=int(z["cap"]), depth=int(z["depth"]))
            if str(z["checksum"]) != _checksum(tab):
                raise ValueError("its contents do not match their checksum")
            return tab
    except (OSError, KeyError, zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"it does not load ({type(exc).__name__})") from None


@lru_cache(maxsize=32)
def first_sensing_table(dpsi: float, length: float, width: float, lookback: int,
                        kernels: Kernels | None = None) -> ReachTable:
    """The table for these parameters (R_t units), from memory, the disk cache, or built anew (with ``kernels``).

    A damaged cache file is reported with one warning (logger ``lrta_mav.planner.reach``) and
    rebuilt; an unwritable cache folder only means the table is rebuilt next time.
    """
    key = table_key(dpsi, length, width, lookback)
    builder = _builder_digest()
    path = cache_path(dpsi, length, width, lookback, builder)
    try:
        tab = _load_cached(path, key, builder)
        if tab is not None:
            return tab
    except ValueError as exc:
        _log.warning("lrta-mav: warning: the planner's cached table %s is damaged (%s); rebuilding it", path, exc)
    tab = build_table(dpsi, length, width, lookback, kernels=kernels)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(tmp, version=TABLE_VERSION, key=key, builder=builder, checksum=_checksum(tab), table=tab.table,
                 origin=tab.origin, cell=tab.cell, cap=tab.cap, depth=tab.depth)
        os.replace(tmp, path)
        _save_turns(tab, dpsi, length, width, lookback, builder)
    except OSError:
        pass  # a read-only home: the table is rebuilt next time, nothing else changes
    return ReachTable(table=tab.table, origin=tab.origin, cell=tab.cell, cap=tab.cap, depth=tab.depth)


def _turns_checksum(turns: np.ndarray, key: str) -> str:
    h = hashlib.sha1(np.ascontiguousarray(turns, dtype=TURNS_DTYPE).tobytes())
    h.update(f"{key}|{turns.shape}".encode())
    return h.hexdigest()


def _turns_path(dpsi: float, length: float, width: float, lookback: int, builder: str) -> Path:
    return cache_path(dpsi, length, width, lookback, builder).with_suffix(".turns.npz")


def _save_turns(tab: ReachTable, dpsi: float, length: float, width: float, lookback: int, builder: str) -> None:
    key = table_key(dpsi, length, width, lookback)
    path = _turns_path(dpsi, length, width, lookback, builder)
    tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
    np.savez(tmp, key=key, builder=builder, checksum=_turns_checksum(tab.turns, key), turns=tab.turns)
    os.replace(tmp, path)


@lru_cache(maxsize=8)
def turn_table(dpsi: float, length: float, width: float, lookback: int, kernels: Kernels | None = None
               ) -> np.ndarray:
    """:attr:`ReachTable.turns` for these parameters (R_t units): from memory, the disk cache (a file beside
    the first-sensing table's), or built anew with the table (both files then rewritten).

    A damaged or mismatched file is rebuilt (one warning when damaged), as for :func:`first_sensing_table`.
    """
    key = table_key(dpsi, length, width, lookback)
    builder = _builder_digest()
    path = _turns_path(dpsi, length, width, lookback, builder)
    if path.exists():
        try:
            with np.load(path, allow_pickle=False) as z:
                turns = np.ascontiguousarray(z["turns"], dtype=TURNS_DTYPE)
                if str(z["key"]) == key and str(z["builder"]) == builder and \
                        str(z["checksum"]) == _turns_checksum(turns, key):
                    return turns
                _log.warning("lrta-mav: warning: the planner's cached table %s is damaged; rebuilding it", path)
        except (OSError, KeyError, ValueError, zipfile.BadZipFile, EOFError) as exc:
            _log.warning("lrta-mav: warning: the planner's cached table %s is damaged (%s); rebuilding it", path,
                         type(exc).__name__)
    tab = build_table(dpsi, length, width, lookback, kernels=kernels)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        _save_turns(tab, dpsi, length, width, lookback, builder)
    except OSError:
        pass
    return tab.turns
