"""The autopilot mission as plain values: one :class:`MissionItem` per MAVLink mission item.

This is the data that crosses from the mission layer to the file formats and to the uploader.
Coordinates are kept as float degrees here; the uploader converts them to ``degE7`` integers
with ``round()`` (never truncation) when it builds ``MISSION_ITEM_INT``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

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
