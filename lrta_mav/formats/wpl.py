"""QGC WPL 110 (``.waypoints``) reader and writer.

Format (MAVLink file-format page): first line ``QGC WPL 110``, then one item a line, exactly 12
TAB-separated fields ``index current frame command p1 p2 p3 p4 lat lon alt autocontinue``
(4 ints, 7 floats, 1 int), ``\\n`` line ends. pymavlink's ``mavwp`` writes only 6 decimals
(about 0.11 m); we write 8 for params and lat/lon (about 1 mm) and 6 for altitude.

Row 0 is the **home row** by the format's convention (QGroundControl, Mission Planner and
ArduPilot's own download all write it): :func:`mission_wpl_text` always writes one, for every
vehicle, so that :mod:`lrta_mav.formats.reader` can tell it apart from the mission items.
:func:`format_wpl` / :func:`parse_wpl` work on raw rows.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence

from lrta_mav.autopilots import home_item
from lrta_mav.errors import InputError
from lrta_mav.fsutil import read_text, write_atomic
from lrta_mav.items import MissionItem, renumber

HEADER = "QGC WPL 110"
#: Most rows a file may hold (MAVLink counts are uint16, plus the home row).
MAX_ROWS = 65536


def format_wpl(items: Iterable[MissionItem]) -> str:
    """Render rows as QGC WPL 110 text (header line included)."""
    lines = [HEADER]
    for it in items:
        vals = [it.param1, it.param2, it.param3, it.param4, it.lat_deg, it.lon_deg, it.alt_m]
        for v in vals:
            if not math.isfinite(v):
                raise InputError("non-finite value in mission item", field=f"item {it.seq}", value=v)
        fields = [
            str(int(it.seq)), str(int(it.current)), str(int(it.frame)), str(int(it.command)),
            f"{it.param1:.8f}", f"{it.param2:.8f}", f"{it.param3:.8f}", f"{it.param4:.8f}",
            f"{it.lat_deg:.8f}", f"{it.lon_deg:.8f}", f"{it.alt_m:.6f}", str(int(it.autocontinue)),
        ]
        lines.append("\t".join(fields))
    return "\n".join(lines) + "\n"


def mission_rows(items: Sequence[MissionItem], home: tuple[float, float, float] | None) -> tuple[MissionItem, ...]:
    """Home row (``home``, or zeros when unknown) followed by the mission items, renumbered.

    The home row is marked current (as QGroundControl writes it) unless a mission item already is.
    """
    lat, lon, alt = home if home is not None else (0.0, 0.0, 0.0)
    current = 0 if any(it.current for it in items) else 1
    return renumber([home_item(lat, lon, alt, current=current), *items])


def mission_wpl_text(items: Sequence[MissionItem], home: tuple[float, float, float] | None) -> str:
    """QGC WPL 110 text of a mission: the home row, then ``items`` (see :func:`mission_rows`)."""
    return format_wpl(mission_rows(items, home))


def write_wpl(path: str | os.PathLike[str], items: Iterable[MissionItem]) -> None:
    """Write rows to ``path`` as QGC WPL 110, atomically."""
    write_atomic(path, format_wpl(items))


def _check_int(v: int, lo: int, hi: int, source: str, lineno: int, what: str) -> int:
    if not lo <= v <= hi:
        raise InputError(f"{what} must be in {lo}..{hi}", source=source, field=f"line {lineno}", value=v)
    return v


def parse_wpl(text: str, source: str = "<string>") -> tuple[MissionItem, ...]:
    """Parse QGC WPL 110 text into its rows.

    Raises
    ------
    InputError
        On a wrong header, a line without exactly 12 TAB-separated fields, a field that is not a
        number of the right kind or out of its MAVLink range, a non-finite value, indices that are
        not 0, 1, 2, ..., or more than 65536 rows.
    """
    lines = text.splitlines()
    first = lines[0].lstrip("\ufeff").strip() if lines else ""
    if first != HEADER:
        raise InputError(f"first line must be '{HEADER}'", source=source, field="line 1", value=first[:40])
    items: list[MissionItem] = []
    for lineno, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        if len(items) >= MAX_ROWS:
            raise InputError(f"more than {MAX_ROWS} rows", source=source, field=f"line {lineno}")
        parts = line.rstrip("\r").split("\t")
        if len(parts) != 12:
            raise InputError(f"expected 12 TAB-separated fields, found {len(parts)}",
                             source=source, field=f"line {lineno}")
        try:
            ints = [int(parts[i]) for i in (0, 1, 2, 3)]
            auto = int(parts[11])
        except ValueError:
            raise InputError("index, current, frame, command and autocontinue must be integers",
                             source=source, field=f"line {lineno}", value=line[:80]) from None
        try:
            floats = [float(p) for p in parts[4:11]]
        except ValueError:
            raise InputError("params, lat, lon and alt must be numbers",
                             source=source, field=f"line {lineno}", value=line[:80]) from None
        if not all(math.isfinite(v) for v in floats):
            raise InputError("non-finite number", source=source, field=f"line {lineno}", value=line[:80])
        seq, current, frame, command = ints
        if seq != len(items):
            raise InputError(f"item index out of order (expected {len(items)})",
                             source=source, field=f"line {lineno}", value=seq)
        _check_int(current, 0, 1, source, lineno, "current")
        _check_int(frame, 0, 255, source, lineno, "frame")
        _check_int(command, 0, 65535, source, lineno, "command")
        _check_int(auto, 0, 1, source, lineno, "autocontinue")
        items.append(MissionItem(seq=seq, current=current, frame=frame, command=command,
                                 param1=floats[0], param2=floats[1], param3=floats[2],
                                 param4=floats[3], lat_deg=floats[4], lon_deg=floats[5],
                                 alt_m=floats[6], autocontinue=auto))
    return tuple(items)


def read_wpl(path: str | os.PathLike[str]) -> tuple[MissionItem, ...]:
    """Read the rows of a QGC WPL 110 file; errors name the file and line."""
    return parse_wpl(read_text(path), source=str(path))
