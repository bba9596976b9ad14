"""Shared bits of the ``upload``/``download``/``clear`` commands: options, progress, exit codes.

Imports only light modules, so that ``lrta-mav --help`` stays fast."""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from lrta_mav.uplink.timing import Timing

EXIT_CODES = """exit codes:
  0  success (upload: acknowledged and read back equal, unless --no-verify)
  2  bad input (file, field, value)
  4  no link: cannot open the connection or no autopilot HEARTBEAT; vehicle untouched
  5  transfer failed (rejected, timed out, protocol error); the vehicle holds its previous
     mission (restored and verified, or never changed)
  6  read-back differs from what was sent; the previous mission was restored
  7  the vehicle holds a MIXED or unknown mission (upload and restore both failed): do not fly
  130 interrupted (an interrupted upload restores the previous mission first)"""


def add_link_arguments(parser: argparse.ArgumentParser) -> None:
    """``--connect``, ``--baud``, ``--timeout``, ``--retries``, ``--quiet``."""
    parser.add_argument("--connect", required=True, metavar="URL",
                        help="pymavlink URL: udpin:0.0.0.0:14550, udpout:HOST:PORT, tcp:HOST:5760, "
                             "or a serial device (/dev/ttyUSB0) with --baud")
    parser.add_argument("--baud", type=int, default=57600, help="serial baud rate (default 57600)")
    parser.add_argument("--heartbeat-timeout", type=float, default=5.0, metavar="S",
                        help="wait at most S seconds for the autopilot HEARTBEAT (default 5)")
    parser.add_argument("--timeout", type=float, default=1.5, metavar="S",
                        help="per-message timeout before a retry (default 1.5 s, the MAVLink spec)")
    parser.add_argument("--retries", type=int, default=5, help="retries after a timeout (default 5)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EXIT_CODES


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


def timing_from_args(args: argparse.Namespace) -> Timing:
    """A :class:`lrta_mav.uplink.Timing` from the common options."""
    return Timing(heartbeat_s=args.heartbeat_timeout, response_s=args.timeout, retries=args.retries)
