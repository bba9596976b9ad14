"""``solve``: run LRTA*, NILRTA* or the exact IDA* on a scenario, anytime, with an honest status.

The driver owns the clock and the limits; the loops themselves are in :mod:`.compiled` (numba)
or :mod:`.reference` (plain Python, the readable twin tested against the compiled one).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from lrta_mav.errors import PlanningError
from lrta_mav.planner import compiled as C
from lrta_mav.planner.heuristics import ADMISSIBLE, DEFAULT_HEURISTIC, HeuristicData, h_moves, prepare
from lrta_mav.planner.initial import initial_path
from lrta_mav.planner.result import (
    STATUS_CALLBACK,
    STATUS_CONVERGED,
    STATUS_MEMORY,
    STATUS_NO_IMPROVEMENT,
    STATUS_NODE_VISITS,
    STATUS_TIME,
    STATUS_TRIALS,
    Limits,
    SearchResult,
    SearchStats,
)
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import TreeGeometry, child_pose, geometry, next_since, replay_moves, sensed_bits

ALGORITHMS = ("lrta", "nilrta", "astar")
ENGINES = ("compiled", "python")
#: NILRTA*'s stop: consecutive trials without a shorter path (the paper's 10,000).
DEFAULT_NI_TRIALS = 10_000
#: Node visits per compiled call between checks of the clock and the stop callback.
CHUNK_VISITS = 200_000


@dataclass(frozen=True)
class PairBounds:
    """When and how LRTA* raises node ``h`` values to bounds found by exact IDA* (see :func:`solve`).

    Attributes
    ----------
    depth : int
        Nodes at most this deep get the exact pair bound (-1: none).
    after : int
        Node visits made before the first bound (scenarios that converge before are searched
        exactly as by the plain LRTA*).
    budget : int
        IDA* node visits allowed per pair-bounded node (all its pairs together).
    exact_within : int
        Deeper nodes at most this many moves above the best depth found get the exact remaining
        depth of all their unsensed targets (0: none).
    exact_budget : int
        IDA* node visits allowed per such node.
    exact_left : int
        Only nodes with at most this many unsensed targets get the exact remaining depth (an
        IDA* visit costs several LRTA* visits of wall time, and more with many targets).
    """

    depth: int = 3
    after: int = 1_000_000
    budget: int = 300_000
    exact_within: int = 14
    exact_budget: int = 100_000
    exact_left: int = 3


#: No bounds: the paper's plain LRTA* / NILRTA*.
NO_PAIR_BOUNDS = PairBounds(depth=-1, exact_within=0)


@dataclass
class _Clock:
    limits: Limits
    t0: float

    def exceeded(self, visits: int, trials: int) -> str | None:
        lim = self.limits
        if lim.time_s is not None and time.perf_counter() - self.t0 >= lim.time_s:
            return STATUS_TIME
        if lim.node_visits is not None and visits >= lim.node_visits:
            return STATUS_NODE_VISITS
        if lim.trials is not None and trials >= lim.trials:
            return STATUS_TRIALS
        if lim.stop is not None and lim.stop():
            return STATUS_CALLBACK
        return None

    def chunk(self, visits: int) -> int:
        lim = self.limits
        n = CHUNK_VISITS
        if lim.node_visits is not None:
            n = max(1, min(n, lim.node_visits - visits))
        return n


def _hargs(hd: HeuristicData) -> tuple:
    return (hd.code, hd.rho, hd.width, hd.hp, hd.table, hd.table_origin, hd.table_cell, hd.table_cap)


def _gargs(g: TreeGeometry) -> tuple:
    return (g.tx, g.ty, g.dpsi, g.chord, g.ds, g.half_length, g.half_width, g.eps, g.lookback, g.all_bits)


def _root_h(g: TreeGeometry, hd: HeuristicData, x: float, y: float, psi: float, sensed: int) -> int:
    if sensed == g.all_bits:
        return 0
    return int(h_moves(hd.code, x, y, psi, g.all_bits & ~sensed, g.tx, g.ty, g.ds, hd.rho, hd.width,
                       hd.hp, hd.table, hd.table_origin, hd.table_cell, hd.table_cap))


# --------------------------------------------------------------------------------------- LRTA*
def _lrta_compiled(scenario: Scenario, g: TreeGeometry, hd: HeuristicData, best_moves: str,
                   limits: Limits, clock: _Clock, ni_limit: int,
                   pairs: PairBounds = NO_PAIR_BOUNDS) -> tuple[str, int, str, dict]:
    best = len(best_moves)
    cap_slots = 3 * max(1024, min(limits.max_nodes // 3, 1 << 16))
    px = np.zeros(cap_slots)
    py = np.zeros(cap_slots)
    ppsi = np.zeros(cap_slots)
    sensed = np.zeros(cap_slots, dtype=np.int64)
    h = np.zeros(cap_slots, dtype=np.int32)
    child = np.full(cap_slots, -1, dtype=np.int32)
    pflag = np.zeros(cap_slots, dtype=np.int8)
    work = np.zeros((3, best + 2))
    iwork = np.zeros((5, best + 2), dtype=np.int64)
    ictr = np.zeros(C.N_ICOUNTERS, dtype=np.int64)
    freelist = np.zeros(cap_slots // 3, dtype=np.int32)
    stack = np.zeros(cap_slots // 3, dtype=np.int32)
    ctr = np.zeros(C.N_COUNTERS, dtype=np.int64)
    bm = np.zeros(best + 1, dtype=np.int8)
    for k, m in enumerate(best_moves):
        bm[k] = "LSR".index(m)
    path_nodes = np.zeros(best + 2, dtype=np.int32)
    path_moves = np.zeros(best + 1, dtype=np.int8)
    s0 = scenario.start
    px[0], py[0], ppsi[0] = s0.x, s0.y, s0.heading
    sensed[0] = sensed_bits(s0.x, s0.y, s0.heading, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    h[0] = _root_h(g, hd, s0.x, s0.y, s0.heading, int(sensed[0]))
    ctr[C.C_BLOCKS] = 1
    ctr[C.C_PEAK] = 3
    ctr[C.C_BEST] = best
    status = ""
    t_best = 0.0
    while True:
        code = C.lrta_run(  # type: ignore[call-arg]
            px, py, ppsi, sensed, h, child, freelist, stack, ctr, bm, path_nodes, path_moves,
                          *_gargs(g), *_hargs(hd), clock.chunk(int(ctr[C.C_VISITS])), ni_limit,
                          limits.trials or 0, pflag, pairs.depth, pairs.after, pairs.budget,
                          pairs.exact_within, pairs.exact_budget, pairs.exact_left,
                          work, iwork, ictr)
        if ctr[C.C_IMPROVED]:
            ctr[C.C_IMPROVED] = 0
            t_best = time.perf_counter() - clock.t0
        if code == C.R_CONVERGED:
            status = STATUS_CONVERGED
            break
        if code == C.R_NO_IMPROVEMENT:
            status = STATUS_NO_IMPROVEMENT
            break
        if code == C.R_TRIALS:
            status = STATUS_TRIALS
            break
        if code == C.R_GROW:
            n = px.shape[0]
            if n >= limits.max_nodes:
                status = STATUS_MEMORY
                break
            size = min(2 * n, 3 * (limits.max_nodes // 3))
            px, py, ppsi = (np.resize(a, size) for a in (px, py, ppsi))
            sensed = np.resize(sensed, size)
            h = np.resize(h, size)
            child = np.concatenate([child, np.full(size - n, -1, dtype=np.int32)])
            pflag = np.resize(pflag, size)
            freelist = np.resize(freelist, size // 3)
            stack = np.resize(stack, size // 3)
        why = clock.exceeded(int(ctr[C.C_VISITS]), int(ctr[C.C_TRIALS]))
        if why:
            status = why
            break
    best = int(ctr[C.C_BEST])
    moves = "".join("LSR"[int(v)] for v in bm[:best])
    lb = best if status == STATUS_CONVERGED else min(best, int(h[0]))
    stats = dict(node_visits=int(ctr[C.C_VISITS]), node_visits_to_best=int(ctr[C.C_V2B]),
                 trials=int(ctr[C.C_TRIALS]), nodes_created=int(ctr[C.C_CREATED]),
                 peak_nodes=int(ctr[C.C_PEAK]), time_to_best_s=t_best,
                 pair_visits=int(ctr[C.C_PAIR_VISITS]), pair_nodes=int(ctr[C.C_PAIR_NODES]))
    return moves, lb, status, stats


# ---------------------------------------------------------------------------------------- IDA*
def _ida_compiled(g: TreeGeometry, hd: HeuristicData, root: tuple[float, float, float, int, int, int],
                  upper: int, clock: _Clock | None, max_visits: int | None = None
                  ) -> tuple[list[int] | None, int, str, dict]:
    """Exact search for a goal shallower than ``upper`` from ``root = (x, y, psi, sensed, sl, sr)``.

    Returns (moves of an optimal goal or None when none is shallower than ``upper``, proven lower
    bound, status, counters).
    """
    x, y, psi, sensed0, sl0, sr0 = root
    n = upper + 2
    sx, sy, spsi = np.zeros(n), np.zeros(n), np.zeros(n)
    ssensed = np.zeros(n, dtype=np.int64)
    ssl = np.zeros(n, dtype=np.int64)
    ssr = np.zeros(n, dtype=np.int64)
    snext = np.zeros(n, dtype=np.int64)
    smove = np.zeros(n, dtype=np.int64)
    ctr = np.zeros(C.N_ICOUNTERS, dtype=np.int64)
    bound = max(1, _root_h(g, hd, x, y, psi, sensed0))
    status = STATUS_CONVERGED
    found: list[int] | None = None
    while bound < upper:
        ctr[C.I_BOUND] = bound
        ctr[C.I_DEPTH] = 0
        ctr[C.I_NEXT] = C.INF
        ctr[C.I_ITER] += 1
        sx[0], sy[0], spsi[0] = x, y, psi
        ssensed[0], ssl[0], ssr[0], snext[0] = sensed0, sl0, sr0, 0
        code = 0
        while code == 0:
            budget = CHUNK_VISITS if clock is None else clock.chunk(int(ctr[C.I_VISITS]))
            if max_visits is not None:
                budget = min(budget, max(1, max_visits - int(ctr[C.I_VISITS])))
            code = C.ida_run(  # type: ignore[call-arg]
                sx, sy, spsi, ssensed, ssl, ssr, snext, smove, ctr, *_gargs(g), *_hargs(hd),
                             budget)
            if code == 0:
                why = clock.exceeded(int(ctr[C.I_VISITS]), int(ctr[C.I_ITER])) if clock else None
                if max_visits is not None and ctr[C.I_VISITS] >= max_visits:
                    why = STATUS_NODE_VISITS
                if why:
                    stats = dict(node_visits=int(ctr[C.I_VISITS]), trials=int(ctr[C.I_ITER]),
                                 nodes_created=int(ctr[C.I_CREATED]), peak_nodes=bound + 1)
                    return None, bound, why, stats
        if code == 1:
            k = int(ctr[C.I_FOUND])
            found = [int(v) for v in smove[:k]]
            break
        bound = max(bound + 1, int(ctr[C.I_NEXT]))
    lb = len(found) if found is not None else upper
    stats = dict(node_visits=int(ctr[C.I_VISITS]), trials=int(ctr[C.I_ITER]),
                 nodes_created=int(ctr[C.I_CREATED]), peak_nodes=min(bound, upper) + 1)
    return found, lb, status, stats


def single_target_leg(scenario: Scenario, moves_prefix: list[int], target: int, max_moves: int,
                      max_visits: int = 20_000_000) -> list[int] | None:
    """Fewest moves, after ``moves_prefix``, that sense ``target``; ``None`` if none within ``max_moves``."""
    sub = Scenario(targets=(scenario.targets[target],), start=scenario.start, step=scenario.step,
                   footprint=scenario.footprint, turn_radius=scenario.turn_radius,
                   lookback=scenario.effective_lookback)
    g = geometry(sub)
    hd = prepare(sub, "reach")
    x, y, psi = sub.start.x, sub.start.y, sub.start.heading
    sl = sr = g.lookback
    for m in moves_prefix:
        x, y, psi = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
        sl, sr = next_since(m, sl, sr, g.lookback)
    sensed = sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    if sensed:
        return []
    found, _, status, _ = _ida_compiled(g, hd, (x, y, psi, int(sensed), sl, sr), max_moves + 1, None,
                                        max_visits=max_visits)
    return found


# ---------------------------------------------------------------------------------------- solve
def solve(scenario: Scenario, algorithm: str = "lrta", limits: Limits | None = None,
          heuristic: str | None = None, engine: str = "compiled", ni_trials: int = DEFAULT_NI_TRIALS,
          initial_moves: str | None = None, pair_bounds: bool | PairBounds = True) -> SearchResult:
    """Search the scenario's tree for the shortest branch that senses every target.

    Parameters
    ----------
    scenario : Scenario
        The problem (lengths in its own unit; see :class:`Scenario`).
    algorithm : {"lrta", "nilrta", "astar"}
        LRTA* to convergence, NILRTA* (stops after ``ni_trials`` trials without a shorter path),
        or the exact IDA* ("astar": a best-first search by iterative deepening on ``g + h``).
    limits : Limits, optional
        Stop conditions (time, node visits, trials, callback) and the memory cap.
    heuristic : str, optional
        Initial heuristic (:data:`lrta_mav.planner.heuristics.HEURISTICS`); default ``mhp-reach``.
        ``astar`` accepts only admissible ones.
    engine : {"compiled", "python"}
        The numba loop or the plain-Python reference (same results, much slower).
    ni_trials : int
        NILRTA*'s non-improving trial count.
    initial_moves : str, optional
        A feasible branch to start from instead of the built-in initial path.
    pair_bounds : bool or PairBounds
        LRTA* / NILRTA* only, admissible heuristics only (ignored otherwise). When the search has
        not converged after ``PairBounds.after`` node visits, each node a trial then reaches gets,
        once, its ``h`` raised by an exact IDA* run from that node's pose, sensed set and look-back
        counters, cut at the best depth found: at depth ``<= PairBounds.depth``, to the moves the
        hardest pair of its unsensed targets needs (sensing every target needs at least sensing
        that pair; with one or two left it is the exact remaining depth); deeper, within
        ``PairBounds.exact_within`` moves of the best depth and with at most
        ``PairBounds.exact_left`` targets left, to the exact remaining depth. Every
        expanded node then also passes ``h - 1`` down to its children. All bounds stay lower
        bounds, so convergence still proves optimality. The IDA* visits are moves from node to
        node too and are **counted in** ``node_visits``. ``True`` uses the :class:`PairBounds`
        defaults (scenarios that converge within ``after`` visits are searched exactly as
        without); ``False`` runs the paper's plain LRTA*.

    Returns
    -------
    SearchResult
        Always a feasible path (the best found), the proven lower bound and the status.

    Raises
    ------
    ValueError
        Unknown algorithm, engine or heuristic.
    PlanningError
        No feasible path exists within the depth limit.
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    heuristic = heuristic or DEFAULT_HEURISTIC
    if algorithm == "astar" and heuristic not in ADMISSIBLE:
        raise ValueError(f"the exact search needs an admissible heuristic ({', '.join(ADMISSIBLE)}), "
                         f"not {heuristic!r}")
    limits = limits or Limits()
    t0 = time.perf_counter()
    clock = _Clock(limits, t0)
    g = geometry(scenario)
    hd = prepare(scenario, heuristic)
    s0 = scenario.start
    root_sensed = int(sensed_bits(s0.x, s0.y, s0.heading, g.tx, g.ty, g.half_length, g.half_width, g.eps))
    if initial_moves is None:
        initial_moves = "" if root_sensed == g.all_bits else initial_path(scenario)
    else:
        rp = replay_moves(scenario, initial_moves)
        if not rp.all_sensed:
            raise PlanningError("the given initial path does not sense every target")
    initial_steps = len(initial_moves)
    depth_limit = initial_steps if scenario.max_depth is None else scenario.max_depth
    if initial_steps > depth_limit:
        raise PlanningError(f"the initial feasible path has {initial_steps} moves, more than the depth "
                            f"limit max_depth={depth_limit}; raise max_depth")
    extra: dict = {}
    if initial_steps == 0:
        moves, lb, status = "", 0, STATUS_CONVERGED
        extra = dict(node_visits=0, trials=0, nodes_created=0, peak_nodes=1)
    elif algorithm == "astar":
        if engine == "compiled":
            found, lb, status, extra = _ida_compiled(g, hd, (s0.x, s0.y, s0.heading, root_sensed,
                                                             g.lookback, g.lookback), initial_steps, clock)
        else:
            from lrta_mav.planner.reference import ida_reference

            found, lb, status, extra = ida_reference(scenario, g, hd, initial_steps, clock)
        if found is not None:
            moves = "".join("LSR"[m] for m in found)
            extra["node_visits_to_best"] = extra["node_visits"]
            extra["time_to_best_s"] = time.perf_counter() - t0
        else:
            moves = initial_moves
        if status == STATUS_CONVERGED:
            lb = len(moves)
    else:
        ni = ni_trials if algorithm == "nilrta" else 0
        pairs = NO_PAIR_BOUNDS
        if heuristic in ADMISSIBLE and pair_bounds is not False:
            pairs = pair_bounds if isinstance(pair_bounds, PairBounds) else PairBounds()
        if engine == "compiled":
            moves, lb, status, extra = _lrta_compiled(scenario, g, hd, initial_moves, limits, clock, ni,
                                                      pairs)
        else:
            from lrta_mav.planner.reference import lrta_reference

            moves, lb, status, extra = lrta_reference(scenario, g, hd, initial_moves, limits, clock, ni,
                                                      pairs)
    elapsed = time.perf_counter() - t0
    rp = replay_moves(scenario, moves)
    if not rp.all_sensed:  # a broken search must never hand out a path that misses a target
        raise PlanningError("internal error: the search returned a path that does not sense every target")
    converged = status == STATUS_CONVERGED and lb == len(moves)
    stats = SearchStats(node_visits=extra.get("node_visits", 0),
                        node_visits_to_best=extra.get("node_visits_to_best", 0),
                        trials=extra.get("trials", 0), nodes_created=extra.get("nodes_created", 0),
                        peak_nodes=extra.get("peak_nodes", 0), time_s=elapsed,
                        time_to_best_s=extra.get("time_to_best_s", 0.0), initial_steps=initial_steps,
                        bound_visits=extra.get("pair_visits", 0))
    first = tuple(int(d) for d in rp.first_sensed_depth if d is not None)
    return SearchResult(scenario=scenario, algorithm=algorithm, heuristic=heuristic, engine=engine,
                        moves=moves, poses=rp.poses, first_sensed_depth=first, order=rp.order,
                        lower_bound_steps=int(min(lb, len(moves))), converged=converged, status=status,
                        max_depth=depth_limit, stats=stats)
