"""KML 2.2 of a planned mission (Google Earth): path, mission legs, footprint swath, waypoints, targets.

Serialises the same :class:`~lrta_mav.formats.geometry.PlanGeometry` as the GeoJSON writer. The
mission legs and waypoints are drawn at the flight altitude relative to the ground, the rest
clamped to the ground. The document is built with :mod:`xml.etree.ElementTree` (every text
escaped), elements in the order the OGC KML 2.2 schema requires, and any character XML 1.0 cannot
hold replaced by U+FFFD; the tests validate it against the OGC schema (``ogckml22.xsd``).
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET

from lrta_mav.formats.geometry import LonLat, PlanGeometry
from lrta_mav.fsutil import write_atomic

KML_NS = "http://www.opengis.net/kml/2.2"

#: Characters XML 1.0 does not allow, even escaped.
_NOT_XML = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_safe(text: str) -> str:
    """``text`` with every character XML 1.0 cannot hold replaced by U+FFFD."""
    return _NOT_XML.sub("\ufffd", text)


def _coords(points: tuple[LonLat, ...], alt: float | None = None) -> str:
    z = "" if alt is None else f",{alt:.1f}"
    return " ".join(f"{lon:.9f},{lat:.9f}{z}" for lon, lat in points)


def _sub(parent: ET.Element, tag: str, text: str | None = None) -> ET.Element:
    e = ET.SubElement(parent, tag)
    if text is not None:
        e.text = xml_safe(text)
    return e


def _placemark(parent: ET.Element, name: str, *, description: str | None = None,
               style: str | None = None) -> ET.Element:
    # KML 2.2 order inside a Feature: name, ..., description, ..., styleUrl, ..., Geometry
    pm = _sub(parent, "Placemark")
    _sub(pm, "name", name)
    if description is not None:
        _sub(pm, "description", description)
    if style is not None:
        _sub(pm, "styleUrl", f"#{style}")
    return pm


def _style(doc: ET.Element, sid: str, line_color: str, width: float | None = None,
           poly_color: str | None = None, icon_color: str | None = None) -> None:
    st = ET.SubElement(doc, "Style", id=sid)
    if icon_color is not None:
        _sub(_sub(st, "IconStyle"), "color", icon_color)
        return
    ls = _sub(st, "LineStyle")
    _sub(ls, "color", line_color)
    if width is not None:
        _sub(ls, "width", f"{width:g}")
    if poly_color is not None:
        _sub(_sub(st, "PolyStyle"), "color", poly_color)


def _line_string(parent: ET.Element, points: tuple[LonLat, ...], alt: float | None) -> None:
    ls = _sub(parent, "LineString")
    if alt is None:
        _sub(ls, "tessellate", "1")
    else:
        _sub(ls, "altitudeMode", "relativeToGround")
    _sub(ls, "coordinates", _coords(points, alt))


def kml_text(geom: PlanGeometry) -> str:
    """The KML document of ``geom``."""
    alt = geom.altitude_m
    root = ET.Element("kml", xmlns=KML_NS)
    doc = _sub(root, "Document")
    _sub(doc, "name", geom.name)
    _style(doc, "path", "ff0000ff", 3)
    _style(doc, "legs", "ffff8800", 2)
    _style(doc, "swath", "6600ffff", poly_color="3300ffff")
    _style(doc, "target", "", icon_color="ff00ff00")
    _line_string(_placemark(doc, f"planned path ({geom.length_m:.0f} m)", style="path"), geom.path, None)
    _line_string(_placemark(doc, "mission legs", style="legs"), geom.legs, alt)
    multi = _sub(_placemark(doc, "footprint swath", style="swath"), "MultiGeometry")
    for ring in geom.swath:
        lr = _sub(_sub(_sub(multi, "Polygon"), "outerBoundaryIs"), "LinearRing")
        _sub(lr, "coordinates", _coords(ring))
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "waypoints")
    for w in geom.waypoints:
        pt = _sub(_placemark(folder, str(w.seq), description=f"{w.role}, acceptance {w.acceptance_radius_m:g} m"),
                  "Point")
        _sub(pt, "altitudeMode", "relativeToGround")
        _sub(pt, "coordinates", _coords((w.position,), alt))
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "targets")
    for t in geom.targets:
        pm = _placemark(folder, t.name, description=f"margin {t.margin_flown_m:.1f} m", style="target")
        _sub(_sub(pm, "Point"), "coordinates", _coords((t.position,)))
    ET.indent(root, space="")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_kml(path: str | os.PathLike[str], geom: PlanGeometry) -> None:
    """Write the KML of ``geom`` atomically."""
    write_atomic(path, kml_text(geom))
