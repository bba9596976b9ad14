"""Mission items on the wire: :class:`MissionItem` <-> the fields of ``MISSION_ITEM_INT``.

The one place that knows how a mission item is encoded for MAVLink (used by the ground station
in :mod:`lrta_mav.uplink`, by the vehicle-side mock in :mod:`lrta_mav.mock` and by the autopilot
storage models in :mod:`lrta_mav.autopilots`):

* ``x``/``y`` are degrees * 1e7 as ``int32``, **rounded** (truncation would be off by 1e-7 deg in
  about 6 % of values);
* ``param1..4`` and ``z`` are ``float32``: a value is first checked to be finite and within the
  float32 range (a Python float beyond +-3.4028235e38 cannot be packed at all);
* ``seq``/``command`` are ``uint16``, ``frame``/``current``/``autocontinue`` ``uint8``.

:func:`encode_items` does all of that for a whole list **before anything is sent**, so that a value
that does not fit is a clear :class:`~lrta_mav.errors.InputError` naming the item and the field,
never an exception in the middle of a transfer.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.errors import InputError
from lrta_mav.items import MissionItem, command_name

#: Largest finite float32 [-].
FLOAT32_MAX = float(np.finfo(np.float32).max)
INT32_MIN, INT32_MAX = -(2 ** 31), 2 ** 31 - 1
MISSION_TYPE = mavlink.MAV_MISSION_TYPE_MISSION


def deg_to_e7(deg: float) -> int:
    """Degrees to the ``int32`` degE7 of ``MISSION_ITEM_INT``, rounded (never truncated)."""
    return int(round(deg * 1e7))


def f32(x: float) -> float:
    """``x`` as the float32 value a MAVLink ``float`` field carries (must be in float32 range)."""
    return float(np.float32(x))


@dataclass(frozen=True)
class WireItem:
    """The ``MISSION_ITEM_INT`` fields of one item (without target ids), exactly as sent.

    Attributes
    ----------
    seq, frame, command, current, autocontinue : int
        As on the wire.
    param1, param2, param3, param4, z : float
        float32 values (held as Python floats that are exactly representable in float32).
    x, y : int
        Latitude / longitude [degE7].
    """

    seq: int
    frame: int
    command: int
    current: int
    autocontinue: int
    param1: float
    param2: float
    param3: float
    param4: float
    x: int
    y: int
    z: float

    def fields(self) -> dict[str, Any]:
        """Keyword arguments of ``mission_item_int_encode`` (after the two target ids)."""
        return {"seq": self.seq, "frame": self.frame, "command": self.command, "current": self.current,
                "autocontinue": self.autocontinue, "param1": self.param1, "param2": self.param2,
                "param3": self.param3, "param4": self.param4, "x": self.x, "y": self.y, "z": self.z,
                "mission_type": MISSION_TYPE}

    def item(self) -> MissionItem:
        """The :class:`MissionItem` this wire item stands for (lat/lon from degE7)."""
        return MissionItem(seq=self.seq, command=self.command, frame=self.frame, param1=self.param1,
                           param2=self.param2, param3=self.param3, param4=self.param4,
                           lat_deg=self.x / 1e7, lon_deg=self.y / 1e7, alt_m=self.z,
                           current=self.current, autocontinue=self.autocontinue)


def _float_field(v: float, where: str, name: str, source: str) -> float:
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        raise InputError("not a finite number", source=source, field=f"{where}.{name}", value=v)
    if abs(v) > FLOAT32_MAX:
        raise InputError(f"outside the float32 range of MAVLink (|x| <= {FLOAT32_MAX:.7g})", source=source,
                         field=f"{where}.{name}", value=v)
    return f32(v)


def _int_field(v: int, lo: int, hi: int, where: str, name: str, source: str, what: str) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= int(v) <= hi:
        raise InputError(f"{what} must be an integer in {lo}..{hi}", source=source, field=f"{where}.{name}",
                         value=v)
    return int(v)


def encode_item(item: MissionItem, *, source: str = "mission", index: int | None = None) -> WireItem:
    """Encode and range-check one item.

    Raises
    ------
    InputError
        A field that does not fit its MAVLink type (named ``item N.field``).
    """
    where = f"item {item.seq if index is None else index}"
    for name in ("lat_deg", "lon_deg"):
        v = getattr(item, name)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            raise InputError("not a finite number", source=source, field=f"{where}.{name}", value=v)
    if abs(item.lat_deg) > 90.0:
        raise InputError("latitude outside -90..90 deg", source=source, field=f"{where}.lat_deg", value=item.lat_deg)
    if abs(item.lon_deg) > 180.0:
        raise InputError("longitude outside -180..180 deg", source=source, field=f"{where}.lon_deg",
                         value=item.lon_deg)
    x, y = deg_to_e7(item.lat_deg), deg_to_e7(item.lon_deg)
    for name, v in (("lat_deg", x), ("lon_deg", y)):
        if not INT32_MIN <= v <= INT32_MAX:  # pragma: no cover - excluded by the degree ranges
            raise InputError("does not fit int32 degE7", source=source, field=f"{where}.{name}", value=v)
    return WireItem(
        seq=_int_field(item.seq, 0, 65535, where, "seq", source, "seq"),
        frame=_int_field(item.frame, 0, 255, where, "frame", source, "frame id"),
        command=_int_field(item.command, 0, 65535, where, "command", source, "command id"),
        current=_int_field(item.current, 0, 1, where, "current", source, "current"),
        autocontinue=_int_field(item.autocontinue, 0, 1, where, "autocontinue", source, "autocontinue"),
        param1=_float_field(item.param1, where, "param1", source),
        param2=_float_field(item.param2, where, "param2", source),
        param3=_float_field(item.param3, where, "param3", source),
        param4=_float_field(item.param4, where, "param4", source),
        x=x, y=y, z=_float_field(item.alt_m, where, "alt_m", source))


def encode_items(items: Sequence[MissionItem], *, source: str = "mission",
                 allow_empty: bool = False) -> tuple[WireItem, ...]:
    """Encode and check a whole mission before anything is sent (as MAVSDK checks its list).

    Raises
    ------
    InputError
        Empty list (unless ``allow_empty``), more than 65535 items, ``seq`` not 0, 1, 2, ..., more
        than one current item, or any field that does not fit its MAVLink type.
    """
    if not items and not allow_empty:
        raise InputError("mission has no items (use 'lrta-mav clear' to clear a vehicle)", source=source)
    if len(items) > 65535:
        raise InputError("too many items for MAVLink (max 65535)", source=source, value=len(items))
    out = []
    for i, it in enumerate(items):
        if it.seq != i:
            raise InputError(f"seq must be {i} (items numbered 0, 1, 2, ... without gaps)", source=source,
                             field=f"item {i}.seq", value=it.seq)
        out.append(encode_item(it, source=source, index=i))
    currents = [w.seq for w in out if w.current]
    if len(currents) > 1:
        raise InputError("more than one item is marked current", source=source,
                         field=f"item {currents[1]}.current", value=1)
    return tuple(out)


def decode_item(msg: Any) -> WireItem:
    """The wire fields of a received ``MISSION_ITEM_INT`` (or deprecated float ``MISSION_ITEM``)."""
    if msg.get_type() == "MISSION_ITEM_INT":
        x, y = int(msg.x), int(msg.y)
    else:
        x, y = deg_to_e7(float(msg.x)), deg_to_e7(float(msg.y))
    return WireItem(seq=int(msg.seq), frame=int(msg.frame), command=int(msg.command),
                    current=int(msg.current), autocontinue=int(msg.autocontinue),
                    param1=float(msg.param1), param2=float(msg.param2), param3=float(msg.param3),
                    param4=float(msg.param4), x=x, y=y, z=float(msg.z))


def item_from_msg(msg: Any) -> MissionItem:
    """A :class:`MissionItem` from a received ``MISSION_ITEM_INT`` / ``MISSION_ITEM``."""
    return decode_item(msg).item()


def wire_of(item: MissionItem) -> WireItem:
    """``item`` as it would travel (no range checks: for comparing items already known to fit)."""
    return WireItem(seq=int(item.seq), frame=int(item.frame), command=int(item.command),
                    current=int(item.current), autocontinue=int(item.autocontinue),
                    param1=f32(item.param1), param2=f32(item.param2), param3=f32(item.param3),
                    param4=f32(item.param4), x=deg_to_e7(item.lat_deg), y=deg_to_e7(item.lon_deg),
                    z=f32(item.alt_m))


def describe(w: WireItem | MissionItem) -> str:
    """Short text of an item for messages: ``item 5 NAV_WAYPOINT``."""
    return f"item {w.seq} {command_name(w.command)}"


__all__ = ["FLOAT32_MAX", "MISSION_TYPE", "WireItem", "decode_item", "deg_to_e7", "describe", "encode_item",
           "encode_items", "f32", "item_from_msg", "wire_of"]
