"""``lrta-mav validate``: the paper's Figure 10 checks, over many scenarios and step sizes."""

from __future__ import annotations

import argparse
import math
import shlex
import sys

from lrta_mav.errors import InputError

NAME = "validate"
HELP = "pin-point tree optimum vs brute-force Dubins, and the footprint's benefit (paper Fig. 10)"
DESCRIPTION = (
    "For random scenarios of the paper's protocol: the tree optimum with a pin-point footprint "
    "(a PIN_SIZE square) against the shortest Dubins path through the targets (every order, sampled "
    "pass-through headings, six words; exactly through them and through the pin footprint), and "
    "the saving of the paper's 1.2 x 0.5 footprint over the "
    "fly-over path. Prints a Markdown report; --out also writes validation.md, validation.csv, "
    "fig10_example.png (one scenario at the smallest step) and fig10_distributions.png.")


def _floats(text: str) -> list[float]:
    try:
        return [float(x) for x in text.replace(",", " ").split()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a comma-separated list of numbers (got {text!r})") from None


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenarios", type=int, default=20, metavar="N", help="scenarios per step (default 20)")
    parser.add_argument("--seed", type=int, default=1, help="base seed; scenario i uses seed+i (default 1)")
    parser.add_argument("--targets", type=int, default=3, help="targets per scenario (default 3)")
    parser.add_argument("--steps", type=_floats, default=[0.35, 0.45, 0.55, 0.65], metavar="LIST",
                        help="step sizes dpsi [rad] (default 0.35,0.45,0.55,0.65)")
    parser.add_argument("--pin-size", type=float, default=0.1, metavar="W",
                        help="side of the square pin-point footprint [R_t] (default 0.1)")
    parser.add_argument("--headings", type=int, default=36,
                        help="pass-through headings sampled per target (default 36, every 10 deg)")
    parser.add_argument("--offsets", type=int, default=3,
                        help="grid points per axis of the pin footprint for the Dubins reference (default 3)")
    parser.add_argument("--algorithm", choices=("astar", "lrta"), default="astar",
                        help="exact search for the tree optima (default astar)")
    parser.add_argument("--time-limit", type=float, default=10.0, metavar="S",
                        help="per search [s]; unproven optima are left out of the ratios and counted")
    parser.add_argument("--example-seed", type=int, default=None,
                        help="seed of the scenario drawn in fig10_example.png (default --seed)")
    parser.add_argument("-o", "--out", default=None, metavar="FOLDER",
                        help="also write validation.md, validation.csv and the Figure 10 plots here")


def run(args: argparse.Namespace) -> int:
    if args.scenarios < 1:
        raise InputError("must be at least 1", field="--scenarios", value=args.scenarios)
    if args.seed < 0:
        raise InputError("must be >= 0", field="--seed", value=args.seed)
    if not 1 <= args.targets <= 6:
        raise InputError("must be in 1..6 (the brute force tries every order)", field="--targets",
                         value=args.targets)
    for s in args.steps:
        if not (math.isfinite(s) and 0.0 < s <= math.pi / 2):
            raise InputError("step sizes must be in (0, pi/2] rad", field="--steps", value=s)
    if not (math.isfinite(args.pin_size) and 0 < args.pin_size <= 1.2):
        raise InputError("must be a size in (0, 1.2] R_t", field="--pin-size", value=args.pin_size)
    if args.offsets < 1:
        raise InputError("must be at least 1", field="--offsets", value=args.offsets)
    if args.headings < 4:
        raise InputError("must be at least 4", field="--headings", value=args.headings)
    if not (math.isfinite(args.time_limit) and args.time_limit > 0):
        raise InputError("must be a positive number of seconds", field="--time-limit", value=args.time_limit)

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
    progress = Progress(args.scenarios * len(args.steps), sys.stderr)
    rows: list[ValidationRow] = []
    for step in args.steps:
        for i in range(args.scenarios):
            rows.append(validate_scenario(scenario_seed(args.seed, i), args.targets, step,
                                          pin_size=args.pin_size, headings=args.headings,
                                          offsets=args.offsets,
                                          algorithm=args.algorithm, time_limit_s=args.time_limit))
            progress.update()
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
