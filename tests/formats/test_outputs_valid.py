"""Every file ``plan`` writes, checked by a real parser (issue 10, text that reaches outputs)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from pymavlink import mavwp

from lrta_mav.commands.plan import output_files
from lrta_mav.formats.geojson import geojson_text
from lrta_mav.formats.kml import kml_text
from lrta_mav.formats.wpl import parse_wpl
from lrta_mav.items import items_digest
from lrta_mav.mission import PlannedMission
from lrta_mav.mission.outputs import plan_geometry
from tests.helpers.formats import strict_json, validate_geojson, validate_kml


@pytest.mark.parametrize("which", ["planned_three", "planned_camera"])
def test_every_output_parses(which: str, request: pytest.FixtureRequest, tmp_path: Path) -> None:
    pm: PlannedMission = request.getfixturevalue(which)
    files = output_files(pm, "m")
    for name, data in files.items():
        (tmp_path / name).write_bytes(data.encode() if isinstance(data, str) else data)
    validate_kml(tmp_path / "m.kml")
    validate_geojson(tmp_path / "m.geojson")
    summary = strict_json((tmp_path / "m.summary.json").read_text())
    plan = strict_json((tmp_path / "m.plan").read_text())
    assert plan["fileType"] == "Plan" and summary["format"] == "lrta-mav-summary"
    # .waypoints: pymavlink's own loader reads what we wrote, item for item
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(tmp_path / "m.waypoints")) == len(pm.items)
    for i, it in enumerate(pm.items):
        w = loader.wp(i)
        assert (w.command, w.frame) == (it.command, it.frame)
        assert abs(w.x - it.lat_deg) < 1e-7 and abs(w.y - it.lon_deg) < 1e-7
    # the summary's digest is that of the .waypoints written beside it
    assert summary["mission"]["items_digest"] == items_digest(parse_wpl((tmp_path / "m.waypoints").read_text()))
    assert (tmp_path / "m.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", ["bad\x00name", "esc\x1b[31mred", "\x01\x02\x7f", "tab\tand\nnewline",
                                  "]]><x/>&amp;<", "\ud800 lone surrogate", "\ufffe\uffff"])
def test_map_writers_survive_any_name(planned_three: PlannedMission, tmp_path: Path, name: str) -> None:
    # names are validated by the loader; the writers must still never produce a broken file
    geom = plan_geometry(planned_three)
    geom = dataclasses.replace(geom, name=name, targets=tuple(dataclasses.replace(t, name=name)
                                                              for t in geom.targets))
    (tmp_path / "m.kml").write_text(kml_text(geom), encoding="utf-8", errors="strict")
    root = validate_kml(tmp_path / "m.kml")
    assert root.tag.endswith("kml")
    (tmp_path / "m.geojson").write_text(geojson_text(geom), encoding="utf-8")
    d = validate_geojson(tmp_path / "m.geojson")
    assert d["name"] == name
