"""Shared mission builders and fixture paths for the flight-model and replay tests."""

from __future__ import annotations

from pathlib import Path

from lrta_mav.geo import LocalFrame
from lrta_mav.items import (
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    MAV_FRAME_GLOBAL,
    MissionItem,
)

HOME = (-35.363261, 149.165230, 584.0)
FIXTURES = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "flights"


def square_mission(side_m: float = 600.0, accept_m: float = 0.0) -> list[MissionItem]:
    """Home, takeoff, a square of 4 waypoints starting 400 m north, RTL."""
    fr = LocalFrame(HOME[0], HOME[1])
    pts = [(0.0, 400.0), (side_m, 400.0), (side_m, 400.0 + side_m), (0.0, 400.0 + side_m)]
    items = [MissionItem(0, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, lat_deg=HOME[0], lon_deg=HOME[1],
                         alt_m=HOME[2], current=1),
             MissionItem(1, MAV_CMD_NAV_TAKEOFF, param1=15.0, lat_deg=HOME[0], lon_deg=HOME[1], alt_m=50.0)]
    for i, (e, n) in enumerate(pts):
        lat, lon = fr.to_geodetic(e, n)
        items.append(MissionItem(2 + i, MAV_CMD_NAV_WAYPOINT, param2=accept_m, lat_deg=float(lat),
                                 lon_deg=float(lon), alt_m=100.0))
    items.append(MissionItem(6, MAV_CMD_NAV_RETURN_TO_LAUNCH))
    return items
