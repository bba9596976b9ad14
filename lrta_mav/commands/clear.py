"""``lrta-mav clear --connect URL``: clear the vehicle's mission."""

from __future__ import annotations

import argparse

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

NAME = "clear"
HELP = "clear the autopilot's mission (MISSION_CLEAR_ALL)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_link_arguments(parser, exit_codes=(0, 2, 4, 5, 130))
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout (failures too)")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import LrtaMavError
    from lrta_mav.uplink import CancelToken, clear_mission
    from lrta_mav.uplink.urls import parse_url

    try:
        check_link_args(args)
        link = parse_url(args.connect, baud=args.baud)
        pp = ProgressPrinter(quiet=args.quiet)  # with --json: the result on stdout, events still on stderr
        token = CancelToken()
        with cancel_on_signals(token):
            name = clear_mission(link, timing=timing_from_args(args), log=pp.log, cancel=token,
                                 **target_from_args(args))
    except LrtaMavError as exc:
        if args.json:
            print_json(error_json(exc, command=NAME))
        raise
    if args.json:
        print_json({"ok": True, "command": NAME, "code": 0, "autopilot": name})
    else:
        print(f"cleared the mission on {name}")
    return 0
