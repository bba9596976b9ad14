"""The one mission-file reader: detects the format from the file's CONTENT, returns items + home.

Every command that takes a mission file (``upload``, ``simulate``, ``replay``, ``mock-autopilot
--mission``, ...) reads it through :func:`read_mission_file` (or :func:`sniff` to learn what a file
is), never by its suffix:

* **QGC WPL 110** text (``.waypoints``, ``.wpl``, ``.txt``, any name): the first line is
  ``QGC WPL 110``. Row 0 is taken as the home row when it has the home row's form
  (:func:`lrta_mav.autopilots.is_home_row`: seq 0, ``NAV_WAYPOINT``, frame ``GLOBAL``, params 1-4
  zero), as QGroundControl, Mission Planner and ArduPilot write it; otherwise **every row is a
  mission item** and the file's notes say so. A row 0 is never dropped silently.
* **QGroundControl .plan** (JSON with ``"fileType": "Plan"``): items plus ``plannedHomePosition``;
  ``firmwareType`` says which autopilot it was written for.
* **lrta-mav summary** JSON (``"format": "lrta-mav-summary"``) and **mission YAML** are recognised
  (:func:`sniff` returns ``summary`` / ``mission``) but not read here: a mission YAML is planned by
  :mod:`lrta_mav.mission` first, a summary is a plan description for ``replay``.

Reading is strict and bounded: the path must be a regular file of at most :data:`MAX_BYTES`
(:func:`lrta_mav.fsutil.read_bytes`), valid UTF-8 text (a BOM is accepted) without NUL bytes; JSON
goes through the strict loader (:func:`lrta_mav.docload.parse_json`: duplicate keys, NaN, depth);
every field is range-checked with a one-line :class:`~lrta_mav.errors.InputError` naming the file,
field and value.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from lrta_mav.autopilots import for_plan_firmware, is_home_row
from lrta_mav.errors import InputError
from lrta_mav.formats.plan import parse_plan_text
from lrta_mav.formats.wpl import HEADER, mission_rows, parse_wpl
from lrta_mav.fsutil import MAX_INPUT_BYTES, read_bytes
from lrta_mav.items import MissionItem, command_name, frame_name, renumber

#: Largest mission file read [bytes] (a 65535-item .plan is about 30 MB).
MAX_BYTES = MAX_INPUT_BYTES
#: The ``format`` value of a lrta-mav summary JSON (formats/summary.py).
SUMMARY_FORMAT_PREFIX = "lrta-mav"

Home = tuple[float, float, float]

KINDS = ("waypoints", "plan", "summary", "mission")


@dataclass(frozen=True)
class MissionFile:
    """A mission read from a file.

    Attributes
    ----------
    items : tuple of MissionItem
        The mission items proper, seq 0, 1, 2, ... (no home row).
    home : (lat_deg, lon_deg, alt_amsl_m) or None
        The home the file gives (its home row / ``plannedHomePosition``), None when it has none.
    kind : str
        ``waypoints`` or ``plan``.
    source : str
        The path as given.
    autopilot : str or None
        Profile name the file was written for (``.plan`` ``firmwareType``), None when unknown.
    notes : tuple of str
        How the file was read (e.g. that row 0 is not a home row).
    home_row : MissionItem or None
        The home row exactly as the file holds it (QGC WPL files), so that it can be sent unchanged.
    """

    items: tuple[MissionItem, ...]
    home: Home | None
    kind: str
    source: str
    autopilot: str | None = None
    notes: tuple[str, ...] = field(default=())
    home_row: MissionItem | None = None

    def rows(self) -> tuple[MissionItem, ...]:
        """The QGC WPL / ArduPilot layout: the home row (the file's own, else one at ``home``, else
        zeros) followed by the items."""
        if self.home_row is not None:
            return renumber([self.home_row, *self.items])
        return mission_rows(self.items, self.home)


def read_input_bytes(path: str | os.PathLike[str], *, limit: int = MAX_BYTES) -> bytes:
    """The bytes of a user's input file: a regular file within ``limit`` (:func:`lrta_mav.fsutil.read_bytes`;
    a FIFO, device, folder or socket is refused with one line saying what it is)."""
    return read_bytes(path, max_bytes=limit)


def decode_text(data: bytes, source: str) -> str:
    """UTF-8 text of ``data`` (BOM removed); refuses binary data with a clear message."""
    if b"\x00" in data:
        raise InputError("not a text file (contains NUL bytes)", source=source)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (bad byte at offset {exc.start})", source=source) from None
    return text.removeprefix("\ufeff")


_YAML_KEY = re.compile(r"^(schema_version|targets|start|vehicle|sensor|mission|name)\s*:", re.MULTILINE)


def sniff_text(text: str, source: str) -> str:
    """What ``text`` holds: ``waypoints``, ``plan``, ``summary`` or ``mission`` (see the module docstring).

    Raises
    ------
    InputError
        Content that is none of them (naming what was found).
    """
    stripped = text.lstrip()
    if stripped.startswith("QGC WPL"):
        first = stripped.splitlines()[0].strip()
        if first != HEADER:
            raise InputError(f"unsupported waypoint file version (expected '{HEADER}')", source=source,
                             field="line 1", value=first[:40])
        return "waypoints"
    if stripped.startswith("{"):
        kind = _json_kind(stripped, source)
        if kind is None:
            raise InputError("a JSON file that is neither a QGroundControl .plan (\"fileType\": \"Plan\") nor a "
                             "lrta-mav summary", source=source)
        return kind
    if _YAML_KEY.search(text):
        return "mission"
    head = stripped.splitlines()[0][:40] if stripped else ""
    raise InputError("not a mission file: expected QGC WPL 110 text, a QGroundControl .plan (JSON) or a "
                     "mission YAML", source=source, field="line 1", value=head)


def _json_kind(text: str, source: str) -> str | None:
    """``plan`` / ``summary`` from the top-level keys of a JSON object (the strict loader names any
    syntax error with its line and column)."""
    from lrta_mav.docload import parse_json

    if re.search(r'"fileType"\s*:\s*"Plan"', text[:4096]):
        return "plan"
    m = re.search(r'"format"\s*:\s*"([^"]*)"', text[:4096])
    if m and m.group(1).startswith(SUMMARY_FORMAT_PREFIX):
        return "summary"
    data = parse_json(text, source)
    if isinstance(data, dict):
        if data.get("fileType") == "Plan" or "mission" in data and "fileType" in data:
            return "plan"
        if str(data.get("format", "")).startswith(SUMMARY_FORMAT_PREFIX):
            return "summary"
    return None


def sniff(path: str | os.PathLike[str]) -> str:
    """What the file at ``path`` holds (see :func:`sniff_text`)."""
    src = str(path)
    return sniff_text(decode_text(read_input_bytes(src), src), src)


def mission_from_wpl_rows(rows: tuple[MissionItem, ...], source: str, *,
                          home_row: bool | None = None) -> MissionFile:
    """Split QGC WPL rows into home and mission items.

    Parameters
    ----------
    home_row : bool, optional
        Force (True) or refuse (False) treating row 0 as the home row; by default it is the home row
        exactly when it has the home row's form.
    """
    if not rows:
        return MissionFile((), None, "waypoints", source, notes=("the file holds no rows",))
    r0 = rows[0]
    looks_home = is_home_row(r0)
    use_home = looks_home if home_row is None else home_row
    if use_home:
        notes = ("row 0 is the home row (QGC WPL convention): not a mission item",)
        return MissionFile(renumber(rows[1:]), (r0.lat_deg, r0.lon_deg, r0.alt_m), "waypoints", source, notes=notes,
                           home_row=r0)
    why = ("as asked" if home_row is False else
           f"it is {command_name(r0.command)} in frame {frame_name(r0.frame)}, not a home row")
    return MissionFile(rows, None, "waypoints", source,
                       notes=(f"row 0 is kept as the first mission item ({why})",))


def parse_mission_text(text: str, source: str = "<string>", *, home_row: bool | None = None) -> MissionFile:
    """Read mission text of any supported kind (``waypoints`` or ``plan``).

    Raises
    ------
    InputError
        Not a mission file, a bad field (file, field and value named), or a mission YAML / summary
        (those are planned / used elsewhere; the message says so).
    """
    kind = sniff_text(text, source)
    if kind == "waypoints":
        return mission_from_wpl_rows(parse_wpl(text, source), source, home_row=home_row)
    if kind == "plan":
        items, home, firmware = parse_plan_text(text, source)
        prof = for_plan_firmware(firmware)
        notes = ("plannedHomePosition is the home; the items are the mission",)
        return MissionFile(items, home, "plan", source, autopilot=prof.name, notes=notes)
    if kind == "mission":
        raise InputError("this is a mission YAML: it must be planned first (lrta-mav plan, or give it to a "
                         "command that plans it)", source=source)
    raise InputError("this is a lrta-mav plan summary, not a mission: give the .waypoints or .plan `lrta-mav plan` "
                     "wrote beside it", source=source)


def read_mission_file(path: str | os.PathLike[str], *, home_row: bool | None = None) -> MissionFile:
    """Read a ``.waypoints`` or ``.plan`` file by its content (see the module docstring)."""
    src = str(path)
    return parse_mission_text(decode_text(read_input_bytes(src), src), src, home_row=home_row)


def read_mission_text(path: str | os.PathLike[str]) -> tuple[str, str]:
    """``(kind, text)`` of a mission file of any kind (bounded, checked text)."""
    src = str(path)
    text = decode_text(read_input_bytes(src), src)
    return sniff_text(text, src), text


def suffix_hint(path: str | os.PathLike[str]) -> str:
    """The output format a file name asks for: ``plan`` for ``*.plan``, else ``waypoints``."""
    return "plan" if Path(path).suffix.lower() == ".plan" else "waypoints"


__all__ = ["KINDS", "MAX_BYTES", "MissionFile", "decode_text", "mission_from_wpl_rows", "parse_mission_text",
           "read_input_bytes", "read_mission_file", "read_mission_text", "sniff", "sniff_text", "suffix_hint"]
