"""QGroundControl .plan: required fields, round trip through read_plan, bad files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lrta_mav.errors import InputError
from lrta_mav.formats.plan import parse_plan, plan_dict, read_plan, write_plan
from lrta_mav.formats.wpl import read_wpl, write_wpl
from lrta_mav.items import MissionItem
from lrta_mav.mission import PlannedMission


def _same(a: MissionItem, b: MissionItem) -> None:
    assert (a.seq, a.command, a.frame, a.autocontinue) == (b.seq, b.command, b.frame, b.autocontinue)
    for x, y in ((a.param1, b.param1), (a.param2, b.param2), (a.param3, b.param3), (a.param4, b.param4),
                 (a.lat_deg, b.lat_deg), (a.lon_deg, b.lon_deg), (a.alt_m, b.alt_m)):
        assert x == y


def test_plan_fields(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.plan"
    write_plan(path, planned_three.items, autopilot="ardupilot", cruise_speed_m_s=22.0)
    d = json.loads(path.read_text())
    assert d["fileType"] == "Plan" and d["version"] == 1 and isinstance(d["groundStation"], str)
    m = d["mission"]
    assert m["version"] == 2 and m["firmwareType"] == 3 and m["vehicleType"] == 1
    assert m["cruiseSpeed"] == 22.0 and isinstance(m["hoverSpeed"], (int, float))
    home = planned_three.items[0]
    assert m["plannedHomePosition"] == [home.lat_deg, home.lon_deg, home.alt_m]
    assert len(m["items"]) == len(planned_three.items) - 1  # home is not an item in a .plan
    for j, (it, src) in enumerate(zip(m["items"], planned_three.items[1:], strict=True), start=1):
        assert it["type"] == "SimpleItem" and it["doJumpId"] == j
        assert it["command"] == src.command and it["frame"] == src.frame
        assert isinstance(it["autoContinue"], bool) and it["autoContinue"]
        assert len(it["params"]) == 7 and it["params"][4] == src.lat_deg and it["params"][5] == src.lon_deg
    assert d["geoFence"] == {"version": 2, "circles": [], "polygons": []}
    assert d["rallyPoints"] == {"version": 2, "points": []}


def test_round_trip_ardupilot(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.plan"
    write_plan(path, planned_three.items, autopilot="ardupilot")
    back = read_plan(path)
    assert len(back) == len(planned_three.items)
    for a, b in zip(back, planned_three.items, strict=True):
        _same(a, b)
    assert back[0].current == 1


def test_waypoints_to_plan_to_items(planned_camera: PlannedMission, tmp_path: Path) -> None:
    wpl = tmp_path / "m.waypoints"
    write_wpl(wpl, planned_camera.items)
    items = read_wpl(wpl)
    plan = tmp_path / "m.plan"
    write_plan(plan, items)
    for a, b in zip(read_plan(plan), items, strict=True):
        _same(a, b)


def test_round_trip_px4(planned_three: PlannedMission) -> None:
    body = tuple(it.with_seq(i) for i, it in enumerate(planned_three.items[1:]))
    text = json.dumps(plan_dict(body, autopilot="px4", home=(1.0, 2.0, 3.0)))
    d = json.loads(text)
    assert d["mission"]["firmwareType"] == 12 and d["mission"]["plannedHomePosition"] == [1.0, 2.0, 3.0]
    back = parse_plan(text)
    assert len(back) == len(body)
    for a, b in zip(back, body, strict=True):
        _same(a, b)


def test_px4_needs_home() -> None:
    with pytest.raises(InputError):
        plan_dict([MissionItem(seq=0, command=16)], autopilot="px4")


def _base() -> dict:
    return {"fileType": "Plan", "version": 1, "groundStation": "x",
            "mission": {"version": 2, "firmwareType": 12, "vehicleType": 1, "cruiseSpeed": 15,
                        "hoverSpeed": 5, "plannedHomePosition": [1, 2, 3],
                        "items": [{"type": "SimpleItem", "command": 16, "frame": 3, "autoContinue": True,
                                   "doJumpId": 1, "params": [0, 5, 0, None, 1.5, 2.5, 100]}]},
            "geoFence": {"version": 2, "circles": [], "polygons": []},
            "rallyPoints": {"version": 2, "points": []}}


def test_null_param_reads_as_zero() -> None:
    (it,) = parse_plan(json.dumps(_base()))
    assert it.param4 == 0.0 and it.param2 == 5.0 and it.lat_deg == 1.5 and it.alt_m == 100.0


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d.update(fileType="Other"), "fileType"),
    (lambda d: d.pop("mission"), "mission"),
    (lambda d: d["mission"]["items"][0].update(params=[0, 0, 0]), "mission.items[0].params"),
    (lambda d: d["mission"]["items"][0].update(command="16"), "mission.items[0].command"),
    (lambda d: d["mission"]["items"][0].update(type="ComplexItem"), "mission.items[0].type"),
    (lambda d: d["mission"]["items"][0]["params"].__setitem__(4, "a"), "mission.items[0].params[4]"),
    (lambda d: d["mission"]["items"][0].pop("autoContinue"), "mission.items[0].autoContinue"),
])
def test_bad_plan_names_the_field(mutate, field: str) -> None:  # type: ignore[no-untyped-def]
    d = _base()
    mutate(d)
    with pytest.raises(InputError) as exc:
        parse_plan(json.dumps(d), source="bad.plan")
    assert exc.value.field == field and "bad.plan" in str(exc.value)


def test_not_json(tmp_path: Path) -> None:
    p = tmp_path / "x.plan"
    p.write_text("{nope")
    with pytest.raises(InputError, match="not JSON"):
        read_plan(p)
