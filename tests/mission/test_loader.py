"""Mission-file validation: every bad input gives one InputError naming file, field and value."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import load_mission, mission_from_dict

MISSIONS = Path(__file__).resolve().parents[2] / "missions"


def _good() -> dict[str, Any]:
    data = yaml.safe_load((MISSIONS / "three_targets.yaml").read_text())
    assert isinstance(data, dict)
    return data


def _set(d: dict[str, Any], path: str, value: Any) -> None:
    keys = path.replace("[", ".").replace("]", "").split(".")
    cur: Any = d
    for k in keys[:-1]:
        cur = cur[int(k)] if k.isdigit() else cur[k]
    last = keys[-1]
    if value is _DELETE:
        del cur[last]
    elif last.isdigit():
        cur[int(last)] = value
    else:
        cur[last] = value


_DELETE = object()

BAD = [
    # (field set, value, field path in the error, words in the message)
    ("colour", "red", "colour", "unknown field"),
    ("vehicle.airspeed", 22, "vehicle.airspeed", "unknown field"),
    ("targets[1].height", 3, "targets[1].height", "unknown field"),
    ("vehicle.airspeed_m_s", _DELETE, "vehicle.airspeed_m_s", "missing"),
    ("targets", _DELETE, "targets", "missing"),
    ("sensor", _DELETE, "sensor", "missing"),
    ("targets[2].lat", "north", "targets[2].lat", "number"),
    ("vehicle.airspeed_m_s", True, "vehicle.airspeed_m_s", "number"),
    ("targets[2].lat", 95.0, "targets[2].lat", "latitude"),
    ("targets[0].lon", -181.0, "targets[0].lon", "longitude"),
    ("start.lat", -91.0, "start.lat", "latitude"),
    ("targets[1].lat", -35.0, "targets[1]", "tangent plane"),
    ("sensor.width_m", 0, "sensor.width_m", "must be in [1, 10000] m"),
    ("sensor.length_m", -5, "sensor.length_m", "must be in"),
    ("vehicle.airspeed_m_s", 0, "vehicle.airspeed_m_s", "must be in [3, 100] m/s"),
    ("altitude_m", -10, "altitude_m", "must be in"),
    ("vehicle.min_turn_radius_m", 80, "vehicle.min_turn_radius_m", "only one"),
    ("vehicle.bank_limit_deg", _DELETE, "vehicle.bank_limit_deg", "min_turn_radius_m"),
    ("schema_version", 2, "schema_version", "unsupported"),
    ("schema_version", _DELETE, "schema_version", "missing"),
    ("targets", [], "targets", "non-empty"),
    ("targets[1].name", "T1", "targets[1].name", "duplicate"),
    ("planner.algorithm", "dijkstra", "planner.algorithm", "one of"),
    ("planner.step_rad", 3.0, "planner.step_rad", "must be in"),
    ("mission.end", "land", "mission.end", "one of"),
    ("mission.takeoff", "yes", "mission.takeoff", "true or false"),
    ("guidance.NAVL1_PERIOD", float("nan"), "guidance.NAVL1_PERIOD", "finite"),
    ("sensor.planning_margin_m", 50, "sensor.planning_margin_m", "half"),
    ("waypoints.acceptance_radius_m", 300, "waypoints.acceptance_radius_m", "must be in"),
    ("vehicle", [1, 2], "vehicle", "mapping"),
    ("start.takeoff_leg_m", 300, "start.takeoff_leg_m", "home"),
    ("planner.lookback", 1.5, "planner.lookback", "integer"),
    ("vehicle.climb_rate_m_s", 0, "vehicle.climb_rate_m_s", "must be in"),
]


@pytest.mark.parametrize("path, value, field, words", BAD,
                         ids=[f"{b[0]}=" + ("<deleted>" if b[1] is _DELETE else repr(b[1])) for b in BAD])
def test_bad_field(path: str, value: Any, field: str, words: str) -> None:
    data = _good()
    _set(data, path, value if value is _DELETE else copy.deepcopy(value))
    with pytest.raises(InputError) as exc:
        mission_from_dict(data, source="missions/bad.yaml")
    err = exc.value
    assert err.field == field, str(err)
    assert words in err.message, str(err)
    text = str(err)
    assert text.startswith("missions/bad.yaml: field '") and "\n" not in text
    if value is not _DELETE and field == path:
        assert repr(value) in text


def test_camera_and_length_together_refused() -> None:
    data = _good()
    data["sensor"]["camera"] = {"fov_along_deg": 60, "fov_across_deg": 40}
    with pytest.raises(InputError) as exc:
        mission_from_dict(data, source="m.yaml")
    assert exc.value.field == "sensor.camera"


def test_camera_footprint() -> None:
    data = _good()
    data["sensor"] = {"camera": {"fov_along_deg": 60, "fov_across_deg": 45}}
    data["altitude_m"] = 150
    m = mission_from_dict(data)
    assert m.sensor.length_m == pytest.approx(2 * 150 * 0.5773502691896257)
    assert m.sensor.width_m == pytest.approx(2 * 150 * 0.41421356237309503)


def test_home_form_puts_start_on_the_takeoff_leg() -> None:
    m = load_mission(MISSIONS / "camera_survey.yaml")
    assert m.start.home is not None and m.start.takeoff_leg_m == 550
    from lrta_mav.geo import LocalFrame
    e, n = LocalFrame(m.start.home.lat_deg, m.start.home.lon_deg).to_local(m.start.lat_deg, m.start.lon_deg)
    assert abs(float(e)) < 1e-6 and abs(float(n) - 550.0) < 1e-6


def test_defaults() -> None:
    data = _good()
    for k in ("guidance", "planner", "waypoints", "mission"):
        data.pop(k)
    m = mission_from_dict(data)
    assert m.guidance.navl1_period_s == 17 and m.guidance.wp_radius_m == 90
    assert m.planner.algorithm == "nilrta" and m.mission.autopilot == "ardupilot" and m.mission.end == "rtl"


@pytest.mark.parametrize("text, words", [
    ("schema_version: 1\nvehicle: [\n", r"line 3, column 1: cannot parse YAML"),
    ("", "empty"),
    ("- 1\n- 2\n", "mapping"),
])
def test_unparsable_files(tmp_path: Path, text: str, words: str) -> None:
    p = tmp_path / "m.yaml"
    p.write_text(text)
    with pytest.raises(InputError, match=words) as exc:
        load_mission(p)
    assert str(p) in str(exc.value)


def test_cli_bad_file_exit_2_one_line_no_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = _good()
    data["targets"][2]["lat"] = 123.0
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    code = main(["plan", str(p), "-o", str(out)])
    cap = capsys.readouterr()
    assert code == 2
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in cap.err
    assert str(p) in lines[0] and "targets[2].lat" in lines[0] and "123.0" in lines[0]
    assert not out.exists()


def test_cli_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["plan", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "o")])
    assert code == 2 and "no such file" in capsys.readouterr().err
