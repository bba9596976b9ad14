"""What the ``upload``/``download``/``clear`` commands share: link options, progress, Ctrl-C, JSON.

Imports only light modules, so that ``lrta-mav --help`` stays fast.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, TextIO

from lrta_mav.errors import EXIT_CODES, exit_codes_help

#: Exit codes the link commands use.
LINK_EXIT_CODES = (0, 2, 4, 5, 6, 7, 9, 130)


def add_link_arguments(parser: argparse.ArgumentParser, *, exit_codes: tuple[int, ...] = LINK_EXIT_CODES) -> None:
    """``--connect``, ``--baud``, ``--target-system/--target-component``, timing, ``--quiet``."""
    parser.add_argument("--connect", required=True, metavar="URL",
                        help="udpin:HOST:PORT (listen), udpout:HOST:PORT, tcp:HOST:PORT (SITL 5760), tcpin:HOST:PORT, "
                             "MAVSDK's udp://:14540, udpout://, tcp://, serial:///dev/ttyUSB0:57600, or a serial "
                             "device /dev/ttyUSB0[,BAUD] / COM3")
    parser.add_argument("--baud", type=int, default=57600, help="serial baud rate (default 57600)")
    parser.add_argument("--target-system", type=int, metavar="N",
                        help="talk to the vehicle with this MAVLink system id (required when several answer)")
    parser.add_argument("--target-component", type=int, metavar="N",
                        help="... and this component id (default: its autopilot, component 1)")
    parser.add_argument("--heartbeat-timeout", type=float, default=5.0, metavar="S",
                        help="wait at most S seconds for the autopilot HEARTBEAT (default 5)")
    parser.add_argument("--timeout", type=float, default=1.5, metavar="S",
                        help="upper bound of the per-message timeout, which adapts to the measured round-trip time "
                             "between 0.1 s and S (default 1.5 s, the MAVLink default)")
    parser.add_argument("--retries", type=int, default=5,
                        help="timeouts in a row before a step gives up (also at least 5 s without progress; "
                             "default 5)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = exit_codes_help(exit_codes)


def check_link_args(args: argparse.Namespace) -> None:
    """Range-check the link options (exit 2 on a bad value)."""
    import math

    from lrta_mav.errors import InputError

    if not (math.isfinite(args.heartbeat_timeout) and 0 < args.heartbeat_timeout <= 3600):
        raise InputError("must be in (0, 3600] seconds", field="--heartbeat-timeout", value=args.heartbeat_timeout)
    if not (math.isfinite(args.timeout) and 0.01 <= args.timeout <= 60):
        raise InputError("must be in [0.01, 60] seconds", field="--timeout", value=args.timeout)
    if not 0 <= args.retries <= 1000:
        raise InputError("must be in 0..1000", field="--retries", value=args.retries)
    for name in ("target_system", "target_component"):
        v = getattr(args, name, None)
        if v is not None and not 1 <= v <= 255:
            raise InputError("must be a MAVLink id in 1..255", field="--" + name.replace("_", "-"), value=v)


def timing_from_args(args: argparse.Namespace) -> Any:
    """A :class:`lrta_mav.uplink.Timing` from the common options."""
    from lrta_mav.uplink.timing import Timing

    base = Timing()
    # patience scales with the timeout bound: 5 s at the default 1.5 s (covers MAVSDK's 2.5 s and
    # ArduPilot's 1 s vehicle timers), shorter when a shorter --timeout is asked for
    patience = min(base.patience_s, max(args.retries * args.timeout, base.patience_s / base.response_s * args.timeout))
    return Timing(heartbeat_s=args.heartbeat_timeout, response_s=args.timeout,
                  min_response_s=min(base.min_response_s, args.timeout),
                  initial_response_s=min(base.initial_response_s, args.timeout), retries=args.retries,
                  patience_s=patience, discovery_s=min(base.discovery_s, args.heartbeat_timeout),
                  no_space_retry_s=min(base.no_space_retry_s, 2.0 * args.timeout / base.response_s * 1.5))


def target_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """``target_system`` / ``target_component`` keywords for the uplink API."""
    return {"target_system": args.target_system, "target_component": args.target_component}


class ProgressPrinter:
    """A progress bar on a terminal, a plain line per finished phase otherwise."""

    def __init__(self, stream: TextIO | None = None, quiet: bool = False) -> None:
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._open = False

    def __call__(self, phase: str, done: int, total: int) -> None:
        if self.quiet:
            return
        if self.tty:
            width = 30
            fill = int(width * done / total) if total else width
            self.stream.write(f"\r{phase:>8} [{'#' * fill}{'.' * (width - fill)}] {done}/{total}")
            self._open = True
            if done >= total:
                self.stream.write("\n")
                self._open = False
            self.stream.flush()
        elif done >= total:
            print(f"{phase}: {total} items", file=self.stream, flush=True)

    def log(self, line: str) -> None:
        """One event line (kept off the progress bar)."""
        if self.quiet:
            return
        if self._open:
            self.stream.write("\n")
            self._open = False
        print(line, file=self.stream, flush=True)


@contextmanager
def cancel_on_signals(token: Any, printer: ProgressPrinter | None = None) -> Iterator[None]:
    """While inside, SIGINT and SIGTERM call ``token.cancel()`` instead of killing the process.

    The first one makes the running transfer stop cleanly (cancel on the vehicle, restore); a
    second one aborts that clean-up. The previous handlers are put back afterwards.
    """
    def handler(signum: int, _frame: object) -> None:
        name = signal.Signals(signum).name
        token.cancel(f"interrupted ({name})")
        if printer is not None and not printer.quiet:
            msg = ("interrupted: cancelling the transfer and restoring the previous mission (press Ctrl-C again "
                   "to abort the restore)" if token.count == 1 else "second interruption: aborting the restore")
            try:
                printer.stream.write(f"\nlrta-mav: {msg}\n")
                printer.stream.flush()
            except Exception:  # noqa: BLE001 - a closed stderr must not break the handler
                pass

    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    for s in old:
        signal.signal(s, handler)
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def print_json(obj: dict[str, Any]) -> None:
    """Print a JSON result on stdout."""
    print(json.dumps(obj, indent=2), flush=True)


def error_json(exc: Any, *, command: str) -> dict[str, Any]:
    """The machine-readable result of a failed link command (code, step, vehicle, backup, history)."""
    code = int(getattr(exc, "exit_code", 1))
    return {
        "ok": False, "command": command, "code": code, "meaning": EXIT_CODES.get(code, ""),
        "error": type(exc).__name__, "step": getattr(exc, "step", None), "message": str(exc),
        "result": getattr(exc, "result", None), "vehicle": getattr(exc, "vehicle", None),
        "backup": getattr(exc, "backup_path", None), "history": list(getattr(exc, "history", []) or []),
    }
