"""``lrta-mav validate``: the paper's Figure 10 checks, over many scenarios and step sizes."""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time

NAME = "validate"
HELP = "pin-point tree optimum vs brute-force Dubins, and the footprint's benefit (paper Fig. 10)"
DESCRIPTION = (
    "For random scenarios of the paper's protocol: the tree optimum with a pin-point footprint "
    "(a PIN_SIZE square) against the shortest Dubins path through the targets (every order, sampled "
    "pass-through headings, six words; exactly through them and through the pin footprint), and "
    "the saving of the paper's 1.2 x 0.5 footprint over the "
    "fly-over path. Prints a Markdown report; --out also writes validation.md, validation.csv, "
    "fig10_example.png (one scenario at the smallest step) and fig10_distributions.png.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenarios", default="20", metavar="N", help="scenarios per step (default 20)")
    parser.add_argument("--seed", default="1", metavar="N", help="base seed; scenario i uses seed+i (default 1)")
    parser.add_argument("--targets", default="3", metavar="N", help="targets per scenario, 1..6 (default 3)")
    parser.add_argument("--steps", default="0.35,0.45,0.55,0.65", metavar="LIST",
                        help="step sizes dpsi [rad] (default 0.35,0.45,0.55,0.65)")
    parser.add_argument("--pin-size", default="0.1", metavar="W",
                        help="side of the square pin-point footprint [R_t] (default 0.1)")
    parser.add_argument("--headings", default="36", metavar="N",
                        help="pass-through headings sampled per target (default 36, every 10 deg)")
    parser.add_argument("--offsets", default="3", metavar="N",
                        help="grid points per axis of the pin footprint for the Dubins reference (default 3)")
    parser.add_argument("--algorithm", default="astar", metavar="{astar,lrta}",
                        help="exact search for the tree optima (default astar)")
    parser.add_argument("--time-limit", default="10", metavar="S",
                        help="per search [s]; unproven optima are left out of the ratios and counted")
    parser.add_argument("--example-seed", default=None, metavar="N",
                        help="seed of the scenario drawn in fig10_example.png (default --seed)")
    parser.add_argument("--out", "-o", default=None, metavar="FOLDER",
                        help="also write validation.md, validation.csv and the Figure 10 plots here")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.commands.optvalues import choice, count, number, numbers
    from lrta_mav.errors import InputError
    from lrta_mav.fsutil import check_output_path

    args.scenarios = count(args.scenarios, "--scenarios", 1, 10**6)
    args.seed = count(args.seed, "--seed", 0, 2**62)
    args.targets = count(args.targets, "--targets", 1, 6)  # the brute force tries every order
    args.steps = numbers(args.steps, "--steps", 0.01, math.pi / 2, unit="rad")
    args.pin_size = number(args.pin_size, "--pin-size", 0.0, 1.2, low_open=True, unit="R_t")
    args.offsets = count(args.offsets, "--offsets", 1, 100)
    args.headings = count(args.headings, "--headings", 4, 3600)
    args.algorithm = choice(args.algorithm, "--algorithm", ("astar", "lrta"))
    args.time_limit = number(args.time_limit, "--time-limit", 0.0, 1e6, low_open=True, unit="s")
    args.example_seed = count(args.example_seed, "--example-seed", 0, 2**62)
    if args.out is not None:
        check_output_path(args.out, folder=True, field="--out")

    import csv
    import io
    from pathlib import Path

    from lrta_mav.bench.progress import Progress
    from lrta_mav.bench.scenarios import scenario_seed
    from lrta_mav.bench.validation import ValidationRow, markdown, validate_scenario
    from lrta_mav.fsutil import write_atomic

    if args.out:
        out_dir = Path(args.out)
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot create the output folder: {exc.strerror}", source=str(out_dir)) from None
    progress = Progress(args.scenarios * len(args.steps), sys.stderr,
                        groups={f"dpsi {s:g}": args.scenarios for s in args.steps})
    rows: list[ValidationRow] = []
    for step in args.steps:
        for i in range(args.scenarios):
            progress.start(f"dpsi {step:g}")
            t_run = time.monotonic()
            rows.append(validate_scenario(scenario_seed(args.seed, i), args.targets, step,
                                          pin_size=args.pin_size, headings=args.headings,
                                          offsets=args.offsets,
                                          algorithm=args.algorithm, time_limit_s=args.time_limit))
            progress.update(group=f"dpsi {step:g}", duration_s=time.monotonic() - t_run)
    progress.finish()
    command = " ".join(shlex.quote(p) for p in [
        "lrta-mav", "validate", "--scenarios", str(args.scenarios), "--seed", str(args.seed), "--targets",
        str(args.targets), "--steps", ",".join(f"{s:g}" for s in args.steps), "--pin-size", f"{args.pin_size:g}",
        "--headings", str(args.headings), "--offsets", str(args.offsets), "--algorithm", args.algorithm,
        "--time-limit", f"{args.time_limit:g}"])
    report = markdown(rows, pin_size=args.pin_size, headings=args.headings, offsets=args.offsets,
                      command=command)
    print(report)
    if args.out:
        out = Path(args.out)
        write_atomic(out / "validation.md", report)
        buf = io.StringIO()
        fields = list(rows[0].as_dict())
        w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else repr(v) if isinstance(v, float) else v)
                        for k, v in r.as_dict().items()})
        write_atomic(out / "validation.csv", buf.getvalue())
        from lrta_mav.bench.validation import write_plots

        example = args.seed if args.example_seed is None else args.example_seed
        for p in write_plots(rows, out, example_seed=example, example_step=min(args.steps),
                             n_targets=args.targets, pin_size=args.pin_size, headings=args.headings,
                             time_limit_s=args.time_limit):
            print(p, file=sys.stderr)
    return 0
