"""The autopilot mission as plain values: one :class:`MissionItem` per MAVLink mission item.

This is the data that crosses from the mission layer to the file formats and to the uploader.
Coordinates are kept as float degrees here; the uploader converts them to ``degE7`` integers
with ``round()`` (never truncation) when it builds ``MISSION_ITEM_INT``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from lrta_mav.errors import InputError

# MAV_CMD ids used by the project
MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_UNLIM = 17
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_DO_SET_CAM_TRIGG_DIST = 206
MAV_CMD_DO_DIGICAM_CONTROL = 203
MAV_CMD_IMAGE_START_CAPTURE = 2000

# MAV_FRAME ids
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_GLOBAL_RELATIVE_ALT_INT = 6
MAV_FRAME_GLOBAL_TERRAIN_ALT = 10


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


#: Navigation commands that carry a position (waypoint, loiters, RTL, land, take-off).
_POSITIONED_NAV = (MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_LOITER_UNLIM, 18, 19, MAV_CMD_NAV_RETURN_TO_LAUNCH, 21,
                   MAV_CMD_NAV_TAKEOFF)
#: Frames whose altitude is above mean sea level (GLOBAL and GLOBAL_INT).
_GLOBAL_FRAMES = (MAV_FRAME_GLOBAL, 5)


@dataclass(frozen=True)
class Home:
    """The launch point: latitude, longitude [deg] and altitude above mean sea level [m]."""

    lat_deg: float
    lon_deg: float
    alt_amsl_m: float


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
    if items and items[0].seq == 0 and items[0].command == MAV_CMD_NAV_WAYPOINT \
            and items[0].frame in _GLOBAL_FRAMES and (items[0].lat_deg or items[0].lon_deg):
        it = items[0]
        return Home(it.lat_deg, it.lon_deg, it.alt_m)
    for it in items:
        if it.command in _POSITIONED_NAV and (it.lat_deg or it.lon_deg):
            return Home(it.lat_deg, it.lon_deg, 0.0)
    raise InputError("mission has no item with a position, so no home can be set", source=source)


def has_home_item(items: Sequence[MissionItem]) -> bool:
    """True when seq 0 is ArduPilot's home item (so the mission starts at seq 1)."""
    return bool(items) and items[0].seq == 0 and items[0].command == MAV_CMD_NAV_WAYPOINT \
        and items[0].frame in _GLOBAL_FRAMES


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
