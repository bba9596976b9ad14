"""GeoJSON (RFC 7946) of a planned mission: path, mission legs, waypoints, targets, footprint swath.

Coordinates are ``[lon, lat]`` (degrees, WGS-84), as RFC 7946 requires. Features, each with a
``kind`` property:

- ``planned_path``: the planned arcs and straights (fine polyline);
- ``mission_legs``: the straight legs between the NAV_WAYPOINTs, as the autopilot flies them;
- ``waypoint``: one Point per NAV_WAYPOINT (``seq``, ``role``, ``acceptance_radius_m``);
- ``target``: one Point per target (``name``, ``order``, ``margin_flown_m``);
- ``footprint_swath``: a MultiPolygon of the footprint at every planned node (where the planner
  evaluates sensing);
- ``start``: the start position with its heading.
"""

from __future__ import annotations

import json
import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from lrta_mav.fsutil import write_atomic
from lrta_mav.mission.coverage import footprint_corners_m

if TYPE_CHECKING:
    from lrta_mav.mission.pipeline import PlannedMission


def _lonlat(pm: PlannedMission, xy: np.ndarray) -> list[list[float]]:
    lat, lon = pm.frame.to_geodetic(xy[:, 0], xy[:, 1])
    return [[round(float(b), 9), round(float(a), 9)] for a, b in zip(lat, lon, strict=True)]


def swath_rings_m(pm: PlannedMission) -> list[np.ndarray]:
    """Footprint rectangle (closed ring, metres) at every planned node."""
    m = pm.mission.sensor
    return [np.array(footprint_corners_m(x, y, p, m.length_m, m.width_m)) for x, y, p in pm.poses_m]


def geojson_dict(pm: PlannedMission) -> dict[str, Any]:
    """The FeatureCollection (module docstring)."""
    def feature(geom: dict[str, Any], **props: Any) -> dict[str, Any]:
        return {"type": "Feature", "geometry": geom, "properties": props}

    feats = [
        feature({"type": "LineString", "coordinates": _lonlat(pm, pm.dense_path_m())},
                kind="planned_path", length_m=round(pm.length_m, 3), moves=pm.moves),
        feature({"type": "LineString",
                 "coordinates": _lonlat(pm, np.array([[w.x_m, w.y_m] for w in pm.waypoints]))},
                kind="mission_legs", altitude_m=pm.mission.altitude_m),
        feature({"type": "MultiPolygon",
                 "coordinates": [[_lonlat(pm, ring)] for ring in swath_rings_m(pm)]},
                kind="footprint_swath", length_m=pm.mission.sensor.length_m,
                width_m=pm.mission.sensor.width_m),
    ]
    wcoords = _lonlat(pm, np.array([[w.x_m, w.y_m] for w in pm.waypoints]))
    for w, seq, c in zip(pm.waypoints, pm.waypoint_seqs, wcoords, strict=True):
        feats.append(feature({"type": "Point", "coordinates": c}, kind="waypoint", seq=seq, role=w.role,
                             acceptance_radius_m=w.acceptance_radius_m, turn_deg=round(w.turn_deg, 2),
                             sees=[pm.mission.targets[i].name for i in w.sees]))
    rank = {t: i for i, t in enumerate(pm.order)}
    for i, t in enumerate(pm.mission.targets):
        feats.append(feature({"type": "Point", "coordinates": [t.lon_deg, t.lat_deg]}, kind="target",
                             name=t.name, order=rank[i],
                             margin_flown_m=round(pm.flown_coverage[i].margin_m, 2)))
    start = [pm.mission.start.lon_deg, pm.mission.start.lat_deg]
    feats.append(feature({"type": "Point", "coordinates": start},
                         kind="start", heading_deg=math.degrees(float(pm.poses_m[0, 2]))))
    return {"type": "FeatureCollection", "name": pm.mission.name, "features": feats}


def write_geojson(path: str | os.PathLike[str], pm: PlannedMission) -> None:
    """Write the GeoJSON of ``pm`` atomically."""
    write_atomic(path, json.dumps(geojson_dict(pm), indent=1) + "\n")
