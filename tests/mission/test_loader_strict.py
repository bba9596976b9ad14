"""Mission and scenario files through the strict loader (issue 10, YAML and files families)."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import load_mission

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
THREE = (MISSIONS / "three_targets.yaml").read_text()


def _cli_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _with(tmp_path: Path, text: str, name: str = "m.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_duplicate_altitude_is_an_error_naming_both_lines(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert "\naltitude_m: 100\n" in THREE
    lines = THREE.splitlines()
    first = lines.index("altitude_m: 100") + 1
    p = _with(tmp_path, THREE + "altitude_m: 120\n")
    line = _cli_error(capsys, ["plan", str(p), "-o", str(tmp_path / "o")])
    assert str(p) in line and "duplicate key 'altitude_m'" in line
    assert f"line {len(lines) + 1}" in line and f"first at line {first}" in line
    assert not (tmp_path / "o").exists()


def test_second_vehicle_section_is_an_error(tmp_path: Path) -> None:
    p = _with(tmp_path, THREE + "vehicle:\n  airspeed_m_s: 30\n  bank_limit_deg: 45\n")
    with pytest.raises(InputError, match="duplicate key 'vehicle'"):
        load_mission(p)


@pytest.mark.parametrize("literal", ["1:40", "1_00"])
def test_yaml11_numbers_are_not_numbers(tmp_path: Path, literal: str,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    p = _with(tmp_path, THREE.replace("altitude_m: 100", f"altitude_m: {literal}"))
    line = _cli_error(capsys, ["plan", str(p), "-o", str(tmp_path / "o")])
    assert "field 'altitude_m'" in line and "must be a number" in line and repr(literal) in line


def test_bom_mission_and_json_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "bom.yaml"
    p.write_bytes(b"\xef\xbb\xbf" + THREE.encode())
    assert load_mission(p).altitude_m == 100
    scen = {"turn_radius": 1, "step": 0.3, "footprint": {"length": 1.2, "width": 0.5},
            "start": {"x": 0, "y": 0, "heading": 0}, "targets": [[0.5, 2.0]]}
    s = tmp_path / "s.json"
    s.write_bytes(b"\xef\xbb\xbf" + json.dumps(scen).encode())
    assert main(["solve", str(s), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] in ("converged", "no_improvement")


def test_400_digit_integer_in_mission(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = _with(tmp_path, THREE.replace("airspeed_m_s: 22", "airspeed_m_s: " + "9" * 400))
    line = _cli_error(capsys, ["plan", str(p), "-o", str(tmp_path / "o")])
    assert str(p) in line and "400 digits" in line and "line " in line


def test_400_digit_integer_in_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = _with(tmp_path, "turn_radius: 1\nstep: " + "1" * 400 + "\nfootprint: {length: 1.2, width: 0.5}\n"
                        "start: {x: 0, y: 0, heading: 0}\ntargets: [[0.5, 2.0]]\n", "s.yaml")
    assert "400 digits" in _cli_error(capsys, ["solve", str(p)])
    p = _with(tmp_path, '{"turn_radius": 1, "step": 0.2, "footprint": {"length": 1.2, "width": 0.5}, '
                        '"start": {"x": 0, "y": 0, "heading": 0}, "targets": [[' + "7" * 400 + ', 2]]}', "s.json")
    assert "400 digits" in _cli_error(capsys, ["solve", str(p)])


def test_alias_bomb_in_description_is_quick(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bomb = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    bomb += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
    text = THREE.replace("description:", "x_bomb:\n" + "\n".join("  " + b for b in bomb) + "\ndescription:", 1)
    text = text.replace("\ndescription: ", "\ndescription: *a8\nignored: ", 1)
    p = _with(tmp_path, text)
    t0 = time.process_time()
    line = _cli_error(capsys, ["plan", str(p), "-o", str(tmp_path / "o")])
    assert time.process_time() - t0 < 5.0
    assert "alias" in line and len(line) < 500


def test_deep_nesting(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = _with(tmp_path, THREE.replace("description:", "description: " + "[" * 20000 + "]" * 20000 + "\nx:", 1))
    assert "nested more than" in _cli_error(capsys, ["plan", str(p), "-o", str(tmp_path / "o")])


@pytest.mark.parametrize("kind", ["dir", "fifo", "urandom", "zero"])
def test_mission_path_is_not_a_file(tmp_path: Path, kind: str, capsys: pytest.CaptureFixture[str]) -> None:
    if kind == "dir":
        path, words = str(tmp_path), "is a folder"
    elif kind == "fifo":
        path, words = str(tmp_path / "p.yaml"), "named pipe"
        os.mkfifo(path)
    else:
        path, words = f"/dev/{kind}", "character device"
        if not os.path.exists(path):
            pytest.skip(f"no {path}")
    line = _cli_error(capsys, ["plan", path, "-o", str(tmp_path / "o")])
    assert path in line and words in line
