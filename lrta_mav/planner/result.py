"""What a search takes (stop conditions) and returns (the best path, bound, status, counters)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lrta_mav.planner.scenario import Scenario

STATUS_CONVERGED = "converged"  # proven optimal
#: LRTA* with an inadmissible heuristic met its stopping rule (root value >= best length): the
#: paper's convergence, which is not a proof of optimality.
STATUS_PAPER_CONVERGED = "paper_converged"
STATUS_NO_IMPROVEMENT = "no_improvement"  # NILRTA*'s own stop: N trials without a shorter path
STATUS_TIME = "stopped:time"
STATUS_NODE_VISITS = "stopped:node_visits"
STATUS_TRIALS = "stopped:trials"
STATUS_MEMORY = "stopped:memory"
STATUS_CALLBACK = "stopped:callback"
STATUS_DEADLINE = "stopped:deadline"
#: Every status a result can carry.
STATUSES = (STATUS_CONVERGED, STATUS_PAPER_CONVERGED, STATUS_NO_IMPROVEMENT, STATUS_TIME, STATUS_DEADLINE,
            STATUS_NODE_VISITS, STATUS_TRIALS, STATUS_MEMORY, STATUS_CALLBACK)


@dataclass(frozen=True)
class Limits:
    """When a search must stop, whatever it has found (it then returns the best path so far).

    Attributes
    ----------
    time_s : float or None
        Budget of the search itself [s], read on ``clock`` from the moment the search starts
        (after the one-off preparation: kernel loading, table builds). Honoured within
        :data:`TIME_TOLERANCE_S` plus 5 %.
    deadline : float or None
        A point on ``clock`` (``time.monotonic()`` by default) by which the search must stop, for an
        overall budget that also pays for preparation (``plan``).
    node_visits : int or None
        Budget of node visits (moves from node to node, the paper's count).
    trials : int or None
        Budget of trials (LRTA*) or iterations (IDA*).
    max_nodes : int
        Cap on tree nodes held in memory at once (LRTA*: 41 bytes a node).
    on_max_nodes : {"prune", "stop"}
        LRTA* / NILRTA* at the cap: ``prune`` (the default) drops the deep part of the learned tree
        and goes on (the kept values stay lower bounds, the dropped ones are relearned); ``stop``
        ends the search with ``stopped:memory``.
    stop : callable or None
        Called between chunks of work (at least every few hundredths of a second); the search
        stops when it returns True.
    clock : callable
        Monotonic seconds; the time limits are read from it (injectable for tests).
    """

    time_s: float | None = None
    deadline: float | None = None
    node_visits: int | None = None
    trials: int | None = None
    max_nodes: int = 20_000_000
    on_max_nodes: str = "prune"
    stop: Callable[[], bool] | None = None
    clock: Callable[[], float] = time.monotonic


#: A search stops at most this long after its time limit or deadline, plus 5 % of the limit [s].
TIME_TOLERANCE_S = 0.25


@dataclass(frozen=True)
class PairBounds:
    """When and how LRTA* raises node ``h`` values to bounds found by exact IDA* (see :func:`~lrta_mav.planner.solve`).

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
        Only nodes with at most this many unsensed targets get the exact remaining depth.
    cull_first : bool
        Before deepening such an exact bound from the node's value, one IDA* pass at the bound
        ``best - depth - 1`` asks whether the node can beat the best path at all; when it cannot
        (the usual answer once the best path is optimal) that proof is the bound and the shallower
        iterations are skipped. Same bounds; fewer IDA* visits where the pass culls, more where it
        does not.
    """

    depth: int = 3
    after: int = 1_000_000
    budget: int = 300_000
    exact_within: int = 14
    exact_budget: int = 100_000
    exact_left: int = 3
    cull_first: bool = False


#: LRTA*'s default bounds: :class:`PairBounds` with ``cull_first`` (NILRTA*'s default is ``PairBounds()``).
LRTA_PAIR_BOUNDS = PairBounds(cull_first=True)

#: No bounds: the paper's plain LRTA* / NILRTA*.
NO_PAIR_BOUNDS = PairBounds(depth=-1, exact_within=0)


@dataclass(frozen=True)
class SearchStats:
    """Work counters (docs/PLANNER.md, "Counting work").

    Attributes
    ----------
    node_visits : int
        Moves made from node to node over the whole search (all trials).
    node_visits_to_best : int
        ``node_visits`` at the moment the best path was found.
    trials : int
        LRTA* trials from the root (IDA*: iterations).
    nodes_created : int
        Tree nodes created (children generated).
    peak_nodes : int
        Most tree nodes held in memory at once.
    time_s : float
        Time of the search [s] (initial path included; preparation not).
    time_to_best_s : float
        Time from the search's start until the best path was found [s].
    initial_steps : int
        Length of the initial feasible path [moves].
    bound_visits : int
        Of ``node_visits``, those made by the exact IDA* runs that raise LRTA*'s bounds
        (``pair_bounds``); 0 for the plain LRTA*.
    prunes : int
        Times the learned tree was cut back at the memory cap (``Limits.on_max_nodes="prune"``).
    prepare_s : float
        One-off preparation before the search clock started [s]: loading (or compiling) the
        kernels and building or loading the heuristic's tables.
    kernels : str
        ``aot``, ``jit`` (the compiled engine's kernels) or ``python``.
    """

    node_visits: int = 0
    node_visits_to_best: int = 0
    trials: int = 0
    nodes_created: int = 0
    peak_nodes: int = 0
    time_s: float = 0.0
    time_to_best_s: float = 0.0
    initial_steps: int = 0
    bound_visits: int = 0
    prunes: int = 0
    prepare_s: float = 0.0
    kernels: str = ""


@dataclass(frozen=True)
class SearchResult:
    """The outcome of a search: always a feasible path.

    Attributes
    ----------
    scenario : Scenario
        The problem solved.
    algorithm : str
        ``lrta``, ``nilrta`` or ``astar``.
    heuristic : str
        Name of the initial heuristic used.
    engine : str
        ``compiled`` (numba) or ``python`` (the reference implementation).
    moves : str
        The best branch, one letter (L/S/R) a move from the start pose.
    poses : numpy.ndarray, shape (steps + 1, 3)
        ``x, y, psi`` at every node of the branch [scenario units, rad].
    first_sensed_depth : tuple of int
        Depth at which each target is first sensed.
    order : tuple of int
        Target indices in the order first sensed.
    lower_bound_steps : int
        Proven lower bound on the tree-optimal depth ``k*`` [moves].
    converged : bool
        True only when optimality is proven (``lower_bound_steps == steps``).
    status : str
        ``converged`` (proven), ``paper_converged`` (LRTA*'s stopping rule met with an inadmissible
        heuristic: no proof), ``no_improvement`` (NILRTA*'s stop) or ``stopped:<limit>``.
    max_depth : int
        The depth limit ``D`` the search worked under.
    stats : SearchStats
        Work counters.
    """

    scenario: Scenario
    algorithm: str
    heuristic: str
    engine: str
    moves: str
    poses: np.ndarray
    first_sensed_depth: tuple[int, ...]
    order: tuple[int, ...]
    lower_bound_steps: int
    converged: bool
    status: str
    max_depth: int
    stats: SearchStats = field(default_factory=SearchStats)

    @property
    def steps(self) -> int:
        return len(self.moves)

    @property
    def length(self) -> float:
        """Path length ``steps * dS`` [scenario length unit]."""
        return self.steps * self.scenario.ds

    @property
    def lower_bound(self) -> float:
        """Proven lower bound on the tree-optimal length [scenario length unit]."""
        return self.lower_bound_steps * self.scenario.ds

    def to_dict(self) -> dict[str, Any]:
        """The result form of docs/PLANNER.md (JSON-ready); ``wind`` only when the scenario has wind."""
        s = self.stats
        d: dict[str, Any] = {
            "algorithm": self.algorithm,
            "heuristic": self.heuristic,
            "engine": self.engine,
            "length": self.length,
            "steps": self.steps,
            "moves": self.moves,
            "order": list(self.order),
            "first_sensed_depth": list(self.first_sensed_depth),
            "converged": self.converged,
            "status": self.status,
            "lower_bound": self.lower_bound,
            "lower_bound_steps": self.lower_bound_steps,
            "max_depth": self.max_depth,
            "node_visits": s.node_visits,
            "node_visits_to_best": s.node_visits_to_best,
            "trials": s.trials,
            "nodes_created": s.nodes_created,
            "peak_nodes": s.peak_nodes,
            "initial_steps": s.initial_steps,
            "bound_visits": s.bound_visits,
            "prunes": s.prunes,
            "time_s": s.time_s,
            "time_to_best_s": s.time_to_best_s,
            "prepare_s": s.prepare_s,
            "kernels": s.kernels,
            "poses": self.poses.tolist(),
        }
        if self.scenario.wind != (0.0, 0.0):
            d["wind"] = list(self.scenario.wind)
        return d
