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
    "partial results with warnings.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tlog", help="telemetry log (.tlog)")
    parser.add_argument("--plan", required=True, help="mission .yaml, plan summary .json or .waypoints")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="write a PNG of the flown track over the plan")


def run(args: argparse.Namespace) -> int:
    import json
    import sys

    from lrta_mav.replay.analysis import replay
    from lrta_mav.replay.plan import load_plan
    from lrta_mav.replay.report import format_report, write_plot
    from lrta_mav.replay.telemetry import read_tlog

    plan = load_plan(args.plan)
    track = read_tlog(args.tlog)
    rep = replay(track, plan)
    if args.plot:
        write_plot(args.plot, rep, track, plan)
    if args.json:
        print(json.dumps(rep.to_dict(), indent=2))
        for w in rep.warnings:
            print(f"lrta-mav: warning: {w}", file=sys.stderr)
    else:
        print(format_report(rep))
    return 0
