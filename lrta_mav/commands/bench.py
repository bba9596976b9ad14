"""``lrta-mav bench``: the paper's Section IV experiments as a resumable, parallel sweep."""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from collections.abc import Mapping
from typing import Any

from lrta_mav.errors import InputError, LrtaMavError

NAME = "bench"
HELP = "reproduce the paper's experiments: random scenarios, LRTA*/NILRTA*/A*, CSV + summary + plots"
DESCRIPTION = (
    "Run the paper's benchmark (Section IV) or any grid of target counts and step sizes over random "
    "scenarios of the paper's protocol. Defaults reproduce the paper's two series: 3 targets at "
    "dpsi 0.20..0.65 by 0.05, then 1..8 targets at 0.25, 2000 scenarios each, LRTA* and NILRTA*, "
    "60 s per run. Rows are appended to OUT/results.csv as runs finish; --resume continues an "
    "interrupted sweep. OUT/summary.md and the PNG plots (Figures 11-13) are written at the end.")

ALGORITHMS = ("lrta", "nilrta", "astar")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenarios", default="2000", metavar="N",
                        help="scenarios per setting (default 2000, the paper's)")
    parser.add_argument("--seed", default="1", metavar="N", help="base seed; scenario i uses seed+i (default 1)")
    parser.add_argument("--targets", default=None, metavar="LIST",
                        help="target counts, e.g. 1,2,3 (default: the paper's two series)")
    parser.add_argument("--steps", default=None, metavar="LIST",
                        help="step sizes dpsi [rad], e.g. 0.2,0.3 (default: the paper's two series)")
    parser.add_argument("--algorithms", default="lrta,nilrta",
                        metavar="LIST", help="any of lrta,nilrta,astar (default lrta,nilrta)")
    parser.add_argument("--time-limit", default="60", metavar="S",
                        help="limit per run's search [s] (default 60, the paper's); 0 = none. The one-off "
                             "preparation (kernels, tables) is done before each setting's first run and not "
                             "counted")
    parser.add_argument("--heuristic", default=None,
                        help="initial heuristic (default: the planner's admissible default; 'paper' is the "
                             "paper's own, for reproducing its node counts)")
    parser.add_argument("--lookback", default=None, metavar="N",
                        help="look-back n (default: 2 below 0.5 rad, 0 from 0.5 rad, as the paper)")
    parser.add_argument("--engine", default="compiled", metavar="{compiled,python}")
    parser.add_argument("--workers", default=None, metavar="N",
                        help="local worker processes (default: all cores; 0 = in this process)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run on this Dask scheduler instead of local processes "
                             "(needs lrta-mav[cluster])")
    parser.add_argument("--out", "-o", default="bench-out", metavar="FOLDER",
                        help="output folder (default bench-out)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the sweep in --out, skipping finished runs")
    parser.add_argument("--report-only", action="store_true",
                        help="only (re)write summary.md and the plots from --out/results.csv")
    parser.add_argument("--complete-only", action="store_true",
                        help="with --report-only: report only scenarios finished for every setting and "
                             "algorithm (after an interrupted sweep)")
    parser.add_argument("--progress-interval", default="10", metavar="S",
                        help="seconds between progress lines when not on a terminal (default 10)")


def _validate(args: argparse.Namespace) -> None:
    """Parse and check every option in place (one-line errors naming the option and value)."""
    from lrta_mav.commands.optvalues import choice, count, number, numbers
    from lrta_mav.fsutil import check_output_path

    args.scenarios = count(args.scenarios, "--scenarios", 1, 10**7)
    args.seed = count(args.seed, "--seed", 0, 2**62)
    args.targets = None if args.targets is None else [int(v) for v in numbers(args.targets, "--targets", 1, 16,
                                                                               whole=True)]
    args.steps = None if args.steps is None else numbers(args.steps, "--steps", 0.01, math.pi / 2, unit="rad")
    args.algorithms = [choice(a, "--algorithms", ALGORITHMS) for a in args.algorithms.replace(",", " ").split()]
    if not args.algorithms:
        raise InputError("give at least one algorithm", field="--algorithms", value="")
    args.time_limit = number(args.time_limit, "--time-limit", 0.0, 1e7, unit="s")
    args.workers = count(args.workers, "--workers", 0, 1024)
    args.lookback = count(args.lookback, "--lookback", 0, 100)
    args.engine = choice(args.engine, "--engine", ("compiled", "python"))
    args.progress_interval = number(args.progress_interval, "--progress-interval", 0.0, 1e6, unit="s")
    if args.scheduler is not None and not args.scheduler.strip():
        raise InputError("give a scheduler address such as tcp://10.0.0.5:8786", field="--scheduler",
                         value=args.scheduler)
    if args.heuristic is not None:
        from lrta_mav.planner.heuristics import HEURISTICS, REGISTRY

        choice(args.heuristic, "--heuristic", HEURISTICS)
        if "astar" in args.algorithms and not REGISTRY[args.heuristic].admissible:
            raise InputError("astar needs an admissible heuristic", field="--heuristic", value=args.heuristic)
    check_output_path(args.out, folder=True, field="--out")


def _command(args: argparse.Namespace) -> str:
    """The sweep as one explicit command line (every result-changing option spelled out)."""
    parts = ["lrta-mav", "bench", "--scenarios", str(args.scenarios), "--seed", str(args.seed)]
    if args.targets is not None:
        parts += ["--targets", ",".join(map(str, args.targets))]
    if args.steps is not None:
        parts += ["--steps", ",".join(f"{s:g}" for s in args.steps)]
    parts += ["--algorithms", ",".join(args.algorithms), "--time-limit", f"{args.time_limit:g}"]
    if args.heuristic is not None:
        parts += ["--heuristic", args.heuristic]
    if args.lookback is not None:
        parts += ["--lookback", str(args.lookback)]
    parts += ["--engine", args.engine]
    if args.scheduler is not None:
        parts += ["--scheduler", args.scheduler]
    elif args.workers is not None:
        parts += ["--workers", str(args.workers)]
    parts += ["--out", args.out]
    return " ".join(shlex.quote(p) for p in parts)


#: How the sweep library names its parameters in messages -> this command's options.
_OPTION_OF = {"resume=True": "--resume", "out_dir": "--out", "scheduler=ADDRESS": "--scheduler"}


def _as_options(exc: LrtaMavError) -> LrtaMavError:
    """The same error naming this command's options instead of :func:`run_sweep`'s parameters."""
    def words(text: str) -> str:
        for param, option in _OPTION_OF.items():
            text = text.replace(param, option)
        return text

    if isinstance(exc, InputError):
        return InputError(words(exc.message), source=exc.source, field=exc.field, value=exc.value)
    if type(exc) is LrtaMavError:
        return LrtaMavError(words(str(exc)))
    return exc


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from lrta_mav.bench.log import read_rows
    from lrta_mav.bench.report import write_report
    from lrta_mav.bench.sweep import RESULTS_CSV, SweepConfig, paper_settings, run_sweep, saved_command

    out = Path(args.out)
    if args.report_only:
        rows, dropped = read_rows(out / RESULTS_CSV)
        notes = [f"{dropped} incomplete line(s) skipped."] if dropped else []
        kept: list[Mapping[str, Any]]
        if args.complete_only:
            from lrta_mav.bench.report import complete_scenarios

            kept = complete_scenarios(rows)
            seeds = sorted({int(r["seed"]) for r in kept})
            notes.append(f"Only scenarios finished for every setting and algorithm: {len(seeds)} scenarios "
                         f"({len(kept)} of {len(rows)} runs in results.csv).")
        else:
            kept = list(rows)
        for p in write_report(kept, out, command=saved_command(out), notes=notes):
            print(p)
        return 0
    _validate(args)
    command = _command(args)
    config = SweepConfig(
        scenarios=args.scenarios, seed=args.seed, settings=paper_settings(args.targets, args.steps),
        algorithms=tuple(args.algorithms), time_limit_s=args.time_limit or None, heuristic=args.heuristic,
        lookback=args.lookback, engine=args.engine)
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)
    try:
        outcome = run_sweep(config, out, workers=workers, scheduler=args.scheduler, resume=args.resume,
                            progress_interval_s=args.progress_interval, command=command)
    except LrtaMavError as exc:
        raise _as_options(exc) from None
    for run_id, err in outcome.failed:
        print(f"lrta-mav: run {run_id} failed: {err}", file=sys.stderr)
    rows, _ = read_rows(out / RESULTS_CSV)
    written = write_report(rows, out, command=command)
    print(f"{outcome.done} runs done, {outcome.skipped} already done, {len(outcome.failed)} failed; "
          f"results in {outcome.results}")
    for p in written:
        print(p)
    return 1 if outcome.failed else 0
