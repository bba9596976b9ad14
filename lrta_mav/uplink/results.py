"""``MAV_MISSION_RESULT`` codes (MAVLink common.xml) and one clear message for each."""

from __future__ import annotations

MAV_MISSION_ACCEPTED = 0
MAV_MISSION_ERROR = 1
MAV_MISSION_UNSUPPORTED_FRAME = 2
MAV_MISSION_UNSUPPORTED = 3
MAV_MISSION_NO_SPACE = 4
MAV_MISSION_INVALID = 5
MAV_MISSION_INVALID_PARAM1 = 6
MAV_MISSION_INVALID_PARAM7 = 12
MAV_MISSION_INVALID_SEQUENCE = 13
MAV_MISSION_DENIED = 14
MAV_MISSION_OPERATION_CANCELLED = 15

#: code -> (enum name, what it means for the user)
RESULTS: dict[int, tuple[str, str]] = {
    0: ("MAV_MISSION_ACCEPTED", "mission accepted"),
    1: ("MAV_MISSION_ERROR", "the vehicle reported a generic mission error"),
    2: ("MAV_MISSION_UNSUPPORTED_FRAME", "the vehicle does not support the coordinate frame of an item"),
    3: ("MAV_MISSION_UNSUPPORTED", "the vehicle does not support a command of an item"),
    4: ("MAV_MISSION_NO_SPACE", "the mission has more items than the vehicle can store"),
    5: ("MAV_MISSION_INVALID", "an item has an invalid parameter"),
    6: ("MAV_MISSION_INVALID_PARAM1", "param1 of an item is out of range for its command"),
    7: ("MAV_MISSION_INVALID_PARAM2", "param2 of an item is out of range for its command"),
    8: ("MAV_MISSION_INVALID_PARAM3", "param3 of an item is out of range for its command"),
    9: ("MAV_MISSION_INVALID_PARAM4", "param4 of an item is out of range for its command"),
    10: ("MAV_MISSION_INVALID_PARAM5_X", "param5 (x / latitude) of an item is out of range"),
    11: ("MAV_MISSION_INVALID_PARAM6_Y", "param6 (y / longitude) of an item is out of range"),
    12: ("MAV_MISSION_INVALID_PARAM7", "param7 (z / altitude) of an item is out of range"),
    13: ("MAV_MISSION_INVALID_SEQUENCE", "the vehicle received an item out of sequence"),
    14: ("MAV_MISSION_DENIED", "the vehicle refused the mission (it does not accept missions now, "
                               "e.g. while armed or busy)"),
    15: ("MAV_MISSION_OPERATION_CANCELLED", "the vehicle cancelled the transfer (it timed out waiting "
                                            "for the ground station, or another transfer took over)"),
}


def result_name(code: int) -> str:
    """Enum name of a ``MAV_MISSION_RESULT`` code (``MAV_MISSION_RESULT_<n>`` if unknown)."""
    return RESULTS.get(code, (f"MAV_MISSION_RESULT_{code}", ""))[0]


def result_message(code: int) -> str:
    """One clear sentence for a ``MAV_MISSION_RESULT`` code, naming the enum too."""
    name, text = RESULTS.get(code, (f"MAV_MISSION_RESULT_{code}", "unknown mission result code"))
    return f"{text} ({name} = {code})"
