"""One benchmark run: its specification, its execution (in a worker) and its CSV row.

A :class:`RunSpec` is a small frozen value that pickles cheaply, so the same spec travels to a
local process pool or to a Dask worker; :func:`execute` rebuilds the scenario from its seed there
(nothing but the seed crosses the wire), solves it and returns the row as a plain dict.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from lrta_mav.bench.scenarios import paper_scenario, scenario_id

#: CSV columns, in file order.
COLUMNS = (
    "run_id", "scenario_id", "seed", "n_targets", "step", "lookback", "algorithm", "heuristic", "engine",
    "time_limit_s", "length", "steps", "lower_bound", "converged", "status", "node_visits",
    "node_visits_to_best", "trials", "nodes_created", "peak_nodes", "initial_steps", "search_time_s",
    "time_to_best_s", "wall_time_s", "moves",
)

#: The solver every run calls unless a spec names another (``module:function``).
DEFAULT_SOLVER = "lrta_mav.planner:solve"


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep.

    Attributes
    ----------
    seed : int
        The scenario's own seed (see :func:`lrta_mav.bench.scenarios.paper_scenario`).
    n_targets : int
        Targets in the scenario.
    step : float
        ``dpsi`` [rad].
    algorithm : str
        ``lrta``, ``nilrta`` or ``astar``.
    lookback : int or None
        Look-back; None for the default of the step.
    heuristic : str or None
        Initial heuristic name; None for the planner's default.
    time_limit_s : float or None
        Wall-clock limit of the search [s].
    engine : str
        ``compiled`` or ``python``.
    solver : str
        ``module:function`` called as ``solve(scenario, algorithm=, limits=, heuristic=, engine=)``.
    """

    seed: int
    n_targets: int
    step: float
    algorithm: str
    lookback: int | None = None
    heuristic: str | None = None
    time_limit_s: float | None = 60.0
    engine: str = "compiled"
    solver: str = DEFAULT_SOLVER

    @property
    def effective_lookback(self) -> int:
        from lrta_mav.planner.scenario import default_lookback

        return default_lookback(self.step) if self.lookback is None else self.lookback

    @property
    def run_id(self) -> str:
        """Unique key of the run inside a sweep (resume skips ids already in the CSV)."""
        return (f"{self.algorithm}_N{self.n_targets}_dpsi{self.step:.4f}_lb{self.effective_lookback}"
                f"_s{self.seed}")


def resolve_solver(name: str) -> Callable[..., Any]:
    """Import ``module:function``.

    Raises
    ------
    ValueError
        ``name`` is not of the form ``module:function``.
    """
    module, sep, func = name.partition(":")
    if not sep or not module or not func:
        raise ValueError(f"solver must be 'module:function' (got {name!r})")
    return getattr(importlib.import_module(module), func)  # type: ignore[no-any-return]


def execute(spec: RunSpec) -> dict[str, Any]:
    """Run one spec and return its CSV row (a dict over :data:`COLUMNS`).

    Runs in a worker process (local pool or Dask); builds the scenario from the seed, so the
    same spec gives the same scenario everywhere.
    """
    from lrta_mav.planner.result import Limits

    solve = resolve_solver(spec.solver)
    scenario = paper_scenario(spec.seed, spec.n_targets, spec.step, lookback=spec.lookback)
    kwargs: dict[str, Any] = {"algorithm": spec.algorithm, "limits": Limits(time_s=spec.time_limit_s),
                              "engine": spec.engine}
    if spec.heuristic is not None:
        kwargs["heuristic"] = spec.heuristic
    t0 = time.perf_counter()
    result = solve(scenario, **kwargs)
    wall = time.perf_counter() - t0
    st = result.stats
    return {
        "run_id": spec.run_id,
        "scenario_id": scenario_id(spec.n_targets, spec.seed),
        "seed": spec.seed,
        "n_targets": spec.n_targets,
        "step": spec.step,
        "lookback": scenario.effective_lookback,
        "algorithm": spec.algorithm,
        "heuristic": result.heuristic,
        "engine": result.engine,
        "time_limit_s": spec.time_limit_s,
        "length": result.length,
        "steps": result.steps,
        "lower_bound": result.lower_bound,
        "converged": bool(result.converged),
        "status": result.status,
        "node_visits": st.node_visits,
        "node_visits_to_best": st.node_visits_to_best,
        "trials": st.trials,
        "nodes_created": st.nodes_created,
        "peak_nodes": st.peak_nodes,
        "initial_steps": st.initial_steps,
        "search_time_s": st.time_s,
        "time_to_best_s": st.time_to_best_s,
        "wall_time_s": wall,
        "moves": result.moves,
    }


def warm_up(algorithms: tuple[str, ...], engine: str, solver: str = DEFAULT_SOLVER,
            heuristic: str | None = None) -> None:
    """Solve one tiny scenario per algorithm so that JIT compilation is not charged to a timed run."""
    for alg in algorithms:
        for step in (0.6, 0.3):  # look-back 0 and look-back 2 trees
            execute(RunSpec(seed=0, n_targets=2, step=step, algorithm=alg, heuristic=heuristic,
                            time_limit_s=10.0, engine=engine, solver=solver))
