"""The results CSV: one row per finished run, appended and fsync'ed as each run finishes.

A run killed half-way through writing its row leaves at most one incomplete last line; reading
drops any line that does not parse into the full set of columns, and :func:`open_log` rewrites the
file atomically without such lines before it appends again. So an interrupted sweep loses no
finished run and never leaves a row that could be mistaken for a result.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from lrta_mav.bench.runs import COLUMNS
from lrta_mav.errors import InputError
from lrta_mav.fsutil import write_atomic

_INT_COLUMNS = {"seed", "n_targets", "lookback", "steps", "node_visits", "node_visits_to_best", "trials",
                "nodes_created", "peak_nodes", "initial_steps"}
_FLOAT_COLUMNS = {"step", "time_limit_s", "length", "lower_bound", "search_time_s", "time_to_best_s",
                  "wall_time_s"}


def _format(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # shortest round trip: a reader gets the identical double
    return str(value)


def format_row(row: Mapping[str, Any]) -> str:
    """One CSV line (with its newline) for ``row``, columns in :data:`COLUMNS` order."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_format(row.get(c)) for c in COLUMNS])
    return buf.getvalue()


def _parse(rec: dict[str, str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k in COLUMNS:
        v = rec[k]
        if k in _INT_COLUMNS:
            out[k] = int(v) if v != "" else None
        elif k in _FLOAT_COLUMNS:
            out[k] = float(v) if v != "" else None
        elif k == "converged":
            if v not in ("true", "false"):
                raise ValueError(v)
            out[k] = v == "true"
        else:
            out[k] = v
    return out


def read_rows(path: str | os.PathLike[str]) -> tuple[list[dict[str, Any]], int]:
    """Read a results CSV.

    Returns
    -------
    rows : list of dict
        The complete, well-formed rows (typed: ints, floats, bools), later duplicates of a
        ``run_id`` dropped.
    dropped : int
        Lines that were incomplete or malformed (an interrupted write) and were skipped.

    Raises
    ------
    InputError
        The file cannot be read or its header is not the expected one.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read results: {exc.strerror}", source=str(path)) from None
    except UnicodeDecodeError:
        raise InputError("results file is not UTF-8 text", source=str(path)) from None
    if not text:
        return [], 0
    lines = text.splitlines(keepends=True)
    header = next(csv.reader([lines[0]]))
    if tuple(header) != COLUMNS:
        raise InputError("not a results file of this version (unexpected header)", source=str(path),
                         value=",".join(header[:4]) + ",...")
    rows: list[dict[str, Any]] = []
    seen: set[str] = set()
    dropped = 0
    for line in lines[1:]:
        if not line.endswith("\n"):
            dropped += 1  # the write of this line was cut off
            continue
        try:
            fields = next(csv.reader([line]))
            if len(fields) != len(COLUMNS):
                raise ValueError("field count")
            row = _parse(dict(zip(COLUMNS, fields, strict=True)))
        except (ValueError, StopIteration, csv.Error):
            dropped += 1
            continue
        if row["run_id"] in seen:
            continue
        seen.add(row["run_id"])
        rows.append(row)
    return rows, dropped


class ResultLog:
    """Append-only writer of the results CSV; every row is flushed and fsync'ed.

    Use :func:`open_log` to create one.
    """

    def __init__(self, f: IO[str]) -> None:
        self._f = f

    def append(self, row: Mapping[str, Any]) -> None:
        """Write one row and make it durable before returning."""
        self._f.write(format_row(row))
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> ResultLog:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def open_log(path: str | os.PathLike[str], existing: Iterable[Mapping[str, Any]] | None = None,
             rewrite: bool = False) -> ResultLog:
    """Open ``path`` for appending rows.

    Parameters
    ----------
    path : path-like
        The results CSV.
    existing : iterable of dict, optional
        Rows to keep; with ``rewrite`` the file is first replaced atomically by exactly the header
        and these rows (this drops an incomplete line an interruption left).
    rewrite : bool
        Rewrite the file (atomically) before appending; a missing file is always created with
        its header.
    """
    p = Path(path)
    if rewrite or not p.exists() or p.stat().st_size == 0:
        head = io.StringIO()
        csv.writer(head, lineterminator="\n").writerow(COLUMNS)
        body = "".join(format_row(r) for r in (existing or ()))
        write_atomic(p, head.getvalue() + body)
    return ResultLog(open(p, "a", encoding="utf-8", newline=""))
