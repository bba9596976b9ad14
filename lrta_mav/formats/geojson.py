"""GeoJSON (RFC 7946) of a planned mission: path, mission legs, waypoints, targets, footprint swath.

Serialises a :class:`~lrta_mav.formats.geometry.PlanGeometry` (built by
:func:`lrta_mav.mission.outputs.plan_geometry`). Coordinates are ``[lon, lat]`` (degrees,
WGS-84), as RFC 7946 requires. Features, each with a ``kind`` property:

- ``planned_path``: the planned arcs and straights (fine polyline);
- ``mission_legs``: the straight legs between the NAV_WAYPOINTs, as the autopilot flies them;
- ``footprint_swath``: a MultiPolygon of the footprint at every planned node (where the planner
  evaluates sensing);
- ``waypoint``: one Point per NAV_WAYPOINT (``seq``, ``role``, ``acceptance_radius_m``);
- ``target``: one Point per target (``name``, ``order``, ``margin_flown_m``);
- ``start``: the start position with its heading.

The text is strict JSON (no NaN / Infinity) and is checked in the tests by a GeoJSON validator
(geojson-pydantic).
"""

from __future__ import annotations

import json
import os
from typing import Any

from lrta_mav.formats.geometry import LonLat, PlanGeometry
from lrta_mav.fsutil import write_atomic


def _line(points: tuple[LonLat, ...]) -> list[list[float]]:
    return [[lon, lat] for lon, lat in points]


def geojson_dict(geom: PlanGeometry) -> dict[str, Any]:
    """The FeatureCollection (module docstring)."""
    def feature(g: dict[str, Any], **props: Any) -> dict[str, Any]:
        return {"type": "Feature", "geometry": g, "properties": props}

    feats = [
        feature({"type": "LineString", "coordinates": _line(geom.path)},
                kind="planned_path", length_m=geom.length_m, moves=geom.moves),
        feature({"type": "LineString", "coordinates": _line(geom.legs)},
                kind="mission_legs", altitude_m=geom.altitude_m),
        feature({"type": "MultiPolygon", "coordinates": [[_line(ring)] for ring in geom.swath]},
                kind="footprint_swath", length_m=geom.footprint_length_m, width_m=geom.footprint_width_m),
    ]
    for w in geom.waypoints:
        feats.append(feature({"type": "Point", "coordinates": list(w.position)}, kind="waypoint", seq=w.seq,
                             role=w.role, acceptance_radius_m=w.acceptance_radius_m, turn_deg=w.turn_deg,
                             sees=list(w.sees)))
    for t in geom.targets:
        feats.append(feature({"type": "Point", "coordinates": list(t.position)}, kind="target",
                             name=t.name, order=t.order, margin_flown_m=t.margin_flown_m))
    feats.append(feature({"type": "Point", "coordinates": list(geom.start)}, kind="start",
                         heading_deg=geom.start_heading_deg))
    return {"type": "FeatureCollection", "name": geom.name, "features": feats}


def geojson_text(geom: PlanGeometry) -> str:
    """The GeoJSON document as strict JSON text."""
    return json.dumps(geojson_dict(geom), indent=1, allow_nan=False) + "\n"


def write_geojson(path: str | os.PathLike[str], geom: PlanGeometry) -> None:
    """Write the GeoJSON of ``geom`` atomically."""
    write_atomic(path, geojson_text(geom))
