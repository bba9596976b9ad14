"""Command-line pieces every command shares: the output option and its check.

Every command that writes a file or a folder takes it as ``-o PATH`` / ``--out PATH`` (``--output``
is kept as a spelling of the same option) through :func:`add_output_argument`, and checks it with
:func:`check_output` before any work starts, so an unusable path (a folder in the way, a name
too long, a place that takes no files such as ``/proc``) is one line and exit 2, not a traceback
after the work.
"""

from __future__ import annotations

import argparse
from pathlib import Path

OUTPUT_FLAGS = ("-o", "--out", "--output")


def add_output_argument(parser: argparse.ArgumentParser, *, help: str, metavar: str = "PATH",
                        required: bool = False, dest: str = "output") -> None:
    """Add ``-o/--out/--output PATH`` (stored in ``args.<dest>``)."""
    parser.add_argument(*OUTPUT_FLAGS, dest=dest, metavar=metavar, required=required, help=help)


def check_output(path: str | None, *, folder: bool = False, option: str = "--out") -> Path | None:
    """Check an output path given on the command line (see :func:`lrta_mav.fsutil.check_output_path`).

    Returns ``None`` for ``None``; raises :class:`~lrta_mav.errors.InputError` naming ``option``.
    """
    if path is None:
        return None
    from lrta_mav.fsutil import check_output_path

    return check_output_path(path, folder=folder, field=option)
