"""Bad scenario files get one clear error naming the file, field and value (exit 2, no traceback)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.planner import load_scenario, scenario_from_dict

GOOD = {"turn_radius": 1.0, "step": 0.3, "lookback": 2, "footprint": {"length": 1.2, "width": 0.5},
        "start": {"x": 0.0, "y": 0.0, "heading": 0.5}, "targets": [[0.5, 0.5], [-0.4, 0.9]]}


def _with(path: str, value):
    d = json.loads(json.dumps(GOOD))
    keys = path.split(".")
    cur = d
    for k in keys[:-1]:
        cur = cur[k]
    if value is KeyError:
        del cur[keys[-1]]
    else:
        cur[keys[-1]] = value
    return d


BAD = [
    ("step", KeyError, "step", "missing"),
    ("step", 0.0, "step", "[0.01, 1.5708] rad"),
    ("step", 2.0, "step", "[0.01, 1.5708] rad"),
    ("step", "0.2", "step", "number"),
    ("step", float("nan"), "step", "finite"),
    ("turn_radius", -1.0, "turn_radius", "positive"),
    ("footprint.width", 0, "footprint.width", "positive"),
    ("footprint.length", -1.2, "footprint.length", "positive"),
    ("footprint.depth", 3, "footprint.depth", "unknown"),
    ("start.heading", KeyError, "start.heading", "missing"),
    ("start.x", True, "start.x", "number"),
    ("start", [0, 0], "start", "mapping"),
    ("targets", [], "targets", "non-empty"),
    ("targets", [[0.1]], "targets[0]", "[x, y]"),
    ("targets", [[0.1, float("inf")]], "targets[0][1]", "finite"),
    ("lookback", -1, "lookback", "[0, 100] moves"),
    ("lookback", 1.5, "lookback", "integer"),
    ("colour", "red", "colour", "unknown"),
    # issue 10: every number within a documented range before any work starts
    ("step", 10**400, "step", "out of range"),
    ("turn_radius", 10**400, "turn_radius", "out of range"),
    ("step", 1e-6, "step", "[0.01, 1.5708] rad"),
    ("targets", [[1.4e6, 0.0]], "targets[0][0]", "[-1000, 1000] R_t"),
    ("targets", [[0.5, -(10**400)]], "targets[0][1]", "out of range"),
    ("start.x", 5e4, "start.x", "[-1000, 1000] R_t"),
    ("start.heading", 1e300, "start.heading", "[-100, 100] rad"),
    ("lookback", 10**30, "lookback", "[0, 100] moves"),
    ("max_depth", 10**9, "max_depth", "[1, 20000] moves"),
    ("footprint.length", 1e12, "footprint.length", "[0.001, 100] R_t"),
    ("footprint.width", 1e-9, "footprint.width", "[0.001, 100] R_t"),
    ("wind", [0.9, 0.0], "wind", "|w|"),
]


@pytest.mark.parametrize("path,value,field,words", BAD, ids=[b[0] + "-" + repr(b[1]) for b in BAD])
def test_bad_fields_name_field_and_value(path, value, field, words):
    with pytest.raises(InputError) as ei:
        scenario_from_dict(_with(path, value), source="scn.yaml")
    msg = str(ei.value)
    assert msg.startswith("scn.yaml: ")
    assert f"'{field}'" in msg
    assert words in msg


def test_good_yaml_and_json_load_alike(tmp_path):
    import yaml

    (tmp_path / "a.yaml").write_text(yaml.safe_dump(GOOD))
    (tmp_path / "a.json").write_text(json.dumps(GOOD))
    assert load_scenario(tmp_path / "a.yaml") == load_scenario(tmp_path / "a.json")


def test_unparsable_and_missing_files(tmp_path, capsys):
    (tmp_path / "bad.yaml").write_text("step: [1, 2\n")
    assert main(["solve", str(tmp_path / "bad.yaml")]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml" in err and "cannot parse" in err and len(err.strip().splitlines()) == 1
    assert main(["solve", str(tmp_path / "nope.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_cli_bad_field_one_line_exit_2_no_traceback(tmp_path):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(_with("step", -0.2)))
    out = subprocess.run([sys.executable, "-m", "lrta_mav", "solve", str(p)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr
    assert "s.json" in lines[0] and "'step'" in lines[0] and "-0.2" in lines[0]


def test_lengths_are_ranged_in_turn_radii():
    # a 50 m turn radius: a 1.2 x 0.5 R_t footprint in metres and targets 800 R_t away are fine
    d = {**GOOD, "turn_radius": 50.0, "footprint": {"length": 60.0, "width": 25.0},
         "targets": [[40_000.0, 0.0]], "step": 0.5}
    assert scenario_from_dict(d).targets == ((40_000.0, 0.0),)
    with pytest.raises(InputError, match="after dividing by turn_radius"):
        scenario_from_dict({**d, "targets": [[60_000.0, 0.0]]})


def test_a_tree_deeper_than_the_budget_is_refused_with_what_to_change():
    d = {**GOOD, "step": 0.01, "targets": [[900.0, 0.0], [-900.0, 0.0]]}
    with pytest.raises(InputError) as ei:
        scenario_from_dict(d, source="far.yaml")
    msg = str(ei.value)
    assert "far.yaml" in msg and "moves" in msg and "budget of 20,000" in msg and "larger step" in msg


def test_programmatic_scenarios_are_checked_by_solve():
    from lrta_mav.planner import Pose, Scenario, solve

    bad = Scenario(targets=((0.5, 0.5),), start=Pose(0.0, 0.0, 0.0), step=1e-6)
    with pytest.raises(InputError, match="step"):
        solve(bad, "lrta")


def test_huge_integer_in_a_scenario_file_is_one_line_exit_2(tmp_path):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(GOOD).replace('"step": 0.3', '"step": ' + "9" * 400))
    out = subprocess.run([sys.executable, "-m", "lrta_mav", "solve", str(p)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr and "s.json" in lines[0]
