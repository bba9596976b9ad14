"""``lrta-mav simulate MISSION --out FLIGHT.tlog``: fly a mission in the flight model, record a tlog."""

from __future__ import annotations

import argparse
import math

NAME = "simulate"
HELP = "fly a mission (YAML or .waypoints) in the fixed-wing flight model and write a .tlog"
DESCRIPTION = (
    "Fly a mission in a fixed-wing flight model with ArduPlane-like L1 guidance and waypoint "
    "acceptance (docs/FLIGHT_MODEL.md), optionally in a steady wind, and write the telemetry as a "
    ".tlog (HEARTBEAT, GLOBAL_POSITION_INT, ATTITUDE, MISSION_CURRENT, MISSION_ITEM_REACHED, ...) "
    "that pymavlink and `lrta-mav replay` read. A mission YAML is planned first; its vehicle and "
    "guidance settings are used. A .waypoints file is flown with ArduPlane's defaults unless "
    "overridden.")


def _positive(name: str, value: float | None, allow_zero: bool = False) -> None:
    from lrta_mav.errors import InputError

    if value is None:
        return
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise InputError("must be a positive number" if not allow_zero else "must be >= 0",
                         field=name, value=value)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("mission", help="mission YAML (planned first) or QGC .waypoints")
    parser.add_argument("-o", "--out", required=True, metavar="FLIGHT.tlog", help="telemetry log to write")
    parser.add_argument("--wind-speed", type=float, metavar="M_S",
                        help="steady wind [m/s] (default: the mission file's wind:, else none)")
    parser.add_argument("--wind-from", type=float, default=0.0, metavar="DEG",
                        help="direction the wind blows from, clockwise from North [deg] (with --wind-speed)")
    parser.add_argument("--airspeed", type=float, metavar="M_S", help="true airspeed [m/s]")
    parser.add_argument("--roll-limit", type=float, metavar="DEG", help="ROLL_LIMIT_DEG [deg]")
    parser.add_argument("--navl1-period", type=float, metavar="S", help="NAVL1_PERIOD [s]")
    parser.add_argument("--wp-radius", type=float, metavar="M", help="WP_RADIUS [m]")
    from lrta_mav.sim.config import DYNAMICS, PREDICTION_DYNAMICS

    parser.add_argument("--dynamics", choices=DYNAMICS, default=None,
                        help=f"vehicle model (default {PREDICTION_DYNAMICS}, or point_mass with a warning where "
                             "it cannot fly the airspeed): sitl_plane, the port of ArduPilot SITL's plane physics "
                             "under ArduPlane's attitude loops and TECS, whose thinnest margins agree with real "
                             "SITL's nearly as closely as SITL repeats itself; or point_mass, the faster model "
                             "plan's own checks fly (docs/FLIGHT_MODEL.md)")
    parser.add_argument("--max-time", type=float, default=7200.0, metavar="S",
                        help="stop the flight after this long [s] (default 7200)")
    parser.add_argument("--json", action="store_true", help="print the flight summary as JSON")


def run(args: argparse.Namespace) -> int:
    import json
    import sys
    from dataclasses import replace

    from lrta_mav.mission.files import load_sim_mission
    from lrta_mav.mission.flightmodel import flyable_config
    from lrta_mav.sim.config import PREDICTION_DYNAMICS, Wind
    from lrta_mav.sim.run import simulate
    from lrta_mav.sim.telemetry import write_tlog

    if args.wind_speed is not None:
        _positive("--wind-speed", args.wind_speed, allow_zero=True)
    if not math.isfinite(args.wind_from):
        from lrta_mav.errors import InputError

        raise InputError("must be a finite angle", field="--wind-from", value=args.wind_from)
    for name in ("airspeed", "roll_limit", "navl1_period", "max_time"):
        _positive("--" + name.replace("_", "-"), getattr(args, name))
    _positive("--wp-radius", args.wp_radius, allow_zero=True)
    if args.roll_limit is not None and args.roll_limit >= 89:
        from lrta_mav.errors import InputError

        raise InputError("must be below 89 degrees", field="--roll-limit", value=args.roll_limit)
    from lrta_mav.commands.common import check_output

    check_output(args.out, option="--out")  # before the flight: a bad path fails at once
    sm = load_sim_mission(args.mission)
    cfg = sm.config
    ac, g = cfg.aircraft, cfg.guidance
    if args.airspeed is not None:
        ac = replace(ac, airspeed_m_s=args.airspeed)
    ac = replace(ac, dynamics=args.dynamics or PREDICTION_DYNAMICS)
    if args.roll_limit is not None:
        g = replace(g, roll_limit_deg=args.roll_limit)
    if args.navl1_period is not None:
        g = replace(g, navl1_period_s=args.navl1_period)
    if args.wp_radius is not None:
        g = replace(g, wp_radius_m=args.wp_radius)
    wind = cfg.wind if args.wind_speed is None else Wind(args.wind_speed, args.wind_from % 360.0)
    cfg = replace(cfg, aircraft=ac, guidance=g, wind=wind, max_time_s=args.max_time)
    if args.dynamics is None:  # the default model, or the point mass where it cannot fly
        cfg, why = flyable_config(sm.items, cfg, source=args.mission)
        if why is not None:
            print(f"lrta-mav: warning: {why}; flying the point mass instead (--dynamics point_mass)",
                  file=sys.stderr)
        ac = cfg.aircraft
    log = simulate(sm.items, cfg, source=args.mission)  # a model asked for by name that cannot fly: exit 2
    nbytes = write_tlog(args.out, log)
    reached = log.reached()
    info = {"mission": args.mission, "kind": sm.kind, "out": args.out, "bytes": nbytes,
            "duration_s": round(log.duration_s, 1), "end": log.end_reason,
            "items_reached": len(reached), "samples": len(log.samples),
            "airspeed_m_s": ac.airspeed_m_s, "dynamics": ac.dynamics, "roll_limit_deg": g.roll_limit_deg,
            "navl1_period_s": g.navl1_period_s, "wp_radius_m": g.wp_radius_m,
            "wind": {"speed_m_s": wind.speed_m_s, "from_deg": wind.from_deg}}
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print(f"flew {args.mission} ({sm.kind}): {log.duration_s:.1f} s, {len(reached)} items reached, "
              f"ended by {log.end_reason}")
        print(f"  airspeed {ac.airspeed_m_s:g} m/s, roll limit {g.roll_limit_deg:g} deg, NAVL1_PERIOD "
              f"{g.navl1_period_s:g} s, WP_RADIUS {g.wp_radius_m:g} m, wind {wind.speed_m_s:g} m/s from "
              f"{wind.from_deg:g} deg")
        print(f"  wrote {args.out} ({nbytes} bytes, {len(log.samples)} samples at "
              f"{cfg.telemetry_rate_hz:g} Hz)")
    if log.end_reason == "max_time":
        print(f"lrta-mav: warning: the flight was stopped at --max-time {args.max_time:g} s before the "
              "mission ended", file=sys.stderr)
    return 0
