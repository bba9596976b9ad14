"""``lrta-mav download --connect URL -o FILE``: save the vehicle's mission."""

from __future__ import annotations

import argparse
from pathlib import Path

from lrta_mav.commands.common import add_output_argument, check_output
from lrta_mav.uplink.cliutil import ProgressPrinter, add_link_arguments, timing_from_args

NAME = "download"
HELP = "download the autopilot's mission to a .waypoints (or .plan) file"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_link_arguments(parser)
    add_output_argument(parser, required=True, metavar="FILE",
                        help="output file: .waypoints (QGC WPL 110) or .plan")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import InputError
    from lrta_mav.uplink import open_session
    from lrta_mav.uplink.transfer import download_items

    suffix = Path(args.output).suffix.lower()
    if suffix not in (".waypoints", ".txt", ".plan"):
        raise InputError("output must be .waypoints or .plan", source=args.output, value=suffix)
    check_output(args.output, option="--out")
    pp = ProgressPrinter(quiet=args.quiet)
    with open_session(args.connect, baud=args.baud, timing=timing_from_args(args),
                      log=pp.log) as s:
        items = download_items(s, progress=pp)
        name, ardupilot = s.autopilot_name, s.is_ardupilot
    if suffix == ".plan":
        from lrta_mav.formats.plan import write_plan

        if ardupilot:
            write_plan(args.output, items, autopilot="ardupilot")
        else:
            first = next((it for it in items if it.lat_deg or it.lon_deg), None)
            home = (first.lat_deg, first.lon_deg, 0.0) if first else (0.0, 0.0, 0.0)
            write_plan(args.output, items, autopilot="px4", home=home)
    else:
        from lrta_mav.formats.wpl import write_wpl

        write_wpl(args.output, items)
    print(f"downloaded {len(items)} items from {name} to {args.output}")
    return 0
