"""QGroundControl ``.plan`` (JSON) writer and reader.

Layout (MAVLink file-format page / QGroundControl): ``{fileType: "Plan", version: 1,
groundStation, mission: {version: 2, firmwareType, vehicleType, cruiseSpeed, hoverSpeed,
plannedHomePosition: [lat, lon, amsl], items: [SimpleItem ...]}, geoFence: {version: 2,
circles: [], polygons: []}, rallyPoints: {version: 2, points: []}}``; each SimpleItem holds
``type, command, frame, params[7], autoContinue, doJumpId`` (plus ``Altitude``,
``AltitudeMode`` and ``AMSLAltAboveTerrain`` that QGroundControl writes).

Home: a ``.plan`` never lists home among its items; it is ``plannedHomePosition``. For
ArduPilot (``firmwareType`` 3) the writer takes home from item 0 and the reader puts it back
at seq 0, so ``.waypoints`` -> ``.plan`` -> items is lossless. For PX4 (12) the items are
written as they are and ``plannedHomePosition`` is given separately.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from lrta_mav.docload import MAX_JSON_BYTES, parse_json
from lrta_mav.errors import InputError
from lrta_mav.fsutil import read_text, write_atomic
from lrta_mav.items import MAV_FRAME_GLOBAL, MissionItem, renumber

MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_AUTOPILOT_PX4 = 12
MAV_TYPE_FIXED_WING = 1
#: QGroundControl AltitudeMode: 1 = relative to home.
ALTITUDE_MODE_RELATIVE = 1
FIRMWARE_TYPES = {"ardupilot": MAV_AUTOPILOT_ARDUPILOTMEGA, "px4": MAV_AUTOPILOT_PX4}


def plan_dict(items: Sequence[MissionItem], *, autopilot: str = "ardupilot", cruise_speed_m_s: float = 15.0,
              home: tuple[float, float, float] | None = None, hover_speed_m_s: float = 5.0
              ) -> dict[str, Any]:
    """The ``.plan`` JSON object for ``items``.

    Parameters
    ----------
    items : sequence of MissionItem
        For ArduPilot, item 0 is home (it becomes ``plannedHomePosition``).
    autopilot : str
        ``ardupilot`` or ``px4``.
    cruise_speed_m_s, hover_speed_m_s : float
        Speeds QGroundControl shows [m/s].
    home : (lat_deg, lon_deg, alt_amsl_m), optional
        Planned home; required for PX4, taken from item 0 for ArduPilot when not given.
    """
    if autopilot not in FIRMWARE_TYPES:
        raise InputError("autopilot must be ardupilot or px4", field="autopilot", value=autopilot)
    items = list(items)
    if autopilot == "ardupilot":
        if not items:
            raise InputError("an ArduPilot mission needs the home item at seq 0", field="items")
        h = items[0]
        if home is None:
            home = (h.lat_deg, h.lon_deg, h.alt_m)
        body = items[1:]
    else:
        body = items
        if home is None:
            raise InputError("a PX4 .plan needs a planned home position", field="home")
    out = []
    for jump_id, it in enumerate(body, start=1):
        params = [it.param1, it.param2, it.param3, it.param4, it.lat_deg, it.lon_deg, it.alt_m]
        for v in params:
            if not math.isfinite(v):
                raise InputError("non-finite value in mission item", field=f"item {it.seq}", value=v)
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
            "firmwareType": FIRMWARE_TYPES[autopilot],
            "vehicleType": MAV_TYPE_FIXED_WING,
            "cruiseSpeed": cruise_speed_m_s,
            "hoverSpeed": hover_speed_m_s,
            "plannedHomePosition": [home[0], home[1], home[2]],
            "items": out,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": []},
        "rallyPoints": {"version": 2, "points": []},
    }


def format_plan(items: Sequence[MissionItem], **kw: Any) -> str:
    """``.plan`` text (see :func:`plan_dict` for the keywords)."""
    return json.dumps(plan_dict(items, **kw), indent=4) + "\n"


def write_plan(path: str | os.PathLike[str], items: Sequence[MissionItem], **kw: Any) -> None:
    """Write a ``.plan`` file atomically (see :func:`plan_dict` for the keywords)."""
    write_atomic(path, format_plan(items, **kw))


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
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise InputError("must be a finite number", source=src, field=where, value=v)
    return float(v)


def parse_plan(text: str, source: str = "<string>") -> tuple[MissionItem, ...]:
    """Mission items of a ``.plan`` text; for ArduPilot files home is put back at seq 0.

    ``null`` params (QGroundControl's NaN) are read as 0. Only ``SimpleItem`` items are
    supported (a ``ComplexItem`` such as a survey is refused with a clear error).

    Raises
    ------
    InputError
        Not JSON, not a Plan file, or a missing or badly typed field (named by its path).
    """
    data = parse_json(text, source)
    if not isinstance(data, Mapping):
        raise InputError("a .plan file must be a JSON object", source=source)
    if data.get("fileType") != "Plan":
        raise InputError("not a QGroundControl plan", source=source, field="fileType",
                         value=data.get("fileType"))
    mission = _need(data, "mission", Mapping, source, "")
    firmware = _need(mission, "firmwareType", int, source, "mission")
    raw_items = _need(mission, "items", list, source, "mission")
    items: list[MissionItem] = []
    if firmware == MAV_AUTOPILOT_ARDUPILOTMEGA:
        home = _need(mission, "plannedHomePosition", list, source, "mission")
        if len(home) != 3:
            raise InputError("must be [lat, lon, alt]", source=source,
                             field="mission.plannedHomePosition", value=home)
        lat, lon, alt = (_number(v, source, f"mission.plannedHomePosition[{i}]") for i, v in enumerate(home))
        items.append(MissionItem(seq=0, command=16, frame=MAV_FRAME_GLOBAL, lat_deg=lat, lon_deg=lon,
                                 alt_m=alt, current=1))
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
            raise InputError("params must hold 7 values", source=source, field=f"{where}.params",
                             value=params)
        p = [_number(v, source, f"{where}.params[{j}]") for j, v in enumerate(params)]
        command = _need(it, "command", int, source, where)
        frame = _need(it, "frame", int, source, where)
        auto = _need(it, "autoContinue", bool, source, where)
        items.append(MissionItem(seq=0, command=command, frame=frame, param1=p[0], param2=p[1],
                                 param3=p[2], param4=p[3], lat_deg=p[4], lon_deg=p[5], alt_m=p[6],
                                 autocontinue=int(auto)))
    return renumber(items)


def read_plan(path: str | os.PathLike[str]) -> tuple[MissionItem, ...]:
    """Read a ``.plan`` file (see :func:`parse_plan`); errors name the file and field."""
    return parse_plan(read_text(path, max_bytes=MAX_JSON_BYTES), source=str(path))
