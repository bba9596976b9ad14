"""``lrta-mav replay FLIGHT.tlog --plan PLAN``: check flown telemetry against the plan."""

from __future__ import annotations

import argparse

NAME = "replay"
HELP = "check a flown .tlog against a plan: targets seen, cross-track error, waypoints, length"
DESCRIPTION = (
    "Read a telemetry log (.tlog) and check it against a plan: a mission YAML (planned here), the "
    "JSON summary `lrta-mav plan` writes, or a .waypoints file (track against the legs only). "
    "Reports for each target whether and when it was inside the sensor footprint and by what "
    "margin, the cross-track error along the planned path (RMS, 95th percentile, max), the "
    "waypoints reached or skipped and the flown against the planned length. Damaged logs give "
    "partial results with warnings. Targets and max roll are scored inside the planned window "
    "(from reaching the start waypoint to reaching the last path waypoint); sightings outside it "
    "are reported beside them. Exit code 0 when every target was seen in the window and every "
    "path waypoint reached, 8 when the mission was not achieved, 2 for bad input.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tlog", help="telemetry log (.tlog)")
    parser.add_argument("--plan", required=True, help="mission .yaml, plan summary .json or .waypoints")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="write a PNG of the flown track over the plan")
    parser.add_argument("-o", "--out", metavar="REPORT.json", help="also write the report as JSON to this file")
    parser.add_argument("--wind-speed", type=float, metavar="M_S",
                        help="the wind the plan was made for [m/s] (default: the mission file's wind)")
    parser.add_argument("--wind-from", type=float, metavar="DEG",
                        help="direction it was planned to blow from [deg] (with --wind-speed)")


def run(args: argparse.Namespace) -> int:
    import json
    import math
    import sys
    from dataclasses import replace

    from lrta_mav.errors import EXIT_MISSION_NOT_ACHIEVED, InputError
    from lrta_mav.fsutil import write_atomic
    from lrta_mav.replay.analysis import replay
    from lrta_mav.replay.plan import load_plan
    from lrta_mav.replay.report import format_report, write_plot
    from lrta_mav.telemetry.tlog import read_tlog

    if args.wind_speed is not None and not (math.isfinite(args.wind_speed) and args.wind_speed >= 0):
        raise InputError("must be >= 0", field="--wind-speed", value=args.wind_speed)
    if args.wind_from is not None and not math.isfinite(args.wind_from):
        raise InputError("must be a finite angle", field="--wind-from", value=args.wind_from)
    plan = load_plan(args.plan)
    track = read_tlog(args.tlog)
    rep = replay(track, plan)
    planned_wind = plan.wind
    if args.wind_speed is not None:
        planned_wind = (args.wind_speed, (args.wind_from or 0.0) % 360.0)
    rep = replace(rep, planned_wind=planned_wind)
    text = json.dumps(rep.to_dict(), indent=2)
    for opt, path in (("--plot", args.plot), ("--out", args.out)):
        if not path:
            continue
        try:
            if opt == "--plot":
                write_plot(path, rep, track, plan)
            else:
                write_atomic(path, text + "\n")
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror or exc}", field=opt, value=path) from None
    if args.json:
        print(text)
        for w in rep.warnings:
            print(f"lrta-mav: warning: {w}", file=sys.stderr)
    else:
        print(format_report(rep))
    return 0 if rep.achieved else EXIT_MISSION_NOT_ACHIEVED
