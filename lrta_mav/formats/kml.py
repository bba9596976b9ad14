"""KML 2.2 of a planned mission (Google Earth): path, mission legs, waypoints, targets, swath.

Same content as the GeoJSON (:mod:`lrta_mav.formats.geojson`); the mission legs and waypoints
are drawn at the flight altitude relative to the ground, the rest clamped to the ground.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING
from xml.sax.saxutils import escape

import numpy as np

from lrta_mav.formats.geojson import swath_rings_m
from lrta_mav.fsutil import write_atomic

if TYPE_CHECKING:
    from lrta_mav.mission.pipeline import PlannedMission


def _coords(pm: PlannedMission, xy: np.ndarray, alt: float | None = None) -> str:
    lat, lon = pm.frame.to_geodetic(xy[:, 0], xy[:, 1])
    z = "" if alt is None else f",{alt:.1f}"
    return " ".join(f"{b:.9f},{a:.9f}{z}" for a, b in zip(lat, lon, strict=True))


def kml_text(pm: PlannedMission) -> str:
    """The KML document of ``pm``."""
    alt = pm.mission.altitude_m
    name = escape(pm.mission.name)
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           '<kml xmlns="http://www.opengis.net/kml/2.2">', "<Document>", f"<name>{name}</name>",
           '<Style id="path"><LineStyle><color>ff0000ff</color><width>3</width></LineStyle></Style>',
           '<Style id="legs"><LineStyle><color>ffff8800</color><width>2</width></LineStyle></Style>',
           '<Style id="swath"><LineStyle><color>6600ffff</color></LineStyle>'
           '<PolyStyle><color>3300ffff</color></PolyStyle></Style>',
           '<Style id="target"><IconStyle><color>ff00ff00</color></IconStyle></Style>']
    out.append(f'<Placemark><name>planned path ({pm.length_m:.0f} m)</name><styleUrl>#path</styleUrl>'
               f'<LineString><tessellate>1</tessellate><coordinates>{_coords(pm, pm.dense_path_m())}'
               '</coordinates></LineString></Placemark>')
    wxy = np.array([[w.x_m, w.y_m] for w in pm.waypoints])
    out.append('<Placemark><name>mission legs</name><styleUrl>#legs</styleUrl><LineString>'
               f'<altitudeMode>relativeToGround</altitudeMode><coordinates>{_coords(pm, wxy, alt)}'
               '</coordinates></LineString></Placemark>')
    polys = "".join(f"<Polygon><outerBoundaryIs><LinearRing><coordinates>{_coords(pm, r)}</coordinates>"
                    "</LinearRing></outerBoundaryIs></Polygon>" for r in swath_rings_m(pm))
    out.append(f'<Placemark><name>footprint swath</name><styleUrl>#swath</styleUrl>'
               f'<MultiGeometry>{polys}</MultiGeometry></Placemark>')
    out.append("<Folder><name>waypoints</name>")
    for w, seq, c in zip(pm.waypoints, pm.waypoint_seqs, _coords(pm, wxy, alt).split(" "), strict=True):
        out.append(f"<Placemark><name>{seq}</name><description>{escape(w.role)}, acceptance "
                   f"{w.acceptance_radius_m:g} m</description><Point><altitudeMode>relativeToGround"
                   f"</altitudeMode><coordinates>{c}</coordinates></Point></Placemark>")
    out.append("</Folder><Folder><name>targets</name>")
    for i, t in enumerate(pm.mission.targets):
        out.append(f"<Placemark><name>{escape(t.name)}</name><styleUrl>#target</styleUrl><description>"
                   f"margin {pm.flown_coverage[i].margin_m:.1f} m</description><Point><coordinates>"
                   f"{t.lon_deg:.9f},{t.lat_deg:.9f}</coordinates></Point></Placemark>")
    out += ["</Folder>", "</Document>", "</kml>"]
    return "\n".join(out) + "\n"


def write_kml(path: str | os.PathLike[str], pm: PlannedMission) -> None:
    """Write the KML of ``pm`` atomically."""
    write_atomic(path, kml_text(pm))
