"""A benchmark sweep: which runs, where they execute (process pool or Dask), and the resumable log.

Every executor is used through the :mod:`concurrent.futures` interface (``submit`` + ``wait``):
a local :class:`~concurrent.futures.ProcessPoolExecutor`, Dask's
``distributed.Client(address).get_executor()``, or (``workers=0``) this very process. Rows are
appended to ``results.csv`` as runs finish, in completion order; a run's identity is its
``run_id`` so that completion order never matters and ``resume`` skips what is done.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TextIO

from lrta_mav.bench.log import open_log, read_rows
from lrta_mav.bench.paper import (
    PAPER_SCENARIOS,
    PAPER_STEP_SERIES_TARGETS,
    PAPER_STEPS,
    PAPER_TARGET_SERIES_STEP,
    PAPER_TARGETS,
    PAPER_TIME_LIMIT_S,
)
from lrta_mav.bench.progress import Progress
from lrta_mav.bench.runs import DEFAULT_SOLVER, RunSpec, execute, warm_up
from lrta_mav.bench.scenarios import scenario_seed
from lrta_mav.docload import read_json
from lrta_mav.errors import InputError, LrtaMavError
from lrta_mav.fsutil import write_atomic

RESULTS_CSV = "results.csv"
SWEEP_JSON = "sweep.json"
#: Settings that change a run's result: a resumed sweep must keep them.
_RESULT_KEYS = ("time_limit_s", "heuristic", "engine", "lookback", "solver")
#: How many times a broken local pool (a killed worker process) is rebuilt before giving up.
_POOL_RESTARTS = 3


def paper_settings(targets: list[int] | None = None, steps: list[float] | None = None
                   ) -> tuple[tuple[int, float], ...]:
    """The ``(n_targets, step)`` settings of a sweep.

    With neither list given: the paper's two series (3 targets at 0.20..0.65 rad by 0.05, then 1 to
    8 targets at 0.25 rad; the shared setting once). With one or both given: their cross product,
    the missing list taken as the paper's fixed value of the other series (3 targets, or 0.25 rad).
    """
    if targets is None and steps is None:
        out = [(PAPER_STEP_SERIES_TARGETS, s) for s in PAPER_STEPS]
        out += [(n, PAPER_TARGET_SERIES_STEP) for n in PAPER_TARGETS]
    else:
        ts = targets if targets is not None else [PAPER_STEP_SERIES_TARGETS]
        ss = steps if steps is not None else [PAPER_TARGET_SERIES_STEP]
        out = [(n, s) for n in ts for s in ss]
    seen: set[tuple[int, float]] = set()
    unique = []
    for n, s in out:
        key = (n, round(s, 9))
        if key not in seen:
            seen.add(key)
            unique.append((n, s))
    return tuple(unique)


@dataclass(frozen=True)
class SweepConfig:
    """What a sweep runs.

    Attributes
    ----------
    scenarios : int
        Scenarios per setting; scenario ``i`` has seed ``seed + i``.
    seed : int
        Base seed.
    settings : tuple of (int, float)
        ``(n_targets, step)`` pairs, see :func:`paper_settings`.
    algorithms : tuple of str
        Algorithms run on every scenario.
    time_limit_s : float or None
        Per-run wall-clock limit [s].
    heuristic : str or None
        Initial heuristic (None: the planner's default).
    lookback : int or None
        Look-back (None: default of each step).
    engine : str
        ``compiled`` or ``python``.
    solver : str
        ``module:function`` of the solver (the project's planner unless a test swaps it).
    """

    scenarios: int = PAPER_SCENARIOS
    seed: int = 1
    settings: tuple[tuple[int, float], ...] = field(default_factory=paper_settings)
    algorithms: tuple[str, ...] = ("lrta", "nilrta")
    time_limit_s: float | None = PAPER_TIME_LIMIT_S
    heuristic: str | None = None
    lookback: int | None = None
    engine: str = "compiled"
    solver: str = DEFAULT_SOLVER

    def specs(self) -> list[RunSpec]:
        """Every run, scenario index outermost: an interrupted sweep leaves every setting equally far."""
        return [RunSpec(seed=scenario_seed(self.seed, i), n_targets=n, step=s, algorithm=a,
                        lookback=self.lookback, heuristic=self.heuristic, time_limit_s=self.time_limit_s,
                        engine=self.engine, solver=self.solver)
                for i in range(self.scenarios) for n, s in self.settings for a in self.algorithms]

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["settings"] = [list(x) for x in self.settings]
        d["algorithms"] = list(self.algorithms)
        return d


def setting_label(spec: RunSpec) -> str:
    """How progress names a run's setting: ``N3 dpsi0.20 lrta``."""
    return f"N{spec.n_targets} dpsi{spec.step:.2f} {spec.algorithm}"


@dataclass
class SweepOutcome:
    """What one invocation did.

    Attributes
    ----------
    total : int
        Runs in the sweep.
    skipped : int
        Runs already in the CSV (resume).
    done : int
        Runs finished and written now.
    failed : list of (str, str)
        ``(run_id, error)`` of runs that raised; not written, a resume retries them.
    results : Path
        The CSV.
    """

    total: int
    skipped: int
    done: int = 0
    failed: list[tuple[str, str]] = field(default_factory=list)
    results: Path = Path(RESULTS_CSV)


class _InProcessExecutor(cf.Executor):
    """Runs each submitted call at once in this process (``workers=0``: debugging and tests)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future[Any]:
        fut: cf.Future[Any] = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except Exception as exc:  # delivered through the future like a pool would
            fut.set_exception(exc)
        return fut


@contextmanager
def local_executor(workers: int, config: SweepConfig) -> Iterator[cf.Executor]:
    """A process pool of ``workers`` processes (0: this process), each warmed up once."""
    if workers == 0:
        warm_up(config.algorithms, config.engine, config.solver, config.heuristic)
        yield _InProcessExecutor()
        return
    ex = cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                initializer=warm_up,
                                initargs=(config.algorithms, config.engine, config.solver, config.heuristic))
    try:
        yield ex
    finally:
        _shutdown_pool(ex)


def _shutdown_pool(ex: cf.ProcessPoolExecutor) -> None:
    # A compiled search cannot be interrupted: on Ctrl-C, end the worker processes rather than
    # wait up to a whole time limit for their runs (finished runs are already on disk).
    procs = list(getattr(ex, "_processes", {}).values())
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


@contextmanager
def dask_executor(address: str, config: SweepConfig, timeout_s: float = 30.0) -> Iterator[cf.Executor]:
    """Dask's ``concurrent.futures`` executor on the cluster whose scheduler is at ``address``.

    Raises
    ------
    LrtaMavError
        ``distributed`` is not installed (``pip install 'lrta-mav[cluster]'``) or the scheduler
        cannot be reached within ``timeout_s``.
    """
    try:
        from distributed import Client
    except ImportError:
        raise LrtaMavError("scheduler=ADDRESS needs Dask: pip install 'lrta-mav[cluster]'") from None
    try:
        client = Client(address, timeout=timeout_s)
    except (OSError, TimeoutError) as exc:
        raise LrtaMavError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        client.run(warm_up, config.algorithms, config.engine, config.solver, config.heuristic)
        ex = client.get_executor()
        yield ex
        ex.shutdown(wait=False)
    finally:
        client.close()


def saved_command(out_dir: str | os.PathLike[str]) -> str | None:
    """The command line recorded in ``out_dir/sweep.json`` (None if absent or unreadable)."""
    try:
        value = read_json(Path(out_dir) / SWEEP_JSON).get("command")
    except (InputError, AttributeError):
        return None
    return value if isinstance(value, str) else None


def _check_config(out: Path, config: SweepConfig, resume: bool) -> None:
    csv_path = out / RESULTS_CSV
    has_rows = csv_path.exists() and csv_path.stat().st_size > 0
    if has_rows and not resume:
        raise InputError("results already exist; pass resume=True to continue this sweep or choose "
                         "another out_dir", source=str(csv_path))
    cfg_path = out / SWEEP_JSON
    if resume and cfg_path.exists():
        old = read_json(cfg_path)
        if not isinstance(old, dict):
            raise InputError("the sweep settings are not a JSON object", source=str(cfg_path))
        new = config.to_dict()
        for key in _RESULT_KEYS:
            if key in old and old[key] != new[key]:
                raise InputError("resume=True with a setting that changes results; use the original or a new "
                                 f"out_dir (the folder has {old[key]!r})", source=str(cfg_path), field=key,
                                 value=new[key])


def run_sweep(config: SweepConfig, out_dir: str | os.PathLike[str], *, workers: int = 0,
              scheduler: str | None = None, resume: bool = False, progress_stream: TextIO | None = None,
              tty: bool | None = None, progress_interval_s: float = 10.0, command: str | None = None
              ) -> SweepOutcome:
    """Run (or continue) a sweep, appending each finished run to ``out_dir/results.csv``.

    Parameters
    ----------
    config : SweepConfig
        What to run.
    out_dir : path-like
        Output folder (created).
    workers : int
        Local worker processes; 0 runs in this process. Ignored with ``scheduler``.
    scheduler : str, optional
        Dask scheduler address (``tcp://host:port``): run there instead.
    resume : bool
        Skip runs already in the CSV; without it an existing non-empty CSV is an error.
    progress_stream : TextIO, optional
        Where progress goes (default ``sys.stderr``).
    tty : bool, optional
        Force the bar (True) or plain lines (False); default asks the stream.
    progress_interval_s : float
        Seconds between plain progress lines [s].
    command : str, optional
        The command line, kept in ``sweep.json`` for the summary.

    Returns
    -------
    SweepOutcome

    Raises
    ------
    InputError
        Existing results without ``resume``, or ``resume`` with result-changing settings.
    LrtaMavError
        The local pool kept breaking (workers killed) or the scheduler is unreachable.
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the output folder: {exc.strerror}", source=str(out)) from None
    _check_config(out, config, resume)
    csv_path = out / RESULTS_CSV
    existing: list[dict[str, Any]] = []
    dropped = 0
    if csv_path.exists():
        existing, dropped = read_rows(csv_path)
    saved = config.to_dict()
    if command:
        saved["command"] = command
    write_atomic(out / SWEEP_JSON, json.dumps(saved, indent=2) + "\n")
    specs = config.specs()
    done_ids = {r["run_id"] for r in existing}
    todo = [s for s in specs if s.run_id not in done_ids]
    outcome = SweepOutcome(total=len(specs), skipped=len(specs) - len(todo), results=csv_path)
    stream = progress_stream if progress_stream is not None else sys.stderr
    if dropped:
        stream.write(f"dropped {dropped} incomplete line(s) from {csv_path}\n")
    groups: dict[str, int] = {}
    for spec in todo:
        groups[setting_label(spec)] = groups.get(setting_label(spec), 0) + 1
    progress = Progress(len(todo), stream, tty=tty, interval_s=progress_interval_s, groups=groups,
                        parallel=1 if scheduler is not None or workers == 0 else workers)
    with open_log(csv_path, existing, rewrite=dropped > 0) as log:
        if not todo:
            progress.finish()
            return outcome
        queue = list(reversed(todo))  # pop() from the end keeps the planned order
        restarts = 0
        while queue:
            if scheduler is not None:
                cm = dask_executor(scheduler, config)
            else:
                cm = local_executor(workers, config)
            with cm as ex:
                broken = _drain(ex, queue, max(1, workers) * 2 if scheduler is None else 256, log,
                                progress, outcome)
            if not broken:
                break
            restarts += 1
            if restarts > _POOL_RESTARTS:
                raise LrtaMavError(f"the worker pool broke {restarts} times (workers killed?); "
                                   f"{len(queue)} runs not done: rerun with resume=True")
            stream.write("a worker process died; restarting the pool (finished runs are kept)\n")
    progress.finish()
    return outcome


def _drain(ex: cf.Executor, queue: list[RunSpec], window: int, log: Any, progress: Progress,
           outcome: SweepOutcome) -> bool:
    """Submit from ``queue`` keeping ``window`` in flight; True if the pool broke (specs requeued)."""
    inflight: dict[cf.Future[Any], RunSpec] = {}
    broken = False
    try:
        while queue or inflight:
            while queue and len(inflight) < window and not broken:
                spec = queue.pop()
                try:
                    inflight[ex.submit(execute, spec)] = spec
                    progress.start(setting_label(spec))
                except BrokenProcessPool:
                    queue.append(spec)
                    broken = True
            if not inflight:
                break
            finished, _ = cf.wait(list(inflight), timeout=1.0, return_when=cf.FIRST_COMPLETED)
            progress.tick()
            for fut in finished:
                spec = inflight.pop(fut)
                try:
                    row = fut.result()
                except BrokenProcessPool:
                    queue.append(spec)
                    progress.abandon(setting_label(spec))
                    broken = True
                    continue
                except Exception as exc:  # one bad run must not stop the sweep; it is reported
                    outcome.failed.append((spec.run_id, f"{type(exc).__name__}: {exc}"))
                    progress.update(ok=False, group=setting_label(spec))
                    continue
                log.append(row)
                outcome.done += 1
                progress.update(group=setting_label(spec), duration_s=float(row["wall_time_s"]))
    except BaseException:
        for fut in inflight:
            fut.cancel()
        raise
    return broken
