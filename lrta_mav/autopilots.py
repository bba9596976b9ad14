"""Autopilot profiles: what ArduPilot, PX4 and a generic MAVLink vehicle do with a mission.

The one home of every autopilot convention the project relies on (ground station, file formats,
mission generation and the vehicle-side mock all use these profiles):

* the ``HEARTBEAT.autopilot`` code (``MAV_AUTOPILOT``) and how a profile is chosen from it;
* the QGroundControl ``.plan`` ``firmwareType`` / ``vehicleType`` codes;
* whether the vehicle keeps **home at seq 0** (ArduPilot) or not (PX4, generic);
* how the vehicle behaves in a transfer (which request message it sends, whether it checks the
  seq of every item, whether a failed upload leaves the items received so far in place, whether a
  new ``MISSION_COUNT`` from the same ground station restarts an open upload);
* **what the vehicle stores** and therefore what it reads back: :meth:`Profile.stored` maps a
  sent item to the item the vehicle will return, and :func:`compare` compares a read-back in
  that stored space, so that a mission verifies exactly when the vehicle holds what it was sent
  (anything the model does not explain is still a difference).

ArduPilot's storage model follows ``AP_Mission::mavlink_int_to_mission_cmd``,
``AP_Mission::mission_cmd_to_mavlink_int`` and ``AP_Mission::stored_in_location`` (ArduPilot
``libraries/AP_Mission/AP_Mission.cpp``, 2023-2024 master, the generation of the ArduPlane 4.6
SITL the project is tested against): each command is stored in 15 bytes -- commands with a
position keep latitude/longitude as int32 degE7, the altitude as int24 **centimetres** (the float
altitude times 100, truncated) and only a relative/absolute/terrain flag instead of the frame;
commands without a position keep no frame at all (read back as frame 0) and no x/y/z; the
parameters are packed per command into integers of 8 or 16 bits or float32 (for example
``NAV_LOITER_UNLIM`` keeps its radius as a whole number of metres, ``NAV_WAYPOINT`` on ArduPlane
keeps only param2/param3 as whole metres up to 255, ``IMAGE_START_CAPTURE`` keeps param1 as uint8
and param3/param4 as uint16). Item 0 is always read back as the vehicle's current home (frame 0,
``current`` 0), whatever was uploaded there, and ``autocontinue`` is always 1. Those behaviours
were confirmed on ArduPlane 4.6 SITL (``sitl_fixtures/protocol/``, and ``tests/sitl``).

PX4's model follows ``MavlinkMissionManager::parse_mavlink_mission_item`` /
``format_mavlink_mission_item`` (PX4 ``src/modules/mavlink/mavlink_mission.cpp``): items with a
global frame are read back with the ``_INT`` frame (5 or 6) and lat/lon converted through double
degrees (truncated to degE7), items in ``MAV_FRAME_MISSION`` keep their seven parameters. It is
modelled from the source only (no PX4 was available to test against); a vehicle that differs from
the model fails verification and gets its old mission back, it is never reported as verified.

The generic profile (any other ``MAV_AUTOPILOT``, e.g. MAVSDK's vehicle-side ``MissionRawServer``)
stores every field exactly as sent.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.items import MissionItem, command_name, frame_name, is_home_row
from lrta_mav.wire import WireItem, wire_of

ARDUPILOT_NAME, PX4_NAME, GENERIC_NAME = "ardupilot", "px4", "generic"


@dataclass(frozen=True)
class Stored:
    """What a vehicle keeps of one item.

    Attributes
    ----------
    item : WireItem
        The item the vehicle will read back.
    notes : tuple of str
        Every field the vehicle changes, in words (``param3 120.37 -> 120: stored as whole metres``).
    problems : tuple of str
        Values the vehicle cannot store at all (refuse before uploading).
    """

    item: WireItem
    notes: tuple[str, ...] = ()
    problems: tuple[str, ...] = ()


#: store(wire_item, mav_type) -> Stored
StoreFn = Callable[[WireItem, int], Stored]


@dataclass(frozen=True)
class Profile:
    """One autopilot family (see the module docstring).

    Attributes
    ----------
    name : str
        ``ardupilot``, ``px4`` or ``generic``.
    label : str
        Name for messages (``ArduPilot``).
    mav_autopilot : int
        ``HEARTBEAT.autopilot`` (``MAV_AUTOPILOT``) of this family (generic: ``MAV_AUTOPILOT_GENERIC``).
    plan_firmware_type : int
        QGroundControl ``.plan`` ``mission.firmwareType``.
    home_at_seq0 : bool
        The vehicle keeps home as mission item 0 and overwrites whatever is uploaded there.
    request_message : str
        The message the vehicle requests upload items with.
    checks_item_seq : bool
        An upload item with an unexpected seq is refused or ignored (so a ground station may send
        an item again after a timeout without corrupting the mission).
    writes_in_place : bool
        Items are stored as they arrive: a failed upload leaves a mixed mission.
    restarts_on_count : bool
        A new ``MISSION_COUNT`` from the same ground station restarts an open upload at once.
    tolerates_current : bool
        The ``current`` flag read back is the vehicle's execution state, not stored content (a
        difference is reported as a normalisation; QGroundControl's ``.plan`` does not store it either).
    guidance_params : dict
        Mission-file guidance field -> this autopilot's parameter name (``wp_radius_m`` -> ``WP_RADIUS``).
    default_params : dict
        Firmware defaults of those parameters (what the mock starts with).
    store : callable
        The storage model (:meth:`stored`).
    """

    name: str
    label: str
    mav_autopilot: int
    plan_firmware_type: int
    home_at_seq0: bool
    request_message: str
    checks_item_seq: bool
    writes_in_place: bool
    restarts_on_count: bool
    tolerates_current: bool
    guidance_params: Mapping[str, str] = field(default_factory=dict, compare=False)
    default_params: Mapping[str, float] = field(default_factory=dict, compare=False)
    store: StoreFn = field(repr=False, compare=False, default=lambda w, t: Stored(w))
    send: Callable[[WireItem], WireItem] = field(repr=False, compare=False, default=lambda w: w)

    def stored(self, item: WireItem | MissionItem, mav_type: int = mavlink.MAV_TYPE_FIXED_WING) -> Stored:
        """What this vehicle keeps of ``item`` (a vehicle of ``HEARTBEAT.type`` ``mav_type``)."""
        w = item if isinstance(item, WireItem) else wire_of(item)
        return self.store(w, mav_type)

    def to_send(self, items: Sequence[WireItem]) -> tuple[WireItem, ...]:
        """The wire items to send this vehicle so that it stores what ``items`` say (see
        :func:`ardupilot_send_z`; identity for other profiles)."""
        return tuple(self.send(w) for w in items)

    def readback(self, items: Sequence[MissionItem], *, home: tuple[float, float, float] | None = None,
                 mav_type: int = mavlink.MAV_TYPE_FIXED_WING) -> tuple[MissionItem, ...]:
        """``items`` as this vehicle would return them on download (home at 0 replaced by ``home``)."""
        out = []
        for it in items:
            if self.home_at_seq0 and it.seq == 0:
                lat, lon, alt = home if home is not None else (it.lat_deg, it.lon_deg, it.alt_m)
                out.append(home_item(lat, lon, alt, current=0))
                continue
            out.append(self.stored(it, mav_type).item.item())
        return tuple(out)


# --------------------------------------------------------------------------- numeric helpers
_F32 = np.float32


def _f32(x: float) -> float:
    return float(_F32(x))


def _trunc_unsigned(v: float, bits: int) -> int | None:
    """C conversion of a float to an unsigned integer of ``bits`` bits (None: not representable)."""
    if not math.isfinite(v) or v <= -1.0 or v >= 2.0 ** bits:
        return None
    return max(int(math.trunc(v)), 0)


def _trunc_signed(v: float, bits: int) -> int | None:
    lim = 2.0 ** (bits - 1)
    if not math.isfinite(v) or v <= -lim - 1.0 or v >= lim:
        return None
    return int(math.trunc(v))


class _Builder:
    """Collects the stored fields and the notes of one item."""

    def __init__(self, w: WireItem, who: str) -> None:
        self.w = w
        self.who = who
        self.vals: dict[str, float | int] = {"param1": 0.0, "param2": 0.0, "param3": 0.0, "param4": 0.0,
                                             "x": 0, "y": 0, "z": 0.0, "frame": 0, "autocontinue": w.autocontinue,
                                             "current": w.current}
        self.notes: list[str] = []
        self.problems: list[str] = []

    def keep(self, *names: str) -> None:
        for n in names:
            self.vals[n] = getattr(self.w, n)

    def set(self, name: str, value: float | int) -> None:
        self.vals[name] = value

    def unsigned(self, name: str, bits: int, *, cap: int | None = None, absolute: bool = False) -> int:
        v = float(getattr(self.w, name))
        src = abs(v) if absolute else v
        n = _trunc_unsigned(src, bits)
        if n is None:
            self.problems.append(f"{name} {v:g} does not fit the uint{bits} {self.who} stores it in "
                                 f"(0..{2 ** bits - 1})")
            n = 0
        if cap is not None and n > cap:
            self.notes.append(f"{name} {v:g} -> {cap}: {self.who} keeps at most {cap}")
            n = cap
        elif float(n) != src:
            shown = -n if (absolute and v < 0) else n
            self.notes.append(f"{name} {v:g} -> {shown}: {self.who} stores it as a whole number (uint{bits})")
        self.vals[name] = float(n)
        return n

    def signed(self, name: str, bits: int) -> int:
        v = float(getattr(self.w, name))
        n = _trunc_signed(v, bits)
        if n is None:
            self.problems.append(f"{name} {v:g} does not fit the int{bits} {self.who} stores it in")
            n = 0
        elif float(n) != v:
            self.notes.append(f"{name} {v:g} -> {n}: {self.who} stores it as a whole number (int{bits})")
        self.vals[name] = float(n)
        return n

    def done(self) -> Stored:
        w = self.w
        new = replace(w, **{k: v for k, v in self.vals.items()})  # type: ignore[arg-type]
        notes = list(self.notes)
        for name in ("frame", "param1", "param2", "param3", "param4", "x", "y", "z", "autocontinue"):
            a, b = getattr(w, name), getattr(new, name)
            if a != b and not any(n.startswith(f"{name} ") for n in notes):
                notes.append(f"{name} {a:g} -> {b:g}: {self._why(name)}")
        return Stored(new, tuple(notes), tuple(self.problems))

    def _why(self, name: str) -> str:
        if name == "frame":
            if not self.positional:
                return f"{self.who} stores no frame for a command without a position"
            if self.who == "PX4":
                return "PX4 reads positions back in the _INT frame"
            return f"{self.who} keeps only relative/absolute/terrain altitude"
        if name in ("x", "y", "z") and not self.positional:
            return f"{self.who} stores no position for this command"
        if name == "z":
            return f"{self.who} stores the altitude in whole centimetres"
        if name == "autocontinue":
            return f"{self.who} does not store autocontinue (always 1)"
        return f"{self.who} stores it only as a sign / flag, or not at all, for this command"

    positional = False


# --------------------------------------------------------------------------- ArduPilot
#: Commands ArduPilot stores with a location (``AP_Mission::stored_in_location``).
ARDUPILOT_LOCATION_COMMANDS = frozenset({
    mavlink.MAV_CMD_NAV_WAYPOINT, mavlink.MAV_CMD_NAV_LOITER_UNLIM, mavlink.MAV_CMD_NAV_LOITER_TURNS,
    mavlink.MAV_CMD_NAV_LOITER_TIME, mavlink.MAV_CMD_NAV_LAND, mavlink.MAV_CMD_NAV_TAKEOFF,
    mavlink.MAV_CMD_NAV_CONTINUE_AND_CHANGE_ALT, mavlink.MAV_CMD_NAV_LOITER_TO_ALT,
    mavlink.MAV_CMD_NAV_SPLINE_WAYPOINT, mavlink.MAV_CMD_NAV_GUIDED_ENABLE, mavlink.MAV_CMD_DO_SET_HOME,
    mavlink.MAV_CMD_DO_LAND_START, mavlink.MAV_CMD_DO_GO_AROUND, mavlink.MAV_CMD_DO_SET_ROI,
    mavlink.MAV_CMD_NAV_VTOL_TAKEOFF, mavlink.MAV_CMD_NAV_VTOL_LAND, mavlink.MAV_CMD_NAV_PAYLOAD_PLACE,
})
#: Frames ArduPilot accepts for a command with a location, and the frame it reads back.
ARDUPILOT_FRAMES = {
    mavlink.MAV_FRAME_GLOBAL: mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_MISSION: mavlink.MAV_FRAME_GLOBAL,
    mavlink.MAV_FRAME_GLOBAL_INT: mavlink.MAV_FRAME_GLOBAL,
    mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
    mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
    mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT: mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT,
    mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT: mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT,
}
#: ``LOCATION_ALT_MAX_M``: the int24 centimetre altitude limit [m].
ARDUPILOT_ALT_MAX_M = 83000.0
#: Largest acceptance / pass radius ArduPlane stores for NAV_WAYPOINT (one byte each) [m].
ARDUPLANE_MAX_WP_RADIUS_M = 255


def _ardupilot_alt(z: float) -> tuple[int, float]:
    """ArduPilot's int24 centimetre altitude of ``z`` and the float32 metres it reads back."""
    cm = int(math.trunc(float(_F32(z) * _F32(100.0))))
    return cm, float(_F32(_F32(cm) * _F32(0.01)))


def ardupilot_send_z(z: float) -> float:
    """The float32 altitude to send so that ArduPilot stores ``z`` rounded to the nearest centimetre.

    ArduPilot truncates ``z * 100`` (float32) to an integer, and reads the centimetres back as
    ``cm * 0.01`` (float32), which is often a hair below the centimetre: re-uploading a read-back
    altitude as it is would lose a centimetre every round trip. Sending the nearest float32 that
    truncates to the intended centimetre keeps a round trip the identity.
    """
    v = _F32(z)
    scaled = float(v) * 100.0
    target = int(round(scaled))
    for cand in (math.floor(scaled), math.ceil(scaled)):
        if _F32(_F32(cand) * _F32(0.01)) == v:  # z is the read-back value of that centimetre
            target = int(cand)
            break
    if not math.isfinite(float(v)) or abs(float(v)) >= ARDUPILOT_ALT_MAX_M:
        return float(v)
    toward = _F32(np.inf) if target >= 0 else _F32(-np.inf)
    for _ in range(64):
        if int(math.trunc(float(v * _F32(100.0)))) == target:
            return float(v)
        v = np.nextafter(v, toward)
    return float(_F32(z))  # pragma: no cover - 64 float32 steps always reach the centimetre


def _ardupilot_send(w: WireItem) -> WireItem:
    if w.command in ARDUPILOT_LOCATION_COMMANDS and w.seq != 0:
        return replace(w, z=ardupilot_send_z(w.z))
    return w


def _ardupilot_store(w: WireItem, mav_type: int) -> Stored:
    b = _Builder(w, "ArduPilot")
    cmd = w.command
    plane = mav_type == mavlink.MAV_TYPE_FIXED_WING
    b.set("autocontinue", 1)
    b.set("current", 0)
    b.positional = cmd in ARDUPILOT_LOCATION_COMMANDS
    if b.positional:
        frame = ARDUPILOT_FRAMES.get(w.frame)
        if frame is None:
            b.problems.append(f"frame {w.frame} ({frame_name(w.frame)}) is not accepted by ArduPilot for "
                              f"{command_name(cmd)} (MAV_MISSION_UNSUPPORTED_FRAME)")
            frame = w.frame
        b.set("frame", frame)
        b.keep("x", "y")
        if not abs(w.z) < ARDUPILOT_ALT_MAX_M:
            b.problems.append(f"altitude {w.z:g} m is beyond ArduPilot's +-{ARDUPILOT_ALT_MAX_M:g} m")
            b.keep("z")
        else:
            b.set("z", _ardupilot_alt(w.z)[1])
    if cmd == mavlink.MAV_CMD_NAV_WAYPOINT:
        if plane:
            b.unsigned("param2", 16, cap=ARDUPLANE_MAX_WP_RADIUS_M)
            b.unsigned("param3", 16, cap=ARDUPLANE_MAX_WP_RADIUS_M)
        else:
            b.unsigned("param1", 16)
    elif cmd == mavlink.MAV_CMD_NAV_LOITER_UNLIM:
        r = b.unsigned("param3", 16, absolute=True)
        b.set("param3", -float(r) if w.param3 < 0 else float(r))
    elif cmd == mavlink.MAV_CMD_NAV_LOITER_TURNS:
        turns = w.param1
        if 0 < turns < 1:
            stored_t = min(255, int(math.trunc(float(_F32(turns) * _F32(256.0))))) / 256.0
        else:
            stored_t = float(min(255, _trunc_unsigned(turns, 16) or 0))
        radius = abs(w.param3)
        stored_r = float(min(255, int(math.trunc(radius)))) if radius <= 255 else \
            float(min(255, int(math.trunc(radius * 0.1))) * 10)
        b.set("param1", _f32(stored_t))
        b.set("param3", -stored_r if w.param3 < 0 else stored_r)
        b.set("param4", 1.0 if w.param4 > 0 else 0.0)
    elif cmd == mavlink.MAV_CMD_NAV_LOITER_TIME:
        b.unsigned("param1", 16)
        b.set("param3", -1.0 if w.param3 < 0 else 1.0)
        b.set("param4", 1.0 if w.param4 > 0 else 0.0)
    elif cmd == mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH:
        pass
    elif cmd == mavlink.MAV_CMD_NAV_LAND:
        b.unsigned("param1", 16)
        b.set("param4", -1.0 if (not math.isnan(w.param4) and w.param4 < 0) else 1.0)
    elif cmd in (mavlink.MAV_CMD_NAV_TAKEOFF, mavlink.MAV_CMD_NAV_CONTINUE_AND_CHANGE_ALT,
                 mavlink.MAV_CMD_DO_SET_HOME, mavlink.MAV_CMD_DO_SET_ROI, mavlink.MAV_CMD_NAV_GUIDED_ENABLE,
                 mavlink.MAV_CMD_DO_FENCE_ENABLE, mavlink.MAV_CMD_DO_PARACHUTE, mavlink.MAV_CMD_DO_INVERTED_FLIGHT,
                 mavlink.MAV_CMD_DO_AUTOTUNE_ENABLE, mavlink.MAV_CMD_DO_SET_REVERSE,
                 mavlink.MAV_CMD_IMAGE_STOP_CAPTURE, mavlink.MAV_CMD_DO_SET_RESUME_REPEAT_DIST):
        b.unsigned("param1", 16)
    elif cmd == mavlink.MAV_CMD_NAV_LOITER_TO_ALT:
        r = b.unsigned("param2", 16, absolute=True)
        b.set("param2", -float(r) if w.param2 < 0 else float(r))
        b.set("param4", 1.0 if w.param4 > 0 else 0.0)
    elif cmd in (mavlink.MAV_CMD_DO_LAND_START, mavlink.MAV_CMD_DO_GO_AROUND, mavlink.MAV_CMD_NAV_VTOL_TAKEOFF):
        pass
    elif cmd in (mavlink.MAV_CMD_CONDITION_DELAY, mavlink.MAV_CMD_CONDITION_DISTANCE):
        b.keep("param1")
    elif cmd == mavlink.MAV_CMD_DO_JUMP:
        b.unsigned("param1", 16)
        b.signed("param2", 16)
    elif cmd == mavlink.MAV_CMD_DO_CHANGE_SPEED:
        b.unsigned("param1", 8)
        b.keep("param2", "param3")
    elif cmd == mavlink.MAV_CMD_DO_SET_SERVO:
        b.unsigned("param1", 8)
        b.unsigned("param2", 16)
    elif cmd == mavlink.MAV_CMD_DO_SET_RELAY:
        b.unsigned("param1", 8)
        b.unsigned("param2", 8)
    elif cmd == mavlink.MAV_CMD_DO_DIGICAM_CONTROL:
        b.unsigned("param1", 8)
        b.unsigned("param2", 8)
        b.signed("param3", 8)
        b.unsigned("param4", 8)
        b.set("x", max(0, min(255, w.x)))
        b.set("y", max(0, min(255, w.y)))
        if not 0 <= w.x <= 255 or not 0 <= w.y <= 255:
            b.problems.append("x (shooting command) and y (command id) must be 0..255 for ArduPilot")
    elif cmd == mavlink.MAV_CMD_DO_SET_CAM_TRIGG_DIST:
        b.keep("param1")
        b.unsigned("param3", 8)
    elif cmd == mavlink.MAV_CMD_DO_MOUNT_CONTROL:
        b.keep("param1", "param2", "param3")
    elif cmd == mavlink.MAV_CMD_IMAGE_START_CAPTURE:
        b.unsigned("param1", 8)
        b.keep("param2")
        b.unsigned("param3", 16)
        b.unsigned("param4", 16)
    elif cmd == mavlink.MAV_CMD_DO_VTOL_TRANSITION:
        b.unsigned("param1", 8)
    else:
        # not modelled: compared exactly as sent (a vehicle that changes it fails verification)
        return Stored(replace(w, current=0, autocontinue=1),
                      (f"{command_name(cmd)} is not in lrta-mav's ArduPilot storage model: compared as sent",))
    return b.done()


# --------------------------------------------------------------------------- PX4
_PX4_GLOBAL = {mavlink.MAV_FRAME_GLOBAL: mavlink.MAV_FRAME_GLOBAL_INT,
               mavlink.MAV_FRAME_GLOBAL_INT: mavlink.MAV_FRAME_GLOBAL_INT,
               mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
               mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT}


def _px4_yaw(deg: float) -> float:
    rad = float(_F32(deg) * _F32(math.pi / 180.0))
    wrapped = (rad + math.pi) % (2.0 * math.pi) - math.pi
    return _f32(float(_F32(wrapped) * _F32(180.0 / math.pi)))


def _px4_store(w: WireItem, mav_type: int) -> Stored:
    b = _Builder(w, "PX4")
    if w.frame in _PX4_GLOBAL:
        b.positional = True
        b.set("frame", _PX4_GLOBAL[w.frame])
        b.keep("x", "y", "z")
        cmd = w.command
        if cmd == mavlink.MAV_CMD_NAV_WAYPOINT:
            b.keep("param1", "param2")
            b.set("param4", _px4_yaw(w.param4))
        elif cmd == mavlink.MAV_CMD_NAV_LOITER_UNLIM:
            b.keep("param3")
            b.set("param4", _px4_yaw(w.param4))
        elif cmd == mavlink.MAV_CMD_NAV_LOITER_TIME:
            b.keep("param1", "param3")
            b.set("param4", 1.0 if w.param4 > 0 else 0.0)
        elif cmd in (mavlink.MAV_CMD_NAV_LAND, mavlink.MAV_CMD_NAV_VTOL_TAKEOFF, mavlink.MAV_CMD_NAV_VTOL_LAND):
            b.set("param4", _px4_yaw(w.param4))
        elif cmd == mavlink.MAV_CMD_NAV_TAKEOFF:
            b.keep("param1")
            b.set("param4", _px4_yaw(w.param4))
        elif cmd == mavlink.MAV_CMD_NAV_LOITER_TO_ALT:
            b.set("param1", 1.0 if w.param1 > 0 else 0.0)
            b.keep("param2")
            b.set("param4", 1.0 if w.param4 > 0 else 0.0)
        else:
            return Stored(w, (f"{command_name(cmd)} with a position is not in lrta-mav's PX4 model: "
                              "compared as sent",))
        return b.done()
    if w.frame == mavlink.MAV_FRAME_MISSION:
        b.keep("param1", "param2", "param3", "param4", "x", "y", "z", "frame")
        return b.done()
    return Stored(w, (), (f"frame {w.frame} ({frame_name(w.frame)}) is not accepted by PX4 "
                          "(MAV_MISSION_UNSUPPORTED_FRAME)",))


def _generic_store(w: WireItem, mav_type: int) -> Stored:
    return Stored(w)


# --------------------------------------------------------------------------- the profiles
#: Guidance fields of a mission file (``lrta_mav.mission.schema``) in the order they are checked.
#: ArduPilot adds its sideslip controller (``YAW2SRV_*``: the tight radius assumes coordinated turns
#: when the file turns it on) and ``RTL_RADIUS`` (the circle the planned return leads onto).
GUIDANCE_FIELDS = ("navl1_period_s", "navl1_damping", "wp_radius_m", "roll_limit_deg", "airspeed_m_s",
                   "yaw2srv_damp", "yaw2srv_int", "yaw2srv_slip", "rtl_radius_m")
ARDUPILOT_GUIDANCE_PARAMS = {"navl1_period_s": "NAVL1_PERIOD", "navl1_damping": "NAVL1_DAMPING",
                             "wp_radius_m": "WP_RADIUS", "roll_limit_deg": "ROLL_LIMIT_DEG",
                             "airspeed_m_s": "AIRSPEED_CRUISE", "yaw2srv_damp": "YAW2SRV_DAMP",
                             "yaw2srv_int": "YAW2SRV_INT", "yaw2srv_slip": "YAW2SRV_SLIP",
                             "rtl_radius_m": "RTL_RADIUS"}
#: ArduPlane's firmware defaults (AIRSPEED_CRUISE as in SITL's plane.parm; sideslip controller off).
ARDUPLANE_DEFAULT_PARAMS = {"NAVL1_PERIOD": 17.0, "NAVL1_DAMPING": 0.75, "WP_RADIUS": 90.0, "ROLL_LIMIT_DEG": 45.0,
                            "AIRSPEED_CRUISE": 22.0, "YAW2SRV_DAMP": 0.0, "YAW2SRV_INT": 0.0, "YAW2SRV_SLIP": 0.0,
                            "RTL_RADIUS": 0.0}
#: PX4's fixed-wing equivalents (NPFG path following, acceptance radius, roll limit, trim airspeed).
PX4_GUIDANCE_PARAMS = {"navl1_period_s": "NPFG_PERIOD", "navl1_damping": "NPFG_DAMPING", "wp_radius_m": "NAV_ACC_RAD",
                       "roll_limit_deg": "FW_R_LIM", "airspeed_m_s": "FW_AIRSPD_TRIM"}
PX4_DEFAULT_PARAMS = {"NPFG_PERIOD": 10.0, "NPFG_DAMPING": 0.7, "NAV_ACC_RAD": 10.0, "FW_R_LIM": 50.0,
                      "FW_AIRSPD_TRIM": 15.0}

ARDUPILOT = Profile(
    name=ARDUPILOT_NAME, label="ArduPilot", mav_autopilot=mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
    plan_firmware_type=mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, home_at_seq0=True, request_message="MISSION_REQUEST",
    checks_item_seq=True, writes_in_place=True, restarts_on_count=True, tolerates_current=True,
    guidance_params=ARDUPILOT_GUIDANCE_PARAMS, default_params=ARDUPLANE_DEFAULT_PARAMS,
    store=_ardupilot_store, send=_ardupilot_send)
PX4 = Profile(
    name=PX4_NAME, label="PX4", mav_autopilot=mavlink.MAV_AUTOPILOT_PX4,
    plan_firmware_type=mavlink.MAV_AUTOPILOT_PX4, home_at_seq0=False, request_message="MISSION_REQUEST_INT",
    checks_item_seq=True, writes_in_place=False, restarts_on_count=False, tolerates_current=True,
    guidance_params=PX4_GUIDANCE_PARAMS, default_params=PX4_DEFAULT_PARAMS, store=_px4_store)
GENERIC = Profile(
    name=GENERIC_NAME, label="generic MAVLink autopilot", mav_autopilot=mavlink.MAV_AUTOPILOT_GENERIC,
    plan_firmware_type=mavlink.MAV_AUTOPILOT_GENERIC, home_at_seq0=False, request_message="MISSION_REQUEST_INT",
    checks_item_seq=False, writes_in_place=True, restarts_on_count=False, tolerates_current=True,
    store=_generic_store)

PROFILES: dict[str, Profile] = {p.name: p for p in (ARDUPILOT, PX4, GENERIC)}
#: QGroundControl ``.plan`` ``vehicleType`` for a fixed-wing aircraft (``MAV_TYPE_FIXED_WING``).
PLAN_VEHICLE_FIXED_WING = mavlink.MAV_TYPE_FIXED_WING
#: HEARTBEAT of a ground station (never an autopilot).
MAV_TYPE_GCS = mavlink.MAV_TYPE_GCS
MAV_AUTOPILOT_INVALID = mavlink.MAV_AUTOPILOT_INVALID
#: HEARTBEAT types that are never the vehicle's autopilot (ground stations, cameras, gimbals, ...).
NON_VEHICLE_TYPES = frozenset({
    mavlink.MAV_TYPE_GCS, mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_TYPE_GIMBAL, mavlink.MAV_TYPE_ADSB,
    mavlink.MAV_TYPE_CAMERA, mavlink.MAV_TYPE_ANTENNA_TRACKER, mavlink.MAV_TYPE_FLARM, mavlink.MAV_TYPE_SERVO,
    mavlink.MAV_TYPE_ODID, mavlink.MAV_TYPE_BATTERY, mavlink.MAV_TYPE_LOG, mavlink.MAV_TYPE_OSD,
    mavlink.MAV_TYPE_IMU, mavlink.MAV_TYPE_GPS, mavlink.MAV_TYPE_WINCH,
})


def by_name(name: str) -> Profile:
    """The profile called ``name`` (``ardupilot``, ``px4``, ``generic``)."""
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown autopilot {name!r}; one of {', '.join(PROFILES)}") from None


def for_heartbeat(autopilot: int) -> Profile:
    """The profile of a vehicle whose ``HEARTBEAT.autopilot`` is ``autopilot``."""
    if autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA:
        return ARDUPILOT
    if autopilot == mavlink.MAV_AUTOPILOT_PX4:
        return PX4
    return GENERIC


def for_plan_firmware(firmware_type: int) -> Profile:
    """The profile of a QGroundControl ``.plan`` ``firmwareType``."""
    return for_heartbeat(firmware_type)


def is_vehicle_heartbeat(mav_type: int, autopilot: int) -> bool:
    """True for a HEARTBEAT that comes from a vehicle's autopilot (not a GCS, camera, gimbal, ...)."""
    return autopilot != mavlink.MAV_AUTOPILOT_INVALID and mav_type not in NON_VEHICLE_TYPES


def autopilot_label(autopilot: int) -> str:
    """``ArduPilot``, ``PX4`` or ``autopilot <n> (generic)`` for a ``MAV_AUTOPILOT`` code."""
    p = for_heartbeat(autopilot)
    return p.label if p is not GENERIC else f"autopilot {autopilot} (generic)"


def home_item(lat_deg: float, lon_deg: float, alt_m: float, *, current: int = 1) -> MissionItem:
    """A home row: ``NAV_WAYPOINT`` in ``MAV_FRAME_GLOBAL`` (altitude AMSL) at seq 0."""
    return MissionItem(seq=0, command=mavlink.MAV_CMD_NAV_WAYPOINT, frame=mavlink.MAV_FRAME_GLOBAL,
                       lat_deg=lat_deg, lon_deg=lon_deg, alt_m=alt_m, current=current)


# --------------------------------------------------------------------------- comparison
@dataclass(frozen=True)
class Comparison:
    """Result of comparing a read-back with what was sent, in the vehicle's stored space.

    Attributes
    ----------
    diffs : tuple of str
        Differences the storage model does not explain (empty = the vehicle holds the mission).
    normalised : tuple of str
        What the vehicle changed as its profile says it does (reported, accepted).
    """

    diffs: tuple[str, ...]
    normalised: tuple[str, ...]

    @property
    def equal(self) -> bool:
        return not self.diffs


_FIELDS = ("command", "frame", "current", "autocontinue", "param1", "param2", "param3", "param4", "x", "y", "z")


def compare(profile: Profile, sent: Sequence[WireItem | MissionItem], got: Sequence[WireItem | MissionItem], *,
            mav_type: int = mavlink.MAV_TYPE_FIXED_WING) -> Comparison:
    """Compare a read-back (``got``) with the items sent, in ``profile``'s stored space.

    Each sent item is mapped through the storage model; a read-back field must equal the stored
    value exactly (lat/lon as degE7 integers, params and altitude as float32). Item 0 of a
    home-at-seq-0 vehicle may hold any position (the vehicle's home). Anything else is a difference.
    """
    s_w = [x if isinstance(x, WireItem) else wire_of(x) for x in sent]
    g_w = [x if isinstance(x, WireItem) else wire_of(x) for x in got]
    diffs: list[str] = []
    normalised: list[str] = []
    if len(s_w) != len(g_w):
        diffs.append(f"item count: sent {len(s_w)}, read back {len(g_w)}")
    for a, b in zip(s_w, g_w, strict=False):
        label = f"item {a.seq} {command_name(a.command)}"
        if profile.home_at_seq0 and a.seq == 0:
            want = home_item(0, 0, 0, current=0)
            if b.command != want.command or b.frame != want.frame or any(
                    getattr(b, p) != 0 for p in ("param1", "param2", "param3", "param4")):
                diffs.append(f"item 0 (home): read back {command_name(b.command)} frame {b.frame} params "
                             f"{[b.param1, b.param2, b.param3, b.param4]}, expected the vehicle's home row")
            elif (a.x, a.y, a.z) != (b.x, b.y, b.z):
                normalised.append(f"item 0 (home): position replaced by the vehicle's home "
                                  f"({b.x / 1e7:.7f}, {b.y / 1e7:.7f}, {b.z:g} m)")
            continue
        st = profile.stored(a, mav_type)
        exp = st.item
        for name in _FIELDS:
            va, vb = getattr(exp, name), getattr(b, name)
            if va == vb:
                continue
            if name == "current" and profile.tolerates_current:
                normalised.append(f"{label}: current flag {getattr(a, name)} -> {vb} (the vehicle's execution "
                                  "state, not stored content)")
                continue
            diffs.append(f"{label} {name}: sent {getattr(a, name)!r}, stored as {va!r}, read back {vb!r}")
        if not diffs or not diffs[-1].startswith(label):
            normalised.extend(f"{label}: {n}" for n in st.notes)
    return Comparison(tuple(diffs), tuple(normalised))


def storage_problems(profile: Profile, items: Sequence[WireItem | MissionItem], *,
                     mav_type: int = mavlink.MAV_TYPE_FIXED_WING) -> list[str]:
    """Values in ``items`` that ``profile``'s vehicle cannot store (checked before an upload)."""
    out: list[str] = []
    for it in items:
        if profile.home_at_seq0 and it.seq == 0:
            continue
        st = profile.stored(it, mav_type)
        out.extend(f"item {it.seq} {command_name(it.command)}: {p}" for p in st.problems)
    return out


__all__ = ["ARDUPILOT", "GENERIC", "PLAN_VEHICLE_FIXED_WING", "PROFILES", "PX4", "Comparison", "Profile",
           "Stored", "autopilot_label", "by_name", "compare", "for_heartbeat", "for_plan_firmware", "home_item",
           "is_home_row", "is_vehicle_heartbeat", "storage_problems"]
