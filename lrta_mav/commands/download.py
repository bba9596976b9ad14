"""``lrta-mav download --connect URL -o FILE``: save the vehicle's mission."""

from __future__ import annotations

import argparse

from lrta_mav.commands.common import add_output_argument, check_output
from lrta_mav.commands.linkopts import (
    ProgressPrinter,
    add_link_arguments,
    cancel_on_signals,
    check_link_args,
    error_json,
    print_json,
    target_from_args,
    timing_from_args,
)

NAME = "download"
HELP = "download the autopilot's mission to a .waypoints (or .plan) file"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_link_arguments(parser, exit_codes=(0, 2, 4, 5, 130))
    add_output_argument(parser, required=True, metavar="FILE",
                        help="output file: FILE.plan (QGroundControl) or any other name for QGC WPL 110 "
                             "(.waypoints); the home is kept apart from the mission items in both")
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout (failures too)")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import LrtaMavError

    try:
        return _run(args)
    except LrtaMavError as exc:
        if args.json:
            print_json(error_json(exc, command=NAME))
        raise


def _run(args: argparse.Namespace) -> int:
    from lrta_mav.formats.writer import write_mission_file
    from lrta_mav.uplink import CancelToken, download_mission
    from lrta_mav.uplink.urls import parse_url

    check_link_args(args)
    link = parse_url(args.connect, baud=args.baud)
    check_output(args.output, option="--out")
    pp = ProgressPrinter(quiet=args.quiet)  # with --json: the result on stdout, events still on stderr
    token = CancelToken()
    with cancel_on_signals(token):
        d = download_mission(link, timing=timing_from_args(args), progress=pp, log=pp.log, cancel=token,
                             **target_from_args(args))
    fmt = write_mission_file(args.output, d.mission, profile=d.profile)
    if args.json:
        print_json({"ok": True, "command": NAME, "code": 0, "autopilot": d.autopilot, "profile": d.profile.name,
                    "items": len(d.mission.items), "format": fmt, "out": args.output, "home": d.mission.home})
        return 0
    print(f"downloaded {len(d.mission.items)} mission items (+ home) from {d.autopilot} to {args.output} ({fmt})")
    return 0
