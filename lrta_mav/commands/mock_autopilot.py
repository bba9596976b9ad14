"""``lrta-mav mock-autopilot --listen URL``: a vehicle-side mission protocol mock with faults."""

from __future__ import annotations

import argparse

NAME = "mock-autopilot"
HELP = "run a mock ArduPilot/PX4 mission endpoint (with fault injection) for testing uploads"
DESCRIPTION = (
    "Run the vehicle side of the MAVLink mission protocol on a UDP or TCP socket or a serial "
    "device, with the behaviour of ArduPilot (requests with MISSION_REQUEST, home at seq 0, "
    "INVALID_SEQUENCE mid-transfer, 8 s upload abort, items written in place) or PX4 (strict "
    "component filter, no home item). Faults: QGroundControl MockLink modes, NACK codes, link "
    "loss/duplication/reordering/delay, capacity, going silent. Runs until Ctrl-C.")

FAULT_HELP = (
    "fault to inject (repeatable): a MockLink mode (e.g. write_request1_error_ack, "
    "write_final_ack_missing_requests, read_request0_no_response), nack=CODE[@count|@final|@SEQ], "
    "capacity=N, silent_after=N, ignore_items_from=N, transfers=N (0 = every transfer), seed=N, "
    "[up.|down.]loss|duplicate|reorder=P, [up.|down.]delay=SECONDS")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--listen", required=True, metavar="URL",
                        help="udpin:HOST:PORT (GCS uses udpout:), tcpin:HOST:PORT (GCS uses tcp:), "
                             "udpout:HOST:PORT (GCS uses udpin:), fd:N, or a serial device")
    parser.add_argument("--personality", choices=("ardupilot", "px4", "generic"), default="ardupilot",
                        help="vehicle behaviour: ardupilot (home at seq 0, AP_Mission storage), px4, or generic "
                             "(like MAVSDK's MissionRawServer); default ardupilot")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="start with this parameter value (repeatable), e.g. NAVL1_PERIOD=15")
    parser.add_argument("--fault", action="append", default=[], metavar="SPEC", help=FAULT_HELP)
    parser.add_argument("--baud", type=int, default=57600, help="serial baud rate")
    parser.add_argument("--mission", action="append", default=[], metavar="FILE",
                        help="a .waypoints/.plan (by content): mission stored at start; a mission YAML (with --fly): "
                             "a mission file "
                             "whose vehicle/guidance settings (airspeed, bank limit, NAVL1_PERIOD, "
                             "NAVL1_DAMPING, WP_RADIUS) the flight model uses (nothing is stored: upload the "
                             "planned mission). May be given twice, once of each kind")
    parser.add_argument("--sysid", type=int, default=1, help="MAVLink system id (default 1)")
    parser.add_argument("--compid", type=int, default=1, help="MAVLink component id (default 1)")
    fly = parser.add_argument_group("flight (docs/FLIGHT_MODEL.md)")
    fly.add_argument("--fly", action="store_true",
                     help="fly each newly uploaded mission (or on MAV_CMD_MISSION_START) in the flight model "
                          "and stream telemetry")
    fly.add_argument("--speedup", type=float, default=1.0, help="model seconds per wall second (default 1)")
    fly.add_argument("--record", metavar="FLIGHT.tlog", help="with --fly: write the flight's telemetry here")
    fly.add_argument("--wind-speed", type=float, default=0.0, metavar="M_S", help="with --fly: steady wind [m/s]")
    fly.add_argument("--wind-from", type=float, default=0.0, metavar="DEG",
                     help="with --fly: direction the wind blows from [deg]")
    fly.add_argument("--airspeed", type=float, metavar="M_S",
                     help="with --fly: true airspeed [m/s] (overrides --mission FILE.yaml; default 22)")
    fly.add_argument("--roll-limit", type=float, metavar="DEG", help="with --fly: ROLL_LIMIT_DEG [deg] (default 45)")
    fly.add_argument("--navl1-period", type=float, metavar="S", help="with --fly: NAVL1_PERIOD [s] (default 17)")
    fly.add_argument("--wp-radius", type=float, metavar="M", help="with --fly: WP_RADIUS [m] (default 90)")

_FLY_ONLY = ("airspeed", "roll_limit", "navl1_period", "wp_radius", "record")


def _missions(paths: list[str], fly: bool) -> tuple[str | None, str | None]:
    """Split ``--mission`` values into (items to store, settings YAML) by content; at most one of each."""
    from lrta_mav.errors import InputError
    from lrta_mav.formats.reader import sniff

    store: str | None = None
    settings: str | None = None
    for p in paths:
        if sniff(p) == "mission":
            if settings is not None:
                raise InputError("give at most one mission YAML", field="--mission", value=p)
            if not fly:
                raise InputError("a mission YAML only sets the flight model's settings: add --fly "
                                 "(to store a mission at start give its .waypoints)", field="--mission", value=p)
            settings = p
        else:
            if store is not None:
                raise InputError("give at most one mission to store", field="--mission", value=p)
            store = p
    return store, settings


def _params(specs: list[str]) -> dict[str, float]:
    import math

    from lrta_mav.errors import InputError

    out: dict[str, float] = {}
    for spec in specs:
        name, sep, val = spec.partition("=")
        try:
            v = float(val)
        except ValueError:
            v = float("nan")
        if not sep or not name or len(name) > 16 or not math.isfinite(v):
            raise InputError("expected NAME=VALUE (name up to 16 characters, a finite number)", field="--param",
                             value=spec)
        out[name] = v
    return out


def run(args: argparse.Namespace) -> int:
    import sys

    from lrta_mav.errors import InputError
    from lrta_mav.items import MissionItem
    from lrta_mav.mock.autopilot import MockAutopilot
    from lrta_mav.mock.faults import Faults, parse_fault

    faults = Faults()
    for spec in args.fault:
        try:
            faults = parse_fault(spec, faults)
        except ValueError as exc:
            raise InputError(str(exc), field="--fault", value=spec) from None
    store, settings = _missions(args.mission, args.fly)
    if not args.fly:
        for name in _FLY_ONLY:
            if getattr(args, name) is not None:
                raise InputError("only with --fly", field="--" + name.replace("_", "-"), value=getattr(args, name))
    cfg = None
    if args.fly:
        from lrta_mav.mission.flightmodel import mission_file_config
        from lrta_mav.mock.flight import flight_settings

        try:
            base = mission_file_config(settings) if settings is not None else None
            cfg = flight_settings(base, airspeed_m_s=args.airspeed, roll_limit_deg=args.roll_limit,
                                  navl1_period_s=args.navl1_period, wp_radius_m=args.wp_radius)
        except InputError as exc:
            raise _as_option(exc) from None
    mission: tuple[MissionItem, ...] = ()
    if store:
        from lrta_mav.autopilots import by_name
        from lrta_mav.formats.reader import read_mission_file

        mf = read_mission_file(store)
        mission = mf.rows() if by_name(args.personality).home_at_seq0 else mf.items
    params = _params(args.param)
    try:
        mock = MockAutopilot(args.listen, personality=args.personality, faults=faults,
                             system_id=args.sysid, component_id=args.compid, mission=mission,
                             baud=args.baud, params=params)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot listen: {exc}", field="--listen", value=args.listen) from None
    if args.fly:
        from lrta_mav.mock.flight import attach_flight, settings_text

        try:
            flight = attach_flight(mock, speedup=args.speedup, record=args.record,
                                   wind_speed_m_s=args.wind_speed, wind_from_deg=args.wind_from, config=cfg)
        except InputError as exc:
            mock.transport.close()
            raise _as_option(exc) from None
    where = f" (bound to {mock.address[0]}:{mock.address[1]})" if mock.address else ""
    print(f"mock {mock.personality.name} autopilot, system {args.sysid} component {args.compid}, "
          f"on {args.listen}{where}; faults: {', '.join(args.fault) or 'none'}; Ctrl-C to stop",
          file=sys.stderr, flush=True)
    if args.fly:
        src = f"from {settings}" if settings else "ArduPlane defaults"
        if any(getattr(args, n) is not None for n in _FLY_ONLY[:4]):
            src += " + command line"
        print(f"flight model ({src}): {settings_text(flight.config)}", file=sys.stderr, flush=True)
    import signal

    def _terminate(_signum: int, _frame: object) -> None:
        raise KeyboardInterrupt  # SIGTERM stops as cleanly as Ctrl-C

    signal.signal(signal.SIGTERM, _terminate)
    try:
        mock.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        mock.transport.close()
        print(f"mock stopped; it held {len(mock.mission)} items", file=sys.stderr)
    return 0


#: The flight library's parameter names -> this command's options (errors name the option).
_OPTION_OF = {"airspeed_m_s": "--airspeed", "roll_limit_deg": "--roll-limit",
              "navl1_period_s": "--navl1-period", "wp_radius_m": "--wp-radius", "speedup": "--speedup",
              "wind_speed_m_s": "--wind-speed", "wind_from_deg": "--wind-from"}


def _as_option(exc: Exception) -> Exception:
    """The same error naming this command's option instead of the library's parameter."""
    from lrta_mav.errors import InputError

    if isinstance(exc, InputError) and exc.field in _OPTION_OF and exc.source is None:
        return InputError(exc.message, field=_OPTION_OF[exc.field], value=exc.value)
    return exc
