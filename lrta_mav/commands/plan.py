"""``lrta-mav plan MISSION.yaml -o DIR``: plan a mission file and write every output."""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

from lrta_mav.commands.common import add_output_argument, check_output
from lrta_mav.fsutil import MAX_NAME_BYTES

NAME = "plan"
#: Default overall time budget of ``plan`` [s].
DEFAULT_TIME_BUDGET_S = 60.0
#: Part of ``--time-budget`` kept for building and writing the outputs after planning [s] (the
#: planning gets the budget less this): measured 1.2-1.3 s on eight_targets on an idle core, most of
#: it matplotlib's import (0.5 s) and the PNG map (0.8 s).
OUTPUTS_RESERVE_S = 1.5
HELP = "plan a mission file: search the path, make the waypoint mission, write .waypoints/.plan/maps"
DESCRIPTION = (
    "Load and validate a mission file (docs/MISSIONS.md), choose the turn radius ArduPlane really "
    "flies, search the shortest path that senses every target, turn it into plain NAV_WAYPOINT "
    "items with loiter-free turn spacing, check that the straight legs still bring every target into "
    "the footprint, and write NAME.waypoints, NAME.plan, NAME.geojson, NAME.kml, NAME.png and "
    "NAME.summary.json into the output folder, replacing the previous set as a whole.")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("mission", help="mission file (YAML, schema_version 1)")
    add_output_argument(parser, metavar="DIR",
                        help="output folder (created if needed; default: ./NAME_plan); its NAME.* files "
                             "are replaced as one set")
    parser.add_argument("--algorithm", choices=("lrta", "nilrta", "astar"),
                        help="override planner.algorithm")
    parser.add_argument("--time-limit", type=float, metavar="S", help="override planner.time_limit_s [s] "
                        "(the search alone)")
    parser.add_argument("--time-budget", type=float, metavar="S", default=DEFAULT_TIME_BUDGET_S,
                        help=f"the whole command's budget [s] (default {DEFAULT_TIME_BUDGET_S:g}): the search "
                             "stops early enough that loading, searching, waypoints, checks and outputs fit "
                             "in it; one-off compilation and table builds on a first run come on top, "
                             "and the report says how long they took)")
    parser.add_argument("--turn-radius", metavar="MODE|M",
                        help="tight (the default: the smallest radius the airframe tracks, >= 1.5 x the "
                             "bank-limited radius, waypoints placed so the flight model's track follows the "
                             "arcs), guidance (the conservative calibrated L1 rule, waypoints on the arcs) or "
                             "a radius in metres flown the tight way; overrides planner.turn_radius")
    parser.add_argument("--wind-margin", metavar="DEG[,M_S]",
                        help="the wind is known only roughly: it may blow from the file's wind.from_deg +- DEG "
                             "at its speed +- M_S (default 0); the plan is flown in the flight model across "
                             "that range (every 15 deg) and planned again where a target would be missed; "
                             "overrides wind.direction_margin_deg and wind.speed_margin_m_s")
    from lrta_mav.mission.flightmodel import CHECK_DYNAMICS, DEFAULT_CHECK_DYNAMICS

    parser.add_argument("--check-dynamics", choices=CHECK_DYNAMICS, default=DEFAULT_CHECK_DYNAMICS,
                        help=f"vehicle model the track-following waypoints are placed against and plan's own "
                             f"checks fly (margins, cross-track, roll, start heading, the wind range; default "
                             f"{DEFAULT_CHECK_DYNAMICS}): point_mass, the fast model; or sitl_plane, the port of "
                             "ArduPilot SITL's plane physics that `lrta-mav simulate` flies, about 10-35 times the "
                             "CPU per flight (where it cannot fly the airspeed: the point mass, with a "
                             "warning); on one of 15 SITL test flights its waypoints made a zig-zag SITL "
                             "left the path at (benchmarks/results/sitl_flights_port_placement.md)")
    parser.add_argument("--json", action="store_true", help="print the summary JSON instead of the report")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import InputError
    from lrta_mav.mission import plan_mission_file

    t_start = time.monotonic()
    if args.time_limit is not None and not (math.isfinite(args.time_limit) and args.time_limit > 0):
        raise InputError("must be a positive number of seconds", field="--time-limit", value=args.time_limit)
    if not (math.isfinite(args.time_budget) and 1.0 <= args.time_budget <= 86_400.0):
        raise InputError("must be a number of seconds in [1, 86400]", field="--time-budget", value=args.time_budget)
    turn_radius: str | float | None = None
    if args.turn_radius is not None:
        from lrta_mav.mission.turnradius import TURN_RADIUS_MODES

        if args.turn_radius.lower() in TURN_RADIUS_MODES:
            turn_radius = args.turn_radius.lower()
        else:
            try:
                turn_radius = float(args.turn_radius)
            except ValueError:
                turn_radius = math.nan
            if not (math.isfinite(turn_radius) and turn_radius > 0):
                raise InputError("must be guidance, tight or a positive radius in metres",
                                 field="--turn-radius", value=args.turn_radius)
    wind_margin = None if args.wind_margin is None else parse_wind_margin(args.wind_margin)
    stem = Path(args.mission).stem
    out = check_output(args.output or f"{stem}_plan", folder=True, option="--out")
    assert out is not None
    longest = f"{stem}.summary.json"
    if len(os.fsencode(longest)) > MAX_NAME_BYTES:
        raise InputError(f"the output file names would be too long ({longest[:40]}...: at most {MAX_NAME_BYTES} "
                         "bytes); rename the mission file", source=args.mission)
    try:
        pm = plan_mission_file(args.mission, algorithm=args.algorithm, time_limit_s=args.time_limit,
                               turn_radius=turn_radius,
                               deadline=t_start + args.time_budget - OUTPUTS_RESERVE_S, wind_margin=wind_margin,
                               check_dynamics=args.check_dynamics)
    except InputError as exc:
        if exc.field == "turn_radius":
            raise InputError(exc.message, field="--turn-radius", value=args.turn_radius) from None
        if wind_margin is not None and exc.source is None and (exc.field or "").startswith("wind."):
            raise InputError(f"{exc.field}: {exc.message}", field="--wind-margin", value=args.wind_margin) from None
        raise
    if pm.check_dynamics_fallback is not None:
        import sys

        print(f"lrta-mav: warning: {pm.check_dynamics_fallback}; flying the point mass instead "
              f"(--check-dynamics point_mass)", file=sys.stderr)
    files = output_files(pm, stem)
    from lrta_mav.fsutil import write_file_set

    method = write_file_set(out, files)
    if args.json:
        from lrta_mav.mission.outputs import summary_dict

        print(json.dumps(summary_dict(pm), indent=2, allow_nan=False))
        return 0
    _report(pm, out, list(files))
    res = pm.result
    elapsed = time.monotonic() - t_start
    prep = res.stats.prepare_s if res is not None else 0.0
    print(f"time: {elapsed - prep:.1f} s of the {args.time_budget:g} s budget"
          + (f" (search {res.stats.time_s:.1f} s), and {prep:.1f} s of one-off planner preparation"
             + (" (kernels and tables, cached for the next runs)" if prep >= 1.0 else "")
             if res is not None else ""))
    if method == "per-file":
        print(f"note: {out} is the current folder, a mount point or holds sub-folders: its files were "
              f"replaced one by one (each atomically), not as one set")
    return 0


def parse_wind_margin(text: str) -> tuple[float, float]:
    """``DEG`` or ``DEG,M_S`` -> ``(direction_margin_deg, speed_margin_m_s)`` (ranges checked by the planner)."""
    from lrta_mav.errors import InputError

    parts = text.split(",")
    try:
        if len(parts) > 2:
            raise ValueError(text)
        deg = float(parts[0])
        m_s = float(parts[1]) if len(parts) == 2 else 0.0
    except ValueError:
        raise InputError("must be DEG or DEG,M_S (degrees either side of the wind's direction, m/s either "
                         "side of its speed)", field="--wind-margin", value=text) from None
    return deg, m_s


def output_files(pm: object, stem: str) -> dict[str, str | bytes]:
    """Every output of ``plan`` for a planned mission, built in memory: name -> content."""
    from lrta_mav.formats.geojson import geojson_text
    from lrta_mav.formats.kml import kml_text
    from lrta_mav.formats.summary import summary_text
    from lrta_mav.formats.writer import mission_text
    from lrta_mav.mission.files import mission_of_planned
    from lrta_mav.mission.outputs import plan_geometry, summary_dict
    from lrta_mav.mission.pipeline import PlannedMission
    from lrta_mav.mission.planmap import render_map_png

    assert isinstance(pm, PlannedMission)
    m = pm.mission
    geom = plan_geometry(pm)
    return {
        # the home row / plannedHomePosition kept apart from the items for every autopilot (formats/writer.py)
        f"{stem}.waypoints": mission_text(mission_of_planned(pm), "waypoints"),
        f"{stem}.plan": mission_text(mission_of_planned(pm), "plan", cruise_speed_m_s=m.vehicle.airspeed_m_s),
        f"{stem}.geojson": geojson_text(geom),
        f"{stem}.kml": kml_text(geom),
        f"{stem}.summary.json": summary_text(summary_dict(pm)),
        f"{stem}.png": render_map_png(pm),
    }


def _report(pm: object, out: Path, names: list[str]) -> None:
    from lrta_mav.mission.flightmodel import DYNAMICS_LABELS
    from lrta_mav.mission.pipeline import PlannedMission

    assert isinstance(pm, PlannedMission)
    m = pm.mission
    t = pm.turn
    print(f"mission {m.name} ({m.source}): {len(m.targets)} targets, autopilot {m.mission.autopilot}")
    print(f"{t.reason}.")
    if not t.track_following:
        print(f"  expected flown radius round 15-deg waypoints: {t.expected_flown_radius_m:.1f} m "
              f"(r (r - R) = L1^2 / 2)")
    for s in t.suggestions:
        print(f"  tighter: {s}")
    print(f"footprint {m.sensor.length_m:.1f} x {m.sensor.width_m:.1f} m; planner used it shrunk by "
          f"{pm.planning_margin_m:.1f} m a side")
    res = pm.result
    if res is not None:
        print(f"planner {res.algorithm}: {res.status}, {res.steps} steps of {pm.step_length_m:.1f} m, "
              f"{res.stats.node_visits} node visits, {res.stats.time_s:.2f} s"
              f"{', optimal (proven)' if res.converged else ''}")
    print(f"path {pm.length_m:.0f} m, {pm.flight_time_s:.0f} s at {m.vehicle.airspeed_m_s:g} m/s; "
          f"order {' -> '.join(m.targets[i].name for i in pm.order)}")
    print(f"waypoints: {pm.spacing.reason}; {len(pm.waypoints)} NAV_WAYPOINTs, {len(pm.items)} items")
    model = DYNAMICS_LABELS[pm.check_dynamics]
    if t.track_following:
        print(f"flight model of the placement and checks: {model} ({pm.check_dynamics})"
              + (" in place of sitl_plane, which cannot fly this mission" if pm.check_dynamics_fallback else ""))
    for i, tg in enumerate(m.targets):
        at_m = pm.first_sensed_depth[i] * pm.step_length_m
        print(f"  {tg.name:>8}: seen at {at_m:7.0f} m / {at_m / m.vehicle.airspeed_m_s:5.0f} s,"
              f" margin planned {pm.planned_coverage[i].margin_m:6.1f} m, "
              f"{model if t.track_following else 'along the legs'} "
              f"{pm.flown_coverage[i].margin_m:6.1f} m")
    for n in pm.notes:
        print(f"note: {n}")
    print(f"wrote {out}/: {', '.join(names)}")
