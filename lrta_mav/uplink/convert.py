"""MissionItem <-> MAVLink ``MISSION_ITEM_INT`` fields, and the pre-flight check of a local list."""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from typing import Any

from lrta_mav.errors import InputError
from lrta_mav.items import MissionItem

MAV_MISSION_TYPE_MISSION = 0


def deg_to_e7(deg: float) -> int:
    """Degrees to the ``int32`` degE7 of ``MISSION_ITEM_INT``, rounded (never truncated)."""
    return int(round(deg * 1e7))


def f32(x: float) -> float:
    """``x`` as the float32 value a MAVLink ``float`` field carries."""
    return float(struct.unpack("<f", struct.pack("<f", float(x)))[0])


def item_fields(item: MissionItem) -> dict[str, Any]:
    """The ``MISSION_ITEM_INT`` fields (without target ids) of ``item``."""
    return {
        "seq": int(item.seq), "frame": int(item.frame), "command": int(item.command),
        "current": int(item.current), "autocontinue": int(item.autocontinue),
        "param1": float(item.param1), "param2": float(item.param2),
        "param3": float(item.param3), "param4": float(item.param4),
        "x": deg_to_e7(item.lat_deg), "y": deg_to_e7(item.lon_deg), "z": float(item.alt_m),
        "mission_type": MAV_MISSION_TYPE_MISSION,
    }


def item_from_msg(msg: Any) -> MissionItem:
    """A :class:`MissionItem` from a received ``MISSION_ITEM_INT`` (or deprecated ``MISSION_ITEM``)."""
    if msg.get_type() == "MISSION_ITEM_INT":
        lat, lon = msg.x / 1e7, msg.y / 1e7
    else:
        lat, lon = float(msg.x), float(msg.y)
    return MissionItem(seq=int(msg.seq), command=int(msg.command), frame=int(msg.frame),
                       param1=float(msg.param1), param2=float(msg.param2), param3=float(msg.param3),
                       param4=float(msg.param4), lat_deg=lat, lon_deg=lon, alt_m=float(msg.z),
                       current=int(msg.current), autocontinue=int(msg.autocontinue))


def check_items(items: Sequence[MissionItem], source: str = "mission") -> None:
    """Reject a bad local list before anything is sent (as MAVSDK does).

    Raises
    ------
    InputError
        Empty list, ``seq`` not 0, 1, 2, ..., more than one current item, a non-finite number,
        latitude outside +-90 deg, longitude outside +-180 deg, or an id that does not fit its
        MAVLink field.
    """
    if not items:
        raise InputError("mission has no items (use 'lrta-mav clear' to clear a vehicle)",
                         source=source)
    if len(items) > 65535:
        raise InputError("too many items for MAVLink (max 65535)", source=source, value=len(items))
    for i, it in enumerate(items):
        where = f"item {i}"
        if it.seq != i:
            raise InputError(f"seq must be {i} (items numbered 0, 1, 2, ... without gaps)",
                             source=source, field=f"{where}.seq", value=it.seq)
        for name in ("param1", "param2", "param3", "param4", "lat_deg", "lon_deg", "alt_m"):
            v = getattr(it, name)
            if not math.isfinite(v):
                raise InputError("not a finite number", source=source, field=f"{where}.{name}", value=v)
        if abs(it.lat_deg) > 90.0:
            raise InputError("latitude outside -90..90 deg", source=source,
                             field=f"{where}.lat_deg", value=it.lat_deg)
        if abs(it.lon_deg) > 180.0:
            raise InputError("longitude outside -180..180 deg", source=source,
                             field=f"{where}.lon_deg", value=it.lon_deg)
        if not 0 <= it.command <= 65535:
            raise InputError("command id outside 0..65535", source=source,
                             field=f"{where}.command", value=it.command)
        if not 0 <= it.frame <= 255:
            raise InputError("frame id outside 0..255", source=source,
                             field=f"{where}.frame", value=it.frame)
        if it.current not in (0, 1) or it.autocontinue not in (0, 1):
            raise InputError("current and autocontinue must be 0 or 1", source=source, field=where,
                             value=(it.current, it.autocontinue))
    currents = [it.seq for it in items if it.current]
    if len(currents) > 1:
        raise InputError("more than one item is marked current", source=source,
                         field=f"item {currents[1]}.current", value=1)
