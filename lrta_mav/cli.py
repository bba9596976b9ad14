"""The ``lrta-mav`` command line: one sub-command per use.

Each sub-command lives in ``lrta_mav/commands/<name>.py`` and exposes ``NAME`` (the word typed),
``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``. Those modules import
their heavy dependencies inside ``run`` so that ``lrta-mav --help`` stays fast.

Errors derived from :class:`lrta_mav.errors.LrtaMavError` are printed as one line on stderr
(``lrta-mav: error: ...``) and the process exits with the error's ``exit_code``; no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from lrta_mav import __version__
from lrta_mav.errors import LrtaMavError

#: Sub-command modules, in the order ``--help`` lists them (every one must import: a missing
#: module is a broken installation, reported as such, never skipped).
COMMAND_MODULES = (
    "plan", "solve", "upload", "download", "clear", "mock_autopilot", "simulate", "replay", "bench",
    "validate",
)

#: argparse messages about a bad VALUE (one line is enough); other errors (an unknown or missing
#: argument) come with the sub-command's usage.
_VALUE_ERRORS = ("invalid ", "expected one argument", "not allowed with argument", "ignored explicit argument")


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line for a bad value, the usage of the (sub-)command
    concerned plus one line otherwise; exit code 2 either way."""

    def error(self, message: str) -> NoReturn:
        text = one_line(message)
        if not any(k in message for k in _VALUE_ERRORS):
            self.print_usage(sys.stderr)
        hint = f" (see {self.prog} --help)" if any(k in message for k in _VALUE_ERRORS) else ""
        self.exit(2, f"{self.prog}: error: {text}{hint}\n")


def _load_commands(only: str | None = None) -> list[ModuleType]:
    """The sub-command modules; with ``only`` (a module name), that one alone."""
    names = (only,) if only else COMMAND_MODULES
    return [importlib.import_module(f"lrta_mav.commands.{name}") for name in names]


def _command_module(argv: Sequence[str]) -> str | None:
    """The module of the sub-command ``argv`` starts with, if it names one (``mock-autopilot`` ->
    ``mock_autopilot``); ``None`` otherwise (no command, an option first, an unknown word)."""
    if not argv or argv[0].startswith("-"):
        return None
    name = argv[0].replace("-", "_")
    return name if name in COMMAND_MODULES else None


def one_line(text: str) -> str:
    """``text`` as one printable line: line breaks become `` / ``, other control characters
    (NUL, ESC, ...) their ``\\xNN`` escapes, so no message can move the cursor or recolour the
    terminal."""
    parts = []
    for ch in text.replace("\r\n", "\n"):
        if ch == "\n":
            parts.append(" / ")
        elif ch.isprintable():
            parts.append(ch)
        else:
            parts.append(ascii(ch)[1:-1])
    return "".join(parts)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with every sub-command, or with the one whose module is ``only``.

    Building the parser for the one command typed imports only that command's module, so that
    ``lrta-mav solve`` does not pay for loading the others."""
    parser = _Parser(
        prog="lrta-mav",
        description="Plan the shortest flyable path for a fixed-wing UAV to sense closely spaced "
                    "ground targets (LRTA* tree search), turn it into a MAVLink mission, upload it, "
                    "and check flown telemetry against the plan.")
    parser.add_argument("--version", action="version", version=f"lrta-mav {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _load_commands(only):
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=getattr(mod, "DESCRIPTION", mod.HELP))
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def _subparser(parser: argparse.ArgumentParser, name: str | None) -> argparse.ArgumentParser | None:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) and name in action.choices:
            sub: argparse.ArgumentParser = action.choices[name]
            return sub
    return None


#: Environment set for the command line's own process before numpy is imported (a user's value
#: wins): numpy's OpenBLAS starts one worker thread per core at import, which the tool never uses
#: (the planner runs in numba kernels, the rest on small arrays) and which cost about 0.1 CPU s
#: of a 0.3 s ``solve`` (docs/BENCHMARKS.md). Set by the entry point only: the library leaves a
#: host program's thread pools alone.
CLI_ENVIRONMENT = {"OPENBLAS_NUM_THREADS": "1"}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``lrta-mav`` and ``python -m lrta_mav``; returns the exit code."""
    if "numpy" not in sys.modules:
        for key, value in CLI_ENVIRONMENT.items():
            os.environ.setdefault(key, value)
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(only=_command_module(argv))
    args, extra = parser.parse_known_args(argv)
    if extra:
        # an unknown argument after a sub-command: that sub-command's usage, not the top level's
        sub = _subparser(parser, getattr(args, "command", None))
        (sub or parser).error(f"unrecognized arguments: {' '.join(extra)}")
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        return int(args._run(args))
    except LrtaMavError as exc:
        print(f"lrta-mav: error: {one_line(str(exc))}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("lrta-mav: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
