"""``MAV_MISSION_RESULT`` codes (pymavlink's definitions) and one clear message for each."""

from __future__ import annotations

from pymavlink.dialects.v20 import ardupilotmega as mavlink

MAV_MISSION_ACCEPTED: int = mavlink.MAV_MISSION_ACCEPTED
MAV_MISSION_ERROR: int = mavlink.MAV_MISSION_ERROR
MAV_MISSION_NO_SPACE: int = mavlink.MAV_MISSION_NO_SPACE
MAV_MISSION_INVALID_SEQUENCE: int = mavlink.MAV_MISSION_INVALID_SEQUENCE
MAV_MISSION_DENIED: int = mavlink.MAV_MISSION_DENIED
MAV_MISSION_OPERATION_CANCELLED: int = mavlink.MAV_MISSION_OPERATION_CANCELLED

#: code -> what it means for the user (the enum name comes from pymavlink)
_TEXT: dict[int, str] = {
    mavlink.MAV_MISSION_ACCEPTED: "mission accepted",
    mavlink.MAV_MISSION_ERROR: "the vehicle reported a generic mission error",
    mavlink.MAV_MISSION_UNSUPPORTED_FRAME: "the vehicle does not support the coordinate frame of an item",
    mavlink.MAV_MISSION_UNSUPPORTED: "the vehicle does not support a command of an item",
    mavlink.MAV_MISSION_NO_SPACE: "the vehicle refused for lack of space: the mission has more items than it can "
                                  "store now (right after boot this can be transient)",
    mavlink.MAV_MISSION_INVALID: "an item has an invalid parameter",
    mavlink.MAV_MISSION_INVALID_PARAM1: "param1 of an item is out of range for its command",
    mavlink.MAV_MISSION_INVALID_PARAM2: "param2 of an item is out of range for its command",
    mavlink.MAV_MISSION_INVALID_PARAM3: "param3 of an item is out of range for its command",
    mavlink.MAV_MISSION_INVALID_PARAM4: "param4 of an item is out of range for its command",
    mavlink.MAV_MISSION_INVALID_PARAM5_X: "param5 (x / latitude) of an item is out of range",
    mavlink.MAV_MISSION_INVALID_PARAM6_Y: "param6 (y / longitude) of an item is out of range",
    mavlink.MAV_MISSION_INVALID_PARAM7: "param7 (z / altitude) of an item is out of range",
    mavlink.MAV_MISSION_INVALID_SEQUENCE: "the vehicle received an item out of sequence",
    mavlink.MAV_MISSION_DENIED: "the vehicle refused the mission (it does not accept missions now, e.g. while "
                                "armed, busy with another transfer, or read-only)",
    mavlink.MAV_MISSION_OPERATION_CANCELLED: "the vehicle cancelled the transfer (it timed out waiting for the "
                                             "ground station, or another transfer took over)",
}


def result_name(code: int) -> str:
    """Enum name of a ``MAV_MISSION_RESULT`` code (``MAV_MISSION_RESULT_<n>`` if unknown)."""
    entry = mavlink.enums["MAV_MISSION_RESULT"].get(int(code))
    if entry is None or entry.name.endswith("ENUM_END"):
        return f"MAV_MISSION_RESULT_{code}"
    return str(entry.name)


#: code -> (enum name, what it means for the user), every code pymavlink defines
RESULTS: dict[int, tuple[str, str]] = {c: (result_name(c), t) for c, t in _TEXT.items()}


def result_message(code: int) -> str:
    """One clear sentence for a ``MAV_MISSION_RESULT`` code, naming the enum too."""
    text = _TEXT.get(int(code), "unknown mission result code")
    return f"{text} ({result_name(code)} = {code})"
