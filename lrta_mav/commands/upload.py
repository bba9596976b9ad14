"""``lrta-mav upload FILE --connect URL``: upload a mission safely (backup, verify, restore)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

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

NAME = "upload"
HELP = "upload a .waypoints, .plan or mission .yaml to an autopilot, verified by read-back"
DESCRIPTION = (
    "Upload a mission to an ArduPilot, PX4 or other MAVLink autopilot. The file's format is read from its "
    "content (QGC WPL 110, QGroundControl .plan, or a mission YAML, which is planned first). Before "
    "anything is sent every item is encoded and range-checked, and for a mission YAML the vehicle's guidance "
    "parameters are read and compared with those the plan assumed. The mission already on the vehicle is "
    "downloaded and saved (per-user data folder unless --backup), the new one is uploaded, read back and "
    "compared in the vehicle's stored form. If anything fails, or on Ctrl-C, the open transfer is cancelled "
    "and the previous mission restored and verified; if that fails too the command says loudly that the "
    "vehicle holds a mixed mission (exit 7).")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="mission: QGC WPL 110 (.waypoints), QGroundControl .plan, or a mission YAML "
                                     "(planned first); the format is read from the content")
    add_link_arguments(parser)
    parser.add_argument("--no-verify", action="store_true",
                        help="do not download the mission back to compare it (it is still read back when the "
                             "vehicle's final MISSION_ACK is lost)")
    parser.add_argument("--backup", metavar="FILE",
                        help="where to save the vehicle's previous mission (.waypoints, or .plan by suffix; default: "
                             "a new file in the per-user data folder, printed)")
    parser.add_argument("--no-home-item", action="store_true",
                        help=".waypoints only: row 0 is a mission item even if it looks like a home row")
    parser.add_argument("--no-param-check", action="store_true",
                        help="do not compare the vehicle's guidance parameters with those the mission YAML assumed")
    parser.add_argument("--set-params", action="store_true",
                        help="write the guidance parameters the mission YAML assumed to the vehicle (PARAM_SET, "
                             "read back and verified) before uploading")
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout (failures too)")


def default_backup_path(system: int, suffix: str = ".waypoints") -> Path:
    """A new backup file in the per-user data folder (``platformdirs.user_data_path``)."""
    import platformdirs

    folder = platformdirs.user_data_path("lrta-mav", appauthor=False) / "backups"
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path = folder / f"mission-backup-{stamp}-sys{system}{suffix}"
    n = 1
    while path.exists():
        n += 1
        path = folder / f"mission-backup-{stamp}-sys{system}-{n}{suffix}"
    return path


def backup_saver(explicit: str | None) -> Any:
    """The ``save_backup`` callback: writes the backup through the format writers."""
    from lrta_mav.errors import InputError
    from lrta_mav.formats.writer import write_mission_file

    def save(backup: Any) -> str:
        path = Path(explicit) if explicit else default_backup_path(backup.target_system)
        try:
            write_mission_file(path, backup.mission, profile=backup.profile)
        except (OSError, InputError) as exc:  # write_atomic reports an OSError as InputError
            why = exc.message if isinstance(exc, InputError) else exc.strerror
            raise InputError(f"cannot write the backup file ({why}); nothing was uploaded",
                             source=str(path)) from None
        return str(path)

    return save


def _param_checker(args: argparse.Namespace, loaded: Any, pp: ProgressPrinter) -> Any:
    if args.no_param_check:
        return None
    planned = loaded.planned
    if planned is None:
        if args.set_params:
            from lrta_mav.errors import InputError

            raise InputError("--set-params needs a mission YAML (a .waypoints/.plan does not say which guidance "
                             "parameters it was planned for)", field="--set-params", value=args.file)
        pp.log(f"params: {args.file} does not say which guidance parameters it was planned for: parameter check "
               "skipped (upload the mission YAML to check them)")
        return None
    from lrta_mav.items import MAV_CMD_NAV_WAYPOINT
    from lrta_mav.mission.turnradius import mission_guidance
    from lrta_mav.uplink.params import PlannedGuidance, guidance_checker

    m = planned.mission
    rtl_circle = m.mission.end == "rtl" and (m.guidance.rtl_radius_m is not None
                                             or bool(planned.end is not None and planned.end.waypoints))
    pg = PlannedGuidance(planned.guidance or mission_guidance(m), planned.turn.radius_m, m.vehicle.wind_m_s,
                         sum(1 for it in planned.items if it.command == MAV_CMD_NAV_WAYPOINT and it.seq > 0
                             and it.param2 == 0 and not (planned.items and it is planned.items[0])),
                         rtl_circle=rtl_circle)
    return guidance_checker(pg, write=args.set_params)


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import LrtaMavError

    try:
        return _run(args)
    except LrtaMavError as exc:
        _explain(exc)
        if args.json:
            print_json(error_json(exc, command=NAME))
        raise


def _explain(exc: Exception) -> None:
    """Add the command-line options that fix an error to its message (the library names none)."""
    from lrta_mav.uplink.errors import ParameterError
    from lrta_mav.uplink.link import TargetChoiceError

    if isinstance(exc, TargetChoiceError) and "--target-system" not in exc.message:
        exc.message += " (--target-system N, and --target-component N if it has several)"
    if isinstance(exc, ParameterError) and exc.step == "params: check":
        exc.message += " (write the planned values with --set-params, or skip the check with --no-param-check)"


def _run(args: argparse.Namespace) -> int:
    from lrta_mav.mission.files import load_any_mission
    from lrta_mav.uplink import CancelToken, upload_mission
    from lrta_mav.uplink.urls import parse_url

    check_link_args(args)
    link = parse_url(args.connect, baud=args.baud)
    loaded = load_any_mission(args.file, home_row=False if args.no_home_item else None)
    from lrta_mav.wire import encode_items

    mf = loaded.mission
    # every value fits MAVLink, checked before any link; numbered as the file numbers its rows
    encode_items(mf.rows() if (mf.kind == "waypoints" and mf.home_row is not None) else mf.items, source=args.file)
    pp = ProgressPrinter(quiet=args.quiet)  # with --json: the result on stdout, events still on stderr
    for note in loaded.mission.notes:
        pp.log(f"{args.file}: {note}")
    token = CancelToken()
    with cancel_on_signals(token, pp):
        rep = upload_mission(link, loaded.mission, verify=not args.no_verify, save_backup=backup_saver(args.backup),
                             timing=timing_from_args(args), progress=pp, log=pp.log, cancel=token,
                             check_params=_param_checker(args, loaded, pp), **target_from_args(args))
    if args.json:
        print_json({
            "ok": True, "command": NAME, "code": 0, "vehicle": rep.vehicle, "autopilot": rep.autopilot,
            "profile": rep.profile, "target_system": rep.target_system, "target_component": rep.target_component,
            "items": len(rep.items), "verified": rep.verified, "normalised": rep.normalised,
            "backup": rep.backup_path, "backup_items": len(rep.backup), "retries": rep.retries,
            "repeats": rep.repeats, "attempts": rep.attempts, "tolerated_acks": rep.tolerated_acks,
            "rtt_ms": None if rep.rtt_s is None else round(rep.rtt_s * 1000.0, 2),
            "duration_s": round(rep.duration_s, 3), "history": rep.history})
        return 0
    state = "verified by read-back" if rep.verified else "NOT verified (--no-verify)"
    print(f"uploaded {len(rep.items)} items to {rep.autopilot} (system {rep.target_system}, "
          f"component {rep.target_component}) in {rep.duration_s:.1f} s, {state}")
    if rep.normalised:
        print(f"  stored by the vehicle in its own form: {len(rep.normalised)} normalisations "
              f"({'; '.join(rep.normalised[:4])}{'; ...' if len(rep.normalised) > 4 else ''})")
    if rep.retries or rep.repeats or rep.tolerated_acks or rep.attempts > 1:
        print(f"  link: {rep.retries} retries, {rep.repeats} repeated requests, "
              f"{len(rep.tolerated_acks)} tolerated INVALID_SEQUENCE acks, {rep.attempts} upload attempt(s)")
    print(f"  previous mission ({len(rep.backup)} items) saved to {rep.backup_path}")
    return 0
