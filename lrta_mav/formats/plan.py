"""QGroundControl ``.plan`` (JSON) writer and reader.

Layout (MAVLink file-format page / QGroundControl): ``{fileType: "Plan", version: 1,
groundStation, mission: {version: 2, firmwareType, vehicleType, cruiseSpeed, hoverSpeed,
plannedHomePosition: [lat, lon, amsl], items: [SimpleItem ...]}, geoFence: {version: 2,
circles: [], polygons: []}, rallyPoints: {version: 2, points: []}}``; each SimpleItem holds
``type, command, frame, params[7], autoContinue, doJumpId`` (plus ``Altitude``,
``AltitudeMode`` and ``AMSLAltAboveTerrain`` that QGroundControl writes).

Home: a ``.plan`` never lists home among its items; it is ``plannedHomePosition``, for every
firmware. :func:`plan_text` / :func:`parse_plan_text` work on the mission items proper (no home
row) plus that home, so that a mission round-trips exactly whatever the vehicle. The older
row-based helpers (:func:`plan_dict`, :func:`parse_plan`: ArduPilot rows carry home at seq 0) are
kept for callers that hold QGC WPL rows. ``firmwareType`` / ``vehicleType`` come from
:mod:`lrta_mav.autopilots`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from lrta_mav.autopilots import ARDUPILOT, PLAN_VEHICLE_FIXED_WING, Profile, by_name, home_item
from lrta_mav.docload import MAX_JSON_BYTES, parse_json
from lrta_mav.errors import InputError
from lrta_mav.fsutil import read_text, write_atomic
from lrta_mav.items import MissionItem, renumber

#: QGroundControl AltitudeMode: 1 = relative to home.
ALTITUDE_MODE_RELATIVE = 1
#: Largest number of items a .plan may hold (MAVLink counts are uint16).
MAX_ITEMS = 65535

Home = tuple[float, float, float]


def _finite(v: float, field: str) -> float:
    if not math.isfinite(v):
        raise InputError("non-finite value in mission item", field=field, value=v)
    return v


def mission_plan_dict(items: Sequence[MissionItem], home: Home, *, profile: Profile | str = ARDUPILOT,
                      cruise_speed_m_s: float = 15.0, hover_speed_m_s: float = 5.0) -> dict[str, Any]:
    """The ``.plan`` JSON object of a mission (``items`` without a home row) and its home.

    Parameters
    ----------
    items : sequence of MissionItem
        The mission items proper, in order.
    home : (lat_deg, lon_deg, alt_amsl_m)
        ``plannedHomePosition``.
    profile : Profile or str
        Autopilot the file is for (sets ``firmwareType``).
    cruise_speed_m_s, hover_speed_m_s : float
        Speeds QGroundControl shows [m/s].
    """
    prof = by_name(profile) if isinstance(profile, str) else profile
    out = []
    for jump_id, it in enumerate(items, start=1):
        params = [_finite(v, f"item {it.seq}") for v in
                  (it.param1, it.param2, it.param3, it.param4, it.lat_deg, it.lon_deg, it.alt_m)]
        out.append({
            "AMSLAltAboveTerrain": None,
            "Altitude": it.alt_m,
            "AltitudeMode": ALTITUDE_MODE_RELATIVE,
            "autoContinue": bool(it.autocontinue),
            "command": int(it.command),
            "doJumpId": jump_id,
            "frame": int(it.frame),
            "params": params,
            "type": "SimpleItem",
        })
    return {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "lrta-mav",
        "mission": {
            "version": 2,
            "firmwareType": prof.plan_firmware_type,
            "vehicleType": PLAN_VEHICLE_FIXED_WING,
            "cruiseSpeed": cruise_speed_m_s,
            "hoverSpeed": hover_speed_m_s,
            "plannedHomePosition": [_finite(h, "home") for h in home],
            "items": out,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": []},
        "rallyPoints": {"version": 2, "points": []},
    }


def plan_text(items: Sequence[MissionItem], home: Home, **kw: Any) -> str:
    """``.plan`` text of a mission (see :func:`mission_plan_dict`)."""
    return json.dumps(mission_plan_dict(items, home, **kw), indent=4) + "\n"


# ------------------------------------------------------------------ row-based helpers (QGC WPL rows)
def plan_dict(items: Sequence[MissionItem], *, autopilot: str = "ardupilot", cruise_speed_m_s: float = 15.0,
              home: Home | None = None, hover_speed_m_s: float = 5.0) -> dict[str, Any]:
    """The ``.plan`` JSON object for QGC WPL-style rows.

    For ArduPilot, ``items[0]`` is the home row (it becomes ``plannedHomePosition`` unless ``home`` is
    given); for PX4 the items are the mission and ``home`` is required.
    """
    try:
        prof = by_name(autopilot)
    except ValueError:
        raise InputError("autopilot must be ardupilot or px4", field="autopilot", value=autopilot) from None
    items = list(items)
    if prof.home_at_seq0:
        if not items:
            raise InputError("an ArduPilot mission needs the home item at seq 0", field="items")
        h = items[0]
        if home is None:
            home = (h.lat_deg, h.lon_deg, h.alt_m)
        body = items[1:]
    else:
        body = items
        if home is None:
            raise InputError(f"a {prof.label} .plan needs a planned home position", field="home")
    return mission_plan_dict(body, home, profile=prof, cruise_speed_m_s=cruise_speed_m_s,
                             hover_speed_m_s=hover_speed_m_s)


def format_plan(items: Sequence[MissionItem], **kw: Any) -> str:
    """``.plan`` text of QGC WPL-style rows (see :func:`plan_dict` for the keywords)."""
    return json.dumps(plan_dict(items, **kw), indent=4) + "\n"


def write_plan(path: str | os.PathLike[str], items: Sequence[MissionItem], **kw: Any) -> None:
    """Write a ``.plan`` file of QGC WPL-style rows atomically (see :func:`plan_dict`)."""
    write_atomic(path, format_plan(items, **kw))


# ------------------------------------------------------------------ reading
def _need(d: Mapping[str, Any], key: str, kind: type, src: str, where: str) -> Any:
    field = f"{where}.{key}" if where else key
    if key not in d:
        raise InputError("missing field", source=src, field=field)
    v = d[key]
    # bool is an int in Python; a JSON true is never a valid command or frame number
    if not isinstance(v, kind) or (kind is not bool and isinstance(v, bool)):
        raise InputError(f"must be of JSON type {kind.__name__}", source=src, field=field, value=v)
    return v


def _number(v: Any, src: str, where: str) -> float:
    if v is None:  # QGroundControl writes NaN ("unchanged") as null
        return 0.0
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError("must be a finite number", source=src, field=where, value=v)
    try:
        f = float(v)
    except OverflowError:
        raise InputError("number too large", source=src, field=where, value=v) from None
    if not math.isfinite(f):
        raise InputError("must be a finite number", source=src, field=where, value=v)
    return f


def _int_in(v: Any, lo: int, hi: int, src: str, where: str, what: str) -> int:
    if not lo <= v <= hi:
        raise InputError(f"{what} must be in {lo}..{hi}", source=src, field=where, value=v)
    return int(v)


def parse_plan_text(text: str, source: str = "<string>"
                    ) -> tuple[tuple[MissionItem, ...], Home | None, int]:
    """The mission items, planned home and ``firmwareType`` of ``.plan`` text.

    ``null`` params (QGroundControl's NaN) are read as 0. Only ``SimpleItem`` items are supported
    (a ``ComplexItem`` such as a survey is refused with a clear error). A ``.plan`` has no
    ``current`` flag: the first item is marked current, as QGroundControl and MAVSDK upload it.

    Raises
    ------
    InputError
        Not JSON, not a Plan file, or a missing, badly typed or out-of-range field (named by its path).
    """
    data = parse_json(text, source)
    if not isinstance(data, Mapping):
        raise InputError("a .plan file must be a JSON object", source=source)
    if data.get("fileType") != "Plan":
        raise InputError("not a QGroundControl plan", source=source, field="fileType",
                         value=data.get("fileType"))
    mission = _need(data, "mission", Mapping, source, "")
    firmware = _int_in(_need(mission, "firmwareType", int, source, "mission"), 0, 255, source,
                       "mission.firmwareType", "firmwareType")
    raw_items = _need(mission, "items", list, source, "mission")
    if len(raw_items) > MAX_ITEMS:
        raise InputError(f"more than {MAX_ITEMS} items", source=source, field="mission.items", value=len(raw_items))
    home: Home | None = None
    if "plannedHomePosition" in mission and mission["plannedHomePosition"] is not None:
        h = _need(mission, "plannedHomePosition", list, source, "mission")
        if len(h) != 3:
            raise InputError("must be [lat, lon, alt]", source=source, field="mission.plannedHomePosition", value=h)
        lat, lon, alt = (_number(v, source, f"mission.plannedHomePosition[{i}]") for i, v in enumerate(h))
        home = (lat, lon, alt)
    items: list[MissionItem] = []
    for i, it in enumerate(raw_items):
        where = f"mission.items[{i}]"
        if not isinstance(it, Mapping):
            raise InputError("must be an object", source=source, field=where, value=it)
        kind = it.get("type")
        if kind != "SimpleItem":
            raise InputError("only SimpleItem items are supported", source=source, field=f"{where}.type",
                             value=kind)
        params = _need(it, "params", list, source, where)
        if len(params) != 7:
            raise InputError("params must hold 7 values", source=source, field=f"{where}.params", value=params)
        p = [_number(v, source, f"{where}.params[{j}]") for j, v in enumerate(params)]
        command = _int_in(_need(it, "command", int, source, where), 0, 65535, source, f"{where}.command", "command")
        frame = _int_in(_need(it, "frame", int, source, where), 0, 255, source, f"{where}.frame", "frame")
        auto = _need(it, "autoContinue", bool, source, where)
        items.append(MissionItem(seq=0, command=command, frame=frame, param1=p[0], param2=p[1],
                                 param3=p[2], param4=p[3], lat_deg=p[4], lon_deg=p[5], alt_m=p[6],
                                 autocontinue=int(auto), current=int(i == 0)))
    return renumber(items), home, firmware


def parse_plan(text: str, source: str = "<string>") -> tuple[MissionItem, ...]:
    """QGC WPL-style rows of ``.plan`` text: for ArduPilot files home is put back at seq 0.

    Raises
    ------
    InputError
        As :func:`parse_plan_text`; an ArduPilot plan without ``plannedHomePosition``.
    """
    items, home, firmware = parse_plan_text(text, source)
    if firmware == ARDUPILOT.plan_firmware_type:
        if home is None:
            raise InputError("missing field", source=source, field="mission.plannedHomePosition")
        return renumber([home_item(*home), *(replace(it, current=0) for it in items)])
    return items


def read_plan(path: str | os.PathLike[str]) -> tuple[MissionItem, ...]:
    """Read a ``.plan`` file as QGC WPL-style rows (see :func:`parse_plan`)."""
    return parse_plan(read_text(path, max_bytes=MAX_JSON_BYTES), source=str(path))


__all__ = ["ALTITUDE_MODE_RELATIVE", "format_plan", "mission_plan_dict", "parse_plan", "parse_plan_text",
           "plan_dict", "plan_text", "read_plan", "write_plan"]
