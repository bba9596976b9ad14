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
