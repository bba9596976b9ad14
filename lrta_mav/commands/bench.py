"""``lrta-mav bench``: the paper's Section IV experiments as a resumable, parallel sweep."""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from collections.abc import Mapping
from typing import Any

from lrta_mav.errors import InputError

NAME = "bench"
HELP = "reproduce the paper's experiments: random scenarios, LRTA*/NILRTA*/A*, CSV + summary + plots"
DESCRIPTION = (
    "Run the paper's benchmark (Section IV) or any grid of target counts and step sizes over random "
    "scenarios of the paper's protocol. Defaults reproduce the paper's two series: 3 targets at "
    "dpsi 0.20..0.65 by 0.05, then 1..8 targets at 0.25, 2000 scenarios each, LRTA* and NILRTA*, "
    "60 s per run. Rows are appended to OUT/results.csv as runs finish; --resume continues an "
    "interrupted sweep. OUT/summary.md and the PNG plots (Figures 11-13) are written at the end.")

ALGORITHMS = ("lrta", "nilrta", "astar")


def _list(kind: type, what: str):  # type: ignore[no-untyped-def]
    def parse(text: str) -> list:  # type: ignore[type-arg]
        try:
            return [kind(x) for x in text.replace(",", " ").split()]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{what} must be a comma-separated list (got {text!r})") from None
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenarios", type=int, default=2000, metavar="N",
                        help="scenarios per setting (default 2000, the paper's)")
    parser.add_argument("--seed", type=int, default=1, help="base seed; scenario i uses seed+i (default 1)")
    parser.add_argument("--targets", type=_list(int, "--targets"), default=None, metavar="LIST",
                        help="target counts, e.g. 1,2,3 (default: the paper's two series)")
    parser.add_argument("--steps", type=_list(float, "--steps"), default=None, metavar="LIST",
                        help="step sizes dpsi [rad], e.g. 0.2,0.3 (default: the paper's two series)")
    parser.add_argument("--algorithms", type=_list(str, "--algorithms"), default=["lrta", "nilrta"],
                        metavar="LIST", help="any of lrta,nilrta,astar (default lrta,nilrta)")
    parser.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                        help="wall-clock limit per run [s] (default 60, the paper's); 0 = none")
    parser.add_argument("--heuristic", default=None,
                        help="initial heuristic (default: the planner's admissible default; 'paper' is the "
                             "paper's own, for reproducing its node counts)")
    parser.add_argument("--lookback", type=int, default=None,
                        help="look-back n (default: 2 below 0.5 rad, 0 from 0.5 rad, as the paper)")
    parser.add_argument("--engine", choices=("compiled", "python"), default="compiled")
    parser.add_argument("--workers", type=int, default=None,
                        help="local worker processes (default: all cores; 0 = in this process)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run on this Dask scheduler instead of local processes "
                             "(needs lrta-mav[cluster])")
    parser.add_argument("-o", "--out", default="bench-out", metavar="FOLDER",
                        help="output folder (default bench-out)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the sweep in --out, skipping finished runs")
    parser.add_argument("--report-only", action="store_true",
                        help="only (re)write summary.md and the plots from --out/results.csv")
    parser.add_argument("--complete-only", action="store_true",
                        help="with --report-only: report only scenarios finished for every setting and "
                             "algorithm (after an interrupted sweep)")
    parser.add_argument("--progress-interval", type=float, default=10.0, metavar="S",
                        help="seconds between progress lines when not on a terminal (default 10)")


def _validate(args: argparse.Namespace) -> None:
    if args.scenarios < 1:
        raise InputError("must be at least 1", field="--scenarios", value=args.scenarios)
    if args.seed < 0:
        raise InputError("must be >= 0", field="--seed", value=args.seed)
    for n in args.targets or []:
        if not 1 <= n <= 16:
            raise InputError("target counts must be in 1..16", field="--targets", value=n)
    for s in args.steps or []:
        if not (math.isfinite(s) and 0.0 < s <= math.pi / 2):
            raise InputError("step sizes must be in (0, pi/2] rad", field="--steps", value=s)
    for a in args.algorithms:
        if a not in ALGORITHMS:
            raise InputError(f"unknown algorithm; choose from {', '.join(ALGORITHMS)}", field="--algorithms",
                             value=a)
    if not args.algorithms:
        raise InputError("give at least one algorithm", field="--algorithms", value="")
    if not (math.isfinite(args.time_limit) and args.time_limit >= 0):
        raise InputError("must be a non-negative number of seconds", field="--time-limit",
                         value=args.time_limit)
    if args.workers is not None and args.workers < 0:
        raise InputError("must be >= 0", field="--workers", value=args.workers)
    if args.lookback is not None and args.lookback < 0:
        raise InputError("must be >= 0", field="--lookback", value=args.lookback)
    if args.scheduler is not None and not args.scheduler.strip():
        raise InputError("give a scheduler address such as tcp://10.0.0.5:8786", field="--scheduler",
                         value=args.scheduler)
    if args.heuristic is not None:
        from lrta_mav.planner.heuristics import HEURISTICS

        if args.heuristic not in HEURISTICS:
            raise InputError(f"unknown heuristic; choose from {', '.join(HEURISTICS)}", field="--heuristic",
                             value=args.heuristic)
        if "astar" in args.algorithms:
            from lrta_mav.planner.heuristics import ADMISSIBLE

            if args.heuristic not in ADMISSIBLE:
                raise InputError("astar needs an admissible heuristic", field="--heuristic",
                                 value=args.heuristic)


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


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from lrta_mav.bench.log import read_rows
    from lrta_mav.bench.report import write_report
    from lrta_mav.bench.sweep import RESULTS_CSV, SweepConfig, paper_settings, run_sweep, saved_command

    command = _command(args)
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
    config = SweepConfig(
        scenarios=args.scenarios, seed=args.seed, settings=paper_settings(args.targets, args.steps),
        algorithms=tuple(args.algorithms), time_limit_s=args.time_limit or None, heuristic=args.heuristic,
        lookback=args.lookback, engine=args.engine)
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)
    outcome = run_sweep(config, out, workers=workers, scheduler=args.scheduler, resume=args.resume,
                        progress_interval_s=args.progress_interval, command=command)
    for run_id, err in outcome.failed:
        print(f"lrta-mav: run {run_id} failed: {err}", file=sys.stderr)
    rows, _ = read_rows(out / RESULTS_CSV)
    written = write_report(rows, out, command=command)
    print(f"{outcome.done} runs done, {outcome.skipped} already done, {len(outcome.failed)} failed; "
          f"results in {outcome.results}")
    for p in written:
        print(p)
    return 1 if outcome.failed else 0
