"""What the map formats (GeoJSON, KML) draw of a planned mission, as plain values.

The mission layer fills a :class:`PlanGeometry` (:func:`lrta_mav.mission.outputs.plan_geometry`);
the writers in :mod:`lrta_mav.formats.geojson` and :mod:`lrta_mav.formats.kml` only serialise it,
so ``formats`` never imports the mission layer. All positions are ``(lon_deg, lat_deg)`` on
WGS-84, in that order (RFC 7946's).
"""

from __future__ import annotations

from dataclasses import dataclass

LonLat = tuple[float, float]


@dataclass(frozen=True)
class GeoWaypoint:
    """A NAV_WAYPOINT: mission ``seq``, role, position, acceptance radius [m], turn [deg], and the
    names of the targets first sensed there."""

    seq: int
    role: str
    position: LonLat
    acceptance_radius_m: float
    turn_deg: float
    sees: tuple[str, ...] = ()


@dataclass(frozen=True)
class GeoTarget:
    """A target: name, position, rank in the sensing order, margin along the legs [m]."""

    name: str
    position: LonLat
    order: int
    margin_flown_m: float


@dataclass(frozen=True)
class PlanGeometry:
    """A planned mission as the map formats draw it.

    Attributes
    ----------
    name : str
        Mission name (validated printable text).
    altitude_m : float
        Flight altitude relative to home [m] (mission legs and waypoints are drawn there).
    length_m : float
        Planned path length [m].
    moves : str
        The planned branch, one letter a move (L, S, R).
    path : tuple of LonLat
        The planned arcs and straights as a fine polyline.
    legs : tuple of LonLat
        The straight legs between the NAV_WAYPOINTs, as the autopilot flies them.
    swath : tuple of rings
        The footprint rectangle (closed ring) at every planned node.
    footprint_length_m, footprint_width_m : float
        The real footprint [m].
    waypoints, targets : tuples
        See :class:`GeoWaypoint`, :class:`GeoTarget`.
    start : LonLat
        The start position; ``start_heading_deg`` its heading [deg, clockwise from North].
    """

    name: str
    altitude_m: float
    length_m: float
    moves: str
    path: tuple[LonLat, ...]
    legs: tuple[LonLat, ...]
    swath: tuple[tuple[LonLat, ...], ...]
    footprint_length_m: float
    footprint_width_m: float
    waypoints: tuple[GeoWaypoint, ...]
    targets: tuple[GeoTarget, ...]
    start: LonLat
    start_heading_deg: float
