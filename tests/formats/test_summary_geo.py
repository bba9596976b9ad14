"""JSON summary (write + read back), GeoJSON and KML structure, PNG map."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.errors import InputError
from lrta_mav.formats.geojson import geojson_dict, write_geojson
from lrta_mav.formats.kml import write_kml
from lrta_mav.formats.summary import read_summary, write_summary
from lrta_mav.geo import LocalFrame
from lrta_mav.items import items_digest
from lrta_mav.mission import PlannedMission
from lrta_mav.mission.outputs import plan_geometry, summary_dict
from lrta_mav.mission.planmap import render_map_png
from tests.helpers.formats import validate_geojson, validate_kml


def test_summary_round_trip(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    write_summary(path, summary_dict(planned_three))
    s = read_summary(path)
    pm = planned_three
    assert s.items_digest == items_digest(pm.items)
    assert s.name == pm.mission.name
    assert s.footprint_length_m == pm.mission.sensor.length_m
    assert s.footprint_width_m == pm.mission.sensor.width_m
    assert s.length_m == pytest.approx(pm.length_m, abs=1e-3)
    assert s.flight_time_s == pytest.approx(pm.length_m / pm.mission.vehicle.airspeed_m_s, abs=1e-3)
    assert s.order == tuple(pm.mission.targets[i].name for i in pm.order)
    assert [t.name for t in s.targets] == [t.name for t in pm.mission.targets]
    assert s.path_local_m.shape == (len(pm.moves) + 1, 3)
    assert len(s.waypoints) == len(pm.waypoints)
    # the recorded origin reproduces the recorded local coordinates of targets and path
    frame = LocalFrame(s.origin_lat_deg, s.origin_lon_deg)
    for t in s.targets:
        e, n = frame.to_local(t.lat_deg, t.lon_deg)
        assert math.hypot(float(e) - t.x_m, float(n) - t.y_m) < 0.01
    e, n = frame.to_local(s.path_latlon_deg[:, 0], s.path_latlon_deg[:, 1])
    assert float(np.max(np.hypot(e - s.path_local_m[:, 0], n - s.path_local_m[:, 1]))) < 0.01
    # waypoint seqs point at NAV_WAYPOINT items with the same position
    for w in s.waypoints:
        assert w.seq is not None
        it = pm.items[w.seq]
        assert it.command == 16 and it.lat_deg == w.lat_deg and it.param2 == w.acceptance_radius_m
    # seen times follow the order
    seen = {t.name: t.seen_at_s for t in s.targets}
    times = [seen[n] for n in s.order]
    assert times == sorted(times) and times[-1] == pytest.approx(s.flight_time_s, abs=1e-3)


def test_summary_reader_rejects_other_files(tmp_path: Path) -> None:
    p = tmp_path / "x.json"
    p.write_text(json.dumps({"format": "something"}))
    with pytest.raises(InputError, match="format"):
        read_summary(p)
    p.write_text(json.dumps({"format": "lrta-mav-summary", "version": 99}))
    with pytest.raises(InputError, match="version"):
        read_summary(p)


def test_geojson(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.geojson"
    write_geojson(path, plan_geometry(planned_three))
    validate_geojson(path)
    d = json.loads(path.read_text())
    assert d == json.loads(json.dumps(geojson_dict(plan_geometry(planned_three))))
    kinds = [f["properties"]["kind"] for f in d["features"]]
    pm = planned_three
    assert kinds.count("waypoint") == len(pm.waypoints) and kinds.count("target") == len(pm.mission.targets)
    for k in ("planned_path", "mission_legs", "footprint_swath", "start"):
        assert kinds.count(k) == 1
    swath = next(f for f in d["features"] if f["properties"]["kind"] == "footprint_swath")
    assert len(swath["geometry"]["coordinates"]) == len(pm.moves) + 1
    for f in d["features"]:
        if f["geometry"]["type"] == "Point":
            lon, lat = f["geometry"]["coordinates"][:2]
            # RFC 7946 order is [lon, lat]: near the CMAC site
            assert abs(lon - 149.166) < 0.05 and abs(lat + 35.355) < 0.05
    target = next(f for f in d["features"] if f["properties"]["kind"] == "target")
    t0 = pm.mission.targets[0]
    assert target["geometry"]["coordinates"] == [t0.lon_deg, t0.lat_deg]


def test_kml(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.kml"
    write_kml(path, plan_geometry(planned_three))
    validate_kml(path)
    root = ET.parse(path).getroot()
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    marks = root.findall(".//k:Placemark", ns)
    pm = planned_three
    assert len(marks) == 3 + len(pm.waypoints) + len(pm.mission.targets)
    polys = root.findall(".//k:Polygon", ns)
    assert len(polys) == len(pm.moves) + 1
    first = root.find(".//k:LineString/k:coordinates", ns)
    assert first is not None and first.text is not None
    lon, lat = (float(v) for v in first.text.split()[0].split(",")[:2])
    assert abs(lon - pm.mission.start.lon_deg) < 1e-7 and abs(lat - pm.mission.start.lat_deg) < 1e-7


def test_png_map(planned_three: PlannedMission) -> None:
    png = render_map_png(planned_three, dpi=60)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


@pytest.mark.parametrize(("field", "value"), [("order", 0), ("order", "T1"), ("order", [1, 2]),
                                              ("targets", 7), ("waypoints", {"seq": 1}),
                                              ("path.local_m", 3.5), ("path.latlon_deg", None)])
def test_a_summary_field_of_the_wrong_kind_is_named(planned_three: PlannedMission, tmp_path: Path,
                                                   field: str, value: object) -> None:
    """Found by the fuzz suite: ``"order": 0`` raised a TypeError (a traceback from ``replay``)."""
    good = tmp_path / "good.summary.json"
    write_summary(good, summary_dict(planned_three))
    d = json.loads(good.read_text())
    *parents, last = field.split(".")
    node = d
    for part in parents:
        node = node[part]
    node[last] = value
    bad = tmp_path / "bad.summary.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(InputError) as err:
        read_summary(bad)
    assert field in str(err.value) and "bad.summary.json" in str(err.value)
