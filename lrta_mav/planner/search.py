"""``solve``: run LRTA*, NILRTA* or the exact IDA* on a scenario, anytime, with an honest status.

Two steps, so that one-off work never eats a search's time budget:

:func:`prepare`
    Validates the scenario, loads the compiled kernels (building or compiling them the first time)
    and builds or loads the heuristic's tables; :attr:`PreparedSearch.prepare_s` says what it cost.
:meth:`PreparedSearch.run`
    Starts the search clock, builds the initial feasible path and searches until the algorithm
    stops or a limit (:class:`~lrta_mav.planner.result.Limits`: time, deadline, node visits,
    trials, memory, callback) is reached.

:func:`solve` does both. The drivers are :mod:`.lrta` and :mod:`.exact` (compiled kernels) and
:mod:`.reference` (plain Python, the readable twin tested against the compiled one).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from lrta_mav.errors import PlanningError
from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.heuristics import ADMISSIBLE, DEFAULT_HEURISTIC, default_heuristic, heuristic_spec
from lrta_mav.planner.heuristics import prepare as prepare_heuristic
from lrta_mav.planner.hvalue import HeuristicParams, evaluate
from lrta_mav.planner.kernels import Kernels
from lrta_mav.planner.kernels.records import NodeState
from lrta_mav.planner.lrta import LrtaOutcome
from lrta_mav.planner.result import (
    LRTA_PAIR_BOUNDS,
    NO_PAIR_BOUNDS,
    STATUS_CALLBACK,
    STATUS_CONVERGED,
    STATUS_DEADLINE,
    STATUS_NODE_VISITS,
    STATUS_PAPER_CONVERGED,
    STATUS_TIME,
    STATUS_TRIALS,
    Limits,
    PairBounds,
    SearchResult,
    SearchStats,
)
from lrta_mav.planner.scenario import Scenario, scenario_from_dict
from lrta_mav.planner.seed import (
    COARSE_NI_TRIALS,
    SEED_NI_TRIALS,
    CoarseTree,
    Seed,
    coarse_scenario,
    loop_seed,
    seed_prefixes,
)
from lrta_mav.planner.tree import TreeParams, decode_moves, encode_moves, replay_moves, sense, tree_params

ALGORITHMS = ("lrta", "nilrta", "astar")
ENGINES = ("compiled", "python")
#: NILRTA*'s stop: consecutive trials without a shorter path (the paper's 10,000).
DEFAULT_NI_TRIALS = 10_000


@dataclass(frozen=True)
class PreparedSearch:
    """A search ready to run: validated scenario, loaded kernels, prepared heuristic.

    Attributes
    ----------
    scenario : Scenario
        The problem.
    algorithm : str
        ``lrta``, ``nilrta`` or ``astar``.
    heuristic : str
        The heuristic's registry name.
    engine : str
        ``compiled`` or ``python``.
    tree : TreeParams
        The scenario's tree constants.
    heur : HeuristicParams
        The prepared heuristic.
    bound : HeuristicParams
        An admissible heuristic for the proven lower bound (``heur`` itself when it is admissible).
    kernels : Kernels or None
        The compiled kernels (``None`` for the plain-Python engine).
    ni_trials : int
        NILRTA*'s non-improving trial count.
    pair_bounds : PairBounds
        Exact bounds inside LRTA* (none for inadmissible heuristics and for ``astar``).
    initial_moves : str or None
        A feasible branch to start from instead of the built-in initial path.
    seeds : tuple of str
        NILRTA*'s loop prefixes (:mod:`.seed`; empty: none, as for the other algorithms).
    seed_trials : int
        Non-improving trials of each seed's run.
    coarse : CoarseTree or None
        NILRTA*'s coarse tree for its coarse seed (:mod:`.seed`; ``None``: no coarse seed).
    coarse_trials : int
        Non-improving trials of the coarse seed's run.
    incumbent : PreparedSearch or None
        ``astar`` only: the NILRTA* search whose path IDA* starts from (its upper bound and its answer
        when stopped); ``None``: IDA* from the built-in initial path (or ``initial_moves``).
    prepare_s : float
        Wall time the preparation took [s] (kernels, tables).
    """

    scenario: Scenario
    algorithm: str
    heuristic: str
    engine: str
    tree: TreeParams
    heur: HeuristicParams
    bound: HeuristicParams
    kernels: Kernels | None
    ni_trials: int
    pair_bounds: PairBounds
    initial_moves: str | None
    prepare_s: float
    seeds: tuple[str, ...] = ()
    seed_trials: int = SEED_NI_TRIALS
    coarse: CoarseTree | None = None
    coarse_trials: int = COARSE_NI_TRIALS
    incumbent: PreparedSearch | None = None

    @property
    def admissible(self) -> bool:
        return heuristic_spec(self.heuristic).admissible

    def run(self, limits: Limits | None = None) -> SearchResult:
        """Search (the clock starts now); see :func:`solve` for what the result holds.

        Raises
        ------
        ValueError
            ``limits.max_nodes`` below 3 (the root's block).
        PlanningError
            No feasible path within the depth limit, or none found before a time limit.
        """
        return _run(self, limits or Limits())


def _check_limits(limits: Limits) -> None:
    if limits.max_nodes < 3:
        raise ValueError(f"max_nodes must be at least 3 (the root's block of slots), not {limits.max_nodes}")
    if limits.on_max_nodes not in ("prune", "stop"):
        raise ValueError(f"on_max_nodes must be 'prune' or 'stop', not {limits.on_max_nodes!r}")


def prepare(scenario: Scenario, algorithm: str = "lrta", heuristic: str | None = None,
            engine: str = "compiled", ni_trials: int = DEFAULT_NI_TRIALS, initial_moves: str | None = None,
            pair_bounds: bool | PairBounds = True, kernels: str | None = None,
            seeds: tuple[str, ...] | None = None, seed_trials: int = SEED_NI_TRIALS,
            coarse_trials: int | None = None, incumbent: bool = True) -> PreparedSearch:
    """Do the one-off work of a search before its clock starts (see :func:`solve` for the parameters).

    ``seeds``: NILRTA*'s loop prefixes (default :func:`~lrta_mav.planner.seed.seed_prefixes` of the step for
    ``nilrta`` without ``initial_moves``, none otherwise; other algorithms ignore them), each searched
    by a short NILRTA* run of ``seed_trials`` non-improving trials before NILRTA* proper (:mod:`.seed`).
    ``coarse_trials``: non-improving trials of NILRTA*'s coarse seed, which runs before them (default
    :data:`~lrta_mav.planner.seed.COARSE_NI_TRIALS` when the seeds are the default ones, else 0: none;
    none either when twice the step is above the step's range). Its coarse tree's heuristic is built here.

    ``incumbent`` (``astar`` without ``initial_moves`` only): run NILRTA* (its defaults, ``ni_trials``
    non-improving trials, the same engine) first, inside the same limits, and start IDA* from its
    path: IDA* then proves that path optimal or finds a shorter one, and a stopped IDA* answers
    with it rather than with the initial path. ``False``: IDA* alone from the initial path.

    ``kernels`` chooses the compiled kernels' mode (``auto``, ``aot``, ``jit``; default
    ``$LRTA_MAV_KERNELS`` or ``auto``, see :mod:`lrta_mav.planner.kernels`).

    Raises
    ------
    ValueError
        Unknown algorithm, engine or heuristic, or an inadmissible heuristic for ``astar``.
    InputError
        A scenario field out of its range, or a tree deeper than the budget.
    PlanningError
        ``initial_moves`` does not sense every target.
    """
    t0 = time.perf_counter()
    if algorithm not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    heuristic = heuristic or default_heuristic(algorithm)
    spec = heuristic_spec(heuristic)
    if algorithm == "astar" and not spec.admissible:
        raise ValueError(f"the exact search needs an admissible heuristic ({', '.join(ADMISSIBLE)}), "
                         f"not {heuristic!r}")
    _validate(scenario)
    if initial_moves is not None:
        rp = replay_moves(scenario, initial_moves)
        if not rp.all_sensed:
            raise PlanningError("the given initial path does not sense every target")
    k = None
    if engine == "compiled":
        from lrta_mav.planner.kernels import load

        k = load(kernels)
    heur = prepare_heuristic(scenario, heuristic, k)
    bound = heur if spec.admissible else prepare_heuristic(scenario, DEFAULT_HEURISTIC, k)
    pairs = NO_PAIR_BOUNDS
    if spec.admissible and algorithm != "astar" and pair_bounds is not False:
        if isinstance(pair_bounds, PairBounds):
            pairs = pair_bounds
        else:  # the defaults: LRTA* proves the best depth cheaper (cull_first); NILRTA* as before
            pairs = LRTA_PAIR_BOUNDS if algorithm == "lrta" else PairBounds()
    seeds_default = seeds is None and initial_moves is None
    if algorithm != "nilrta":
        seeds = ()
    elif seeds is None:
        seeds = seed_prefixes(scenario.step) if initial_moves is None else ()
    for s in seeds:
        encode_moves(s)  # a letter other than L, S, R is a MoveError now, not in the search
    if coarse_trials is None:
        coarse_trials = COARSE_NI_TRIALS if algorithm == "nilrta" and seeds_default else 0
    coarse = None
    if algorithm == "nilrta" and coarse_trials > 0:
        cs = coarse_scenario(scenario)
        if cs is not None:
            coarse = CoarseTree(scenario=cs, tree=tree_params(cs), heur=prepare_heuristic(cs, heuristic, k))
    inc = None
    if algorithm == "astar" and incumbent and initial_moves is None:
        inc = prepare(scenario, "nilrta", engine=engine, ni_trials=ni_trials, kernels=kernels)
    return PreparedSearch(scenario=scenario, algorithm=algorithm, heuristic=heuristic, engine=engine,
                          tree=tree_params(scenario), heur=heur, bound=bound, kernels=k, ni_trials=int(ni_trials),
                          pair_bounds=pairs, initial_moves=initial_moves, prepare_s=time.perf_counter() - t0,
                          seeds=tuple(seeds), seed_trials=int(seed_trials), coarse=coarse,
                          coarse_trials=int(coarse_trials), incumbent=inc)


def _validate(scenario: Scenario) -> None:
    """Every field within its documented range and the tree within its depth budget (the
    scenario-file checks, for scenarios built in code); raises :class:`InputError`."""
    scenario_from_dict(scenario.to_dict(), source="scenario")


#: The statuses of a search stopped by its limits (not by the memory cap).
_LIMIT_STOPS = (STATUS_TIME, STATUS_DEADLINE, STATUS_NODE_VISITS, STATUS_TRIALS, STATUS_CALLBACK)


def _run(p: PreparedSearch, limits: Limits, clock: SearchClock | None = None) -> SearchResult:
    """Run ``p`` on ``limits``, or on ``clock`` (a search it is part of: same start, same limits)."""
    _check_limits(limits)
    scenario, tree = p.scenario, p.tree
    if clock is None:
        clock = SearchClock(limits, limits.clock())
    s0 = scenario.start
    root_sensed = int(sense(tree, s0.x, s0.y, math.sin(s0.heading), math.cos(s0.heading)))
    initial_moves = p.initial_moves
    before: SearchResult | None = None  # astar's NILRTA* incumbent
    if p.incumbent is not None and root_sensed != tree.all_bits:
        before = _run(p.incumbent, limits, clock)
        initial_moves = before.moves
        clock = clock.after(before.stats.node_visits, before.stats.trials)
    if initial_moves is None:
        from lrta_mav.planner.initial import initial_path

        initial_moves = "" if root_sensed == tree.all_bits else initial_path(scenario, kernels=p.kernels,
                                                                             clock=clock, engine=p.engine)
    initial_steps = len(initial_moves)
    depth_limit = initial_steps if scenario.max_depth is None else scenario.max_depth
    if initial_steps > depth_limit:
        raise PlanningError(f"the initial feasible path has {initial_steps} moves, more than the depth "
                            f"limit max_depth={depth_limit}; raise max_depth")
    counters: dict[str, float] = {}
    only_incumbent = False
    if initial_steps == 0:
        moves, lb, status = "", 0, STATUS_CONVERGED
        counters = dict(peak_nodes=1)
    elif before is not None and (before.converged or before.status in _LIMIT_STOPS):
        # NILRTA* proved its own path (its bound met its length), or used up the limits: no IDA*
        only_incumbent = True
        b = before.stats
        moves, status, lb = before.moves, before.status, before.lower_bound_steps
        counters = dict(node_visits=b.node_visits, trials=b.trials, nodes_created=b.nodes_created,
                        peak_nodes=b.peak_nodes, node_visits_to_best=b.node_visits_to_best,
                        time_to_best_s=b.time_to_best_s)
    elif p.algorithm == "astar":
        from lrta_mav.planner.exact import ida_compiled, ida_reference

        root = NodeState(s0.x, s0.y, s0.heading, root_sensed, tree.lookback, tree.lookback)
        if p.kernels is not None:
            out = ida_compiled(p.kernels, tree, p.heur, root, initial_steps, clock)
        else:
            out = ida_reference(tree, p.heur, root, initial_steps, clock)
        b = before.stats if before is not None else SearchStats()
        # the incumbent's work and IDA*'s, one search: visits, trials (NILRTA*'s and IDA*'s iterations)
        counters = dict(node_visits=b.node_visits + out.node_visits, trials=b.trials + out.iterations,
                        nodes_created=b.nodes_created + out.nodes_created, peak_nodes=max(b.peak_nodes, out.peak_nodes),
                        node_visits_to_best=b.node_visits_to_best, time_to_best_s=b.time_to_best_s)
        status = out.status
        if out.moves is not None:
            moves = decode_moves(out.moves)
            counters["node_visits_to_best"] = b.node_visits + out.node_visits
            counters["time_to_best_s"] = clock.elapsed()
        else:
            moves = initial_moves
        if status == STATUS_CONVERGED:
            lb = len(moves)
        else:  # both searches' bounds are proven
            lb = max(out.lower_bound, before.lower_bound_steps if before is not None else 0)
    else:
        ni = p.ni_trials if p.algorithm == "nilrta" else 0
        seed = Seed(moves=initial_moves)
        seeding = bool(p.seeds) or p.coarse is not None
        if seeding:
            seed = loop_seed(scenario, tree, p.heur, initial_moves, clock, p.kernels, p.seeds, p.seed_trials,
                             p.coarse, p.coarse_trials)
        why = clock.exceeded(seed.node_visits, seed.trials) if seeding else None
        if why:  # the seeds used up a limit: their best branch, the root's initial value as the bound
            res = LrtaOutcome(moves=seed.moves, root_h=_root_bound(p, root_sensed), status=why,
                              node_visits=0, node_visits_to_best=0, trials=0, nodes_created=0, peak_nodes=0,
                              bound_visits=0, bound_nodes=0, time_to_best_s=0.0)
        else:
            if seeding:  # the seeds' work counts against the search's visit and trial limits
                clock = clock.after(seed.node_visits, seed.trials)
            main = clock.limits
            if p.kernels is not None:
                from lrta_mav.planner.lrta import lrta_compiled

                res = lrta_compiled(p.kernels, scenario, tree, p.heur, seed.moves, main, clock, ni, p.pair_bounds)
            else:
                from lrta_mav.planner.reference import lrta_reference

                res = lrta_reference(scenario, tree, p.heur, seed.moves, main, clock, ni, p.pair_bounds)
        moves, status = res.moves, res.status
        if len(moves) < len(seed.moves):  # NILRTA* proper found the best branch
            v2b, t_best = seed.node_visits + res.node_visits_to_best, res.time_to_best_s
        else:
            v2b, t_best = seed.node_visits_to_best, seed.time_to_best_s
        counters = dict(node_visits=seed.node_visits + res.node_visits, node_visits_to_best=v2b,
                        trials=seed.trials + res.trials, nodes_created=res.nodes_created, peak_nodes=res.peak_nodes,
                        time_to_best_s=t_best, bound_visits=res.bound_visits, prunes=res.prunes)
        if p.admissible:
            # learned values of an admissible heuristic stay lower bounds: the root's is proven
            lb = len(moves) if status == STATUS_CONVERGED else min(len(moves), res.root_h)
        else:
            # the paper's stopping rule is no proof, and learned values are no bounds: the proven
            # bound is the admissible heuristic's at the root
            if status == STATUS_CONVERGED:
                status = STATUS_PAPER_CONVERGED
            lb = min(len(moves), _root_bound(p, root_sensed))
    # a search that was its incumbent alone ended at the incumbent's last reading of the clock
    elapsed = before.stats.time_s if only_incumbent and before is not None else clock.elapsed()
    rp = replay_moves(scenario, moves)
    if not rp.all_sensed:  # a broken search must never hand out a path that misses a target
        raise PlanningError("internal error: the search returned a path that does not sense every target")
    converged = status == STATUS_CONVERGED and lb == len(moves)
    stats = SearchStats(node_visits=int(counters.get("node_visits", 0)),
                        node_visits_to_best=int(counters.get("node_visits_to_best", 0)),
                        trials=int(counters.get("trials", 0)), nodes_created=int(counters.get("nodes_created", 0)),
                        peak_nodes=int(counters.get("peak_nodes", 0)), time_s=elapsed,
                        time_to_best_s=float(counters.get("time_to_best_s", 0.0)), initial_steps=initial_steps,
                        bound_visits=int(counters.get("bound_visits", 0)), prunes=int(counters.get("prunes", 0)),
                        prepare_s=p.prepare_s,
                        kernels=p.kernels.mode if p.kernels is not None else "python")
    first = tuple(int(d) for d in rp.first_sensed_depth if d is not None)
    return SearchResult(scenario=scenario, algorithm=p.algorithm, heuristic=p.heuristic, engine=p.engine,
                        moves=moves, poses=rp.poses, first_sensed_depth=first, order=rp.order,
                        lower_bound_steps=int(min(lb, len(moves))), converged=converged, status=status,
                        max_depth=depth_limit, stats=stats)


def _root_bound(p: PreparedSearch, root_sensed: int) -> int:
    """The admissible heuristic's value at the root: a proven lower bound on ``k*``."""
    s0 = p.scenario.start
    if root_sensed == p.tree.all_bits:
        return 0
    return evaluate(p.tree, p.bound, s0.x, s0.y, s0.heading, p.tree.all_bits & ~root_sensed)


def solve(scenario: Scenario, algorithm: str = "lrta", limits: Limits | None = None,
          heuristic: str | None = None, engine: str = "compiled", ni_trials: int = DEFAULT_NI_TRIALS,
          initial_moves: str | None = None, pair_bounds: bool | PairBounds = True,
          kernels: str | None = None, seeds: tuple[str, ...] | None = None,
          seed_trials: int = SEED_NI_TRIALS, coarse_trials: int | None = None,
          incumbent: bool = True) -> SearchResult:
    """Search the scenario's tree for the shortest branch that senses every target.

    Parameters
    ----------
    scenario : Scenario
        The problem (lengths in its own unit; see :class:`Scenario`).
    algorithm : {"lrta", "nilrta", "astar"}
        LRTA* to convergence, NILRTA* (stops after ``ni_trials`` trials without a shorter path),
        or the exact IDA* ("astar": a best-first search by iterative deepening on ``g + h``).
    limits : Limits, optional
        Stop conditions (time, deadline, node visits, trials, callback) and the memory cap. The
        time limit counts the search only (:func:`prepare` runs before its clock starts; the
        result's ``stats.prepare_s`` reports it).
    heuristic : str, optional
        A name of :data:`lrta_mav.planner.heuristics.REGISTRY`; default
        :func:`~lrta_mav.planner.heuristics.default_heuristic` (``mhp-turn`` for ``lrta`` and
        ``astar``, ``mhp-reach`` for ``nilrta``). ``astar``
        accepts only admissible ones. With an inadmissible one (the paper's), LRTA*'s stop is
        reported as ``paper_converged`` (not a proof) and the lower bound is the admissible
        default heuristic's value at the root.
    engine : {"compiled", "python"}
        The compiled kernels or the plain-Python reference (same results, much slower).
    ni_trials : int
        NILRTA*'s non-improving trial count.
    initial_moves : str, optional
        A feasible branch to start from instead of the built-in initial path.
    pair_bounds : bool or PairBounds
        LRTA* / NILRTA* only, admissible heuristics only (ignored otherwise). When the search has
        not converged after ``PairBounds.after`` node visits, each node a trial then reaches gets,
        once, its ``h`` raised by an exact IDA* run from that node's pose, sensed set and look-back
        counters, cut at the best depth found: at depth ``<= PairBounds.depth``, to the moves the
        hardest pair of its unsensed targets needs; deeper, within ``PairBounds.exact_within``
        moves of the best depth and with at most ``PairBounds.exact_left`` targets left, to the
        exact remaining depth. Every expanded node then also passes ``h - 1`` down to its
        children. All bounds stay lower bounds, so convergence still proves optimality. The IDA*
        visits are moves from node to node too and are **counted in** ``node_visits`` (and shown
        apart as ``bound_visits``). ``True`` uses the defaults: for NILRTA* ``PairBounds()``, for
        LRTA* ``LRTA_PAIR_BOUNDS`` (the same with ``cull_first``: an exact remaining-depth bound
        first asks, in one IDA* pass, whether the node can beat the best depth at all);
        ``False`` runs the paper's plain LRTA*.
    kernels : str, optional
        Mode of the compiled kernels (``auto``, ``aot``, ``jit``).
    seeds : tuple of str, optional
        NILRTA* only: loop prefixes whose subtrees short NILRTA* runs (``seed_trials`` non-improving
        trials each) search before NILRTA* proper, for a tighter first upper bound (:mod:`.seed`;
        default :func:`~lrta_mav.planner.seed.seed_prefixes` of the step unless ``initial_moves`` is given;
        ``()``: none, the paper's NILRTA* from its initial path). Their visits and trials are
        counted in the result's and obey ``limits``.
    seed_trials : int
        Non-improving trials of each seed's run.
    coarse_trials : int, optional
        NILRTA* only: non-improving trials of the coarse seed, a NILRTA* run in the tree of twice the
        step whose branch (as moves of this tree) and its first moves are seeded before ``seeds``
        (:mod:`.seed`; default :data:`~lrta_mav.planner.seed.COARSE_NI_TRIALS` with the default seeds,
        else 0: none). Counted and limited like the seeds.
    incumbent : bool
        ``astar`` without ``initial_moves`` only: NILRTA* (``ni_trials``) runs first, inside the same
        limits, and IDA* starts from its path, which it proves optimal or improves on; a stopped
        IDA* answers with that path (or a shorter one it found), and the lower bound is the larger
        of the two searches' proven ones. Visits, trials (NILRTA*'s plus IDA*'s iterations) and
        times are the two searches' together; ``stats.initial_steps`` is the incumbent's length.
        ``False``: IDA* alone from the built-in initial path.

    Returns
    -------
    SearchResult
        Always a feasible path (the best found), the proven lower bound and the status.

    Raises
    ------
    ValueError
        Unknown algorithm, engine or heuristic.
    InputError
        A scenario field out of range.
    PlanningError
        No feasible path exists within the depth limit (or none was found before a time limit).
    """
    return prepare(scenario, algorithm, heuristic=heuristic, engine=engine, ni_trials=ni_trials,
                   initial_moves=initial_moves, pair_bounds=pair_bounds, kernels=kernels, seeds=seeds,
                   seed_trials=seed_trials, coarse_trials=coarse_trials, incumbent=incumbent).run(limits)
