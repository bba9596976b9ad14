"""The autopilot mission as plain values: one :class:`MissionItem` per MAVLink mission item.

This is the data that crosses from the mission layer to the file formats and to the uploader.
Coordinates are kept as float degrees here; :mod:`lrta_mav.wire` converts them to ``degE7``
integers with ``round()`` (never truncation) when it builds ``MISSION_ITEM_INT``.

The ``MAV_CMD_*`` / ``MAV_FRAME_*`` names below are pymavlink's own definitions (MAVLink
``common.xml``), re-exported for the modules that build missions; nothing is redefined here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from pymavlink.dialects.v20 import ardupilotmega as _mavlink

from lrta_mav.errors import InputError

# MAV_CMD ids used by the project (pymavlink's values)
MAV_CMD_NAV_WAYPOINT: int = _mavlink.MAV_CMD_NAV_WAYPOINT
MAV_CMD_NAV_LOITER_UNLIM: int = _mavlink.MAV_CMD_NAV_LOITER_UNLIM
MAV_CMD_NAV_LOITER_TURNS: int = _mavlink.MAV_CMD_NAV_LOITER_TURNS
MAV_CMD_NAV_LOITER_TIME: int = _mavlink.MAV_CMD_NAV_LOITER_TIME
MAV_CMD_NAV_RETURN_TO_LAUNCH: int = _mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH
MAV_CMD_NAV_LAND: int = _mavlink.MAV_CMD_NAV_LAND
MAV_CMD_NAV_TAKEOFF: int = _mavlink.MAV_CMD_NAV_TAKEOFF
MAV_CMD_DO_SET_CAM_TRIGG_DIST: int = _mavlink.MAV_CMD_DO_SET_CAM_TRIGG_DIST
MAV_CMD_DO_DIGICAM_CONTROL: int = _mavlink.MAV_CMD_DO_DIGICAM_CONTROL
MAV_CMD_IMAGE_START_CAPTURE: int = _mavlink.MAV_CMD_IMAGE_START_CAPTURE

# MAV_FRAME ids
MAV_FRAME_GLOBAL: int = _mavlink.MAV_FRAME_GLOBAL
MAV_FRAME_MISSION: int = _mavlink.MAV_FRAME_MISSION
MAV_FRAME_GLOBAL_RELATIVE_ALT: int = _mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT
MAV_FRAME_GLOBAL_INT: int = _mavlink.MAV_FRAME_GLOBAL_INT
MAV_FRAME_GLOBAL_RELATIVE_ALT_INT: int = _mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
MAV_FRAME_GLOBAL_TERRAIN_ALT: int = _mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT
MAV_FRAME_GLOBAL_TERRAIN_ALT_INT: int = _mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT


@dataclass(frozen=True)
class MissionItem:
    """One mission item, as in a QGC WPL 110 line or a ``MISSION_ITEM_INT``.

    Attributes
    ----------
    seq : int
        Index in the mission (0-based; ArduPilot keeps home at 0).
    command : int
        ``MAV_CMD`` id.
    frame : int
        ``MAV_FRAME`` id.
    param1, param2, param3, param4 : float
        Command parameters (for NAV_WAYPOINT: hold [s], acceptance radius [m], pass radius [m],
        yaw [deg]).
    lat_deg, lon_deg : float
        Latitude / longitude [deg] (x / y of the item).
    alt_m : float
        Altitude [m] in the item's frame (z).
    current : int
        1 for the current item (home in ArduPilot files), else 0.
    autocontinue : int
        1 to continue to the next item automatically.
    """

    seq: int
    command: int
    frame: int = MAV_FRAME_GLOBAL_RELATIVE_ALT
    param1: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0
    lat_deg: float = 0.0
    lon_deg: float = 0.0
    alt_m: float = 0.0
    current: int = 0
    autocontinue: int = 1

    def with_seq(self, seq: int) -> MissionItem:
        """The same item at another index."""
        return replace(self, seq=seq)


def renumber(items: list[MissionItem] | tuple[MissionItem, ...]) -> tuple[MissionItem, ...]:
    """Return ``items`` with ``seq`` set to 0, 1, 2, ... in list order."""
    return tuple(it.with_seq(i) for i, it in enumerate(items))


def command_name(command: int) -> str:
    """``MAV_CMD`` name of a command id without the prefix (``NAV_WAYPOINT``), or ``command 31999``."""
    entry = _mavlink.enums["MAV_CMD"].get(int(command))
    if entry is None or entry.name.endswith("ENUM_END"):
        return f"command {command}"
    return entry.name.removeprefix("MAV_CMD_")


def frame_name(frame: int) -> str:
    """``MAV_FRAME`` name of a frame id without the prefix (``GLOBAL_RELATIVE_ALT``)."""
    entry = _mavlink.enums["MAV_FRAME"].get(int(frame))
    if entry is None or entry.name.endswith("ENUM_END"):
        return f"frame {frame}"
    return entry.name.removeprefix("MAV_FRAME_")


#: Navigation commands that carry a position (waypoint, loiters, RTL, land, take-off).
_POSITIONED_NAV = (MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_LOITER_UNLIM, MAV_CMD_NAV_LOITER_TURNS, MAV_CMD_NAV_LOITER_TIME,
                   MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_CMD_NAV_LAND, MAV_CMD_NAV_TAKEOFF)
#: Frames whose altitude is above mean sea level (GLOBAL and GLOBAL_INT).
_GLOBAL_FRAMES = (MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_INT)


@dataclass(frozen=True)
class Home:
    """The launch point: latitude, longitude [deg] and altitude above mean sea level [m]."""

    lat_deg: float
    lon_deg: float
    alt_amsl_m: float


def is_home_row(item: MissionItem) -> bool:
    """True when ``item`` has the form of a home row: seq 0, ``NAV_WAYPOINT``, an absolute frame
    (``GLOBAL`` / ``GLOBAL_INT``) and params 1-4 zero.

    This is the QGC WPL convention for row 0 that QGroundControl, Mission Planner and ArduPilot's
    own download follow (the one home of the rule: the mission-file reader, the uploader and the
    flight model use it).
    """
    return (item.seq == 0 and item.command == MAV_CMD_NAV_WAYPOINT and item.frame in _GLOBAL_FRAMES
            and item.param1 == 0 and item.param2 == 0 and item.param3 == 0 and item.param4 == 0)


def mission_home(items: Sequence[MissionItem], source: str = "<mission>") -> Home:
    """The home position of a mission.

    ArduPilot missions keep home at seq 0 (a ``NAV_WAYPOINT`` in frame 0, altitude AMSL). When
    that item is missing or zeroed (read back before home was set), the first item with a
    position is used, with altitude 0.

    Raises
    ------
    InputError
        No item carries a position.
    """
    if items and is_home_row(items[0]) and (items[0].lat_deg or items[0].lon_deg):
        it = items[0]
        return Home(it.lat_deg, it.lon_deg, it.alt_m)
    for it in items:
        if it.command in _POSITIONED_NAV and (it.lat_deg or it.lon_deg):
            return Home(it.lat_deg, it.lon_deg, 0.0)
    raise InputError("mission has no item with a position, so no home can be set", source=source)


def has_home_item(items: Sequence[MissionItem]) -> bool:
    """True when seq 0 is a home row (:func:`is_home_row`), so the mission proper starts at seq 1."""
    return bool(items) and is_home_row(items[0])


def items_digest(items: Sequence[MissionItem]) -> str:
    """A digest of a mission's content, ``"sha256:<hex>"``, the same for the items a plan made and
    for those read back from its ``.waypoints`` or ``.plan`` file.

    Each item counts with its command, frame and autocontinue flag, params 1-4, latitude and
    longitude to 8 decimals and altitude to 6 (exactly what a QGC WPL 110 file of this project
    holds, so re-reading the file gives the same text), ``seq`` by its place and ``current`` not at
    all (a vehicle changes it). The summary of ``lrta-mav plan`` records it so that ``replay`` can
    tell a summary from the mission of another plan.
    """
    import hashlib

    def q(v: float, decimals: int) -> str:
        text = f"{float(v):.{decimals}f}"
        return text[1:] if text.startswith("-") and not text.strip("-0.") else text  # -0.000 -> 0.000

    h = hashlib.sha256()
    for it in items:
        row = (str(int(it.command)), str(int(it.frame)), str(int(it.autocontinue)),
               *(q(p, 8) for p in (it.param1, it.param2, it.param3, it.param4)),
               q(it.lat_deg, 8), q(it.lon_deg, 8), q(it.alt_m, 6))
        h.update((",".join(row) + "\n").encode("ascii"))
    return "sha256:" + h.hexdigest()
