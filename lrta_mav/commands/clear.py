"""``lrta-mav clear --connect URL``: clear the vehicle's mission."""

from __future__ import annotations

import argparse

from lrta_mav.uplink.cliutil import ProgressPrinter, add_link_arguments, timing_from_args

NAME = "clear"
HELP = "clear the autopilot's mission (MISSION_CLEAR_ALL)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_link_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from lrta_mav.uplink import clear_mission

    pp = ProgressPrinter(quiet=args.quiet)
    name = clear_mission(args.connect, baud=args.baud, timing=timing_from_args(args),
                         log=pp.log)
    print(f"cleared the mission on {name}")
    return 0
