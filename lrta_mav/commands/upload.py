"""``lrta-mav upload FILE --connect URL``: upload a mission safely (backup, verify, restore)."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from lrta_mav.uplink.cliutil import ProgressPrinter, add_link_arguments, timing_from_args

NAME = "upload"
HELP = "upload a .waypoints, .plan or mission .yaml to an autopilot, verified by read-back"
DESCRIPTION = (
    "Upload a mission to an ArduPilot or PX4 autopilot over MAVLink. The mission already on the "
    "vehicle is downloaded first and kept in a backup file; the new one is uploaded "
    "(MISSION_ITEM_INT, retries per the MAVLink spec), downloaded back and compared item by item. "
    "If anything fails, the backup is uploaded again; if that fails too the command says loudly "
    "that the vehicle holds a mixed mission (exit 7). A mission .yaml is planned first.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="mission: .waypoints (QGC WPL 110), .plan (QGroundControl) or "
                                     ".yaml (planned first)")
    add_link_arguments(parser)
    parser.add_argument("--no-verify", action="store_true",
                        help="do not download the mission back to compare it")
    parser.add_argument("--backup", metavar="FILE",
                        help="where to save the vehicle's previous mission (.waypoints; default "
                             "mission-backup-YYYYmmdd-HHMMSS.waypoints in the current folder)")
    parser.add_argument("--no-home-item", action="store_true",
                        help=".waypoints only: item 0 is a real item, not the home placeholder")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def load_items(path: str, *, no_home_item: bool = False) -> tuple[tuple[Any, ...], bool]:
    """Items of a mission file and whether item 0 is a home placeholder.

    Raises
    ------
    InputError
        Unknown suffix or a bad file.
    """
    from lrta_mav.errors import InputError

    suffix = Path(path).suffix.lower()
    if suffix == ".waypoints" or suffix == ".txt":
        from lrta_mav.formats.wpl import read_wpl

        return read_wpl(path), not no_home_item
    if suffix == ".plan":
        from lrta_mav.docload import read_json
        from lrta_mav.formats.plan import read_plan

        items = read_plan(path)
        try:
            firmware = read_json(path)["mission"]["firmwareType"]
        except (InputError, KeyError, TypeError):
            firmware = None
        return items, firmware == 3  # read_plan puts home at seq 0 for ArduPilot plans
    if suffix in (".yaml", ".yml"):
        from lrta_mav.mission import plan_mission_file

        planned = plan_mission_file(path)
        return planned.items, planned.mission.mission.autopilot == "ardupilot"
    raise InputError("unknown mission file type (use .waypoints, .plan or .yaml)", source=path,
                     value=suffix)


def run(args: argparse.Namespace) -> int:
    from lrta_mav.uplink import upload_mission

    items, has_home = load_items(args.file, no_home_item=args.no_home_item)
    backup = args.backup or time.strftime("mission-backup-%Y%m%d-%H%M%S.waypoints")
    pp = ProgressPrinter(quiet=args.quiet or args.json)
    rep = upload_mission(args.connect, items, verify=not args.no_verify, backup_path=backup,
                         includes_home=has_home, baud=args.baud, timing=timing_from_args(args),
                         progress=pp, log=pp.log)
    if args.json:
        print(json.dumps({
            "autopilot": rep.autopilot, "target_system": rep.target_system,
            "target_component": rep.target_component, "items": len(rep.items),
            "verified": rep.verified, "tolerated": rep.tolerated, "backup": rep.backup_path,
            "backup_items": len(rep.backup), "retries": rep.retries, "repeats": rep.repeats,
            "tolerated_acks": rep.tolerated_acks, "duration_s": round(rep.duration_s, 3)},
            indent=2))
        return 0
    state = "verified by read-back" if rep.verified else "NOT verified (--no-verify)"
    print(f"uploaded {len(rep.items)} items to {rep.autopilot} (system {rep.target_system}, "
          f"component {rep.target_component}) in {rep.duration_s:.1f} s, {state}")
    if rep.tolerated:
        print(f"  read-back normalisations accepted: {len(rep.tolerated)} "
              f"({'; '.join(rep.tolerated)})")
    if rep.retries or rep.repeats or rep.tolerated_acks:
        print(f"  link: {rep.retries} retries, {rep.repeats} repeated requests, "
              f"{len(rep.tolerated_acks)} tolerated INVALID_SEQUENCE acks")
    print(f"  previous mission ({len(rep.backup)} items) saved to {rep.backup_path}")
    return 0
