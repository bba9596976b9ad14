"""Numbers and names in a mission file: physical ranges, derived budgets, printable bounded names
(issue 10, numbers and text families), and ``plan``'s overall time budget."""

from __future__ import annotations

import dataclasses
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import mission_from_dict, plan_mission
from lrta_mav.mission.schema import MAX_NAME_CHARS, RANGES

ROOT = Path(__file__).resolve().parents[2]
MISSIONS = ROOT / "missions"


def _good() -> dict:
    return yaml.safe_load((MISSIONS / "three_targets.yaml").read_text())


def _set(data: dict, path: str, value: object) -> None:
    keys = re.split(r"\.|\[|\]\.?", path)
    keys = [k for k in keys if k]
    cur: object = data
    for k in keys[:-1]:
        cur = cur[int(k)] if k.isdigit() else cur.setdefault(k, {})  # type: ignore[index]
    last = keys[-1]
    if last.isdigit():
        cur[int(last)] = value  # type: ignore[index]
    else:
        cur[last] = value  # type: ignore[index]


def _one_line_exit_2(tmp_path: Path, data: dict, capsys: pytest.CaptureFixture[str], *extra: str) -> str:
    p = tmp_path / "m.yaml"
    p.write_text(yaml.safe_dump(data))
    t0 = time.process_time()
    code = main(["plan", str(p), "-o", str(tmp_path / "out"), *extra])
    assert time.process_time() - t0 < 20
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert not (tmp_path / "out").exists()
    return lines[0]


@pytest.mark.parametrize("path, value", [
    ("vehicle.airspeed_m_s", 1e-9), ("vehicle.airspeed_m_s", 1e9), ("sensor.length_m", 1e12),
    ("sensor.width_m", 1e-6), ("altitude_m", 1e7), ("vehicle.bank_limit_deg", 1e-6),
    ("planner.step_rad", 1e-6), ("guidance.WP_RADIUS", 1e9), ("start.home.alt_amsl_m", -1e6),
    ("vehicle.wind_m_s", 1e300), ("planner.time_limit_s", 1e300), ("waypoints.cross_track_tolerance_m", 1e-9),
    ("vehicle.climb_rate_m_s", 1e-12), ("start.lead_in_m", 1e15),
])
def test_out_of_range_numbers_are_refused_before_any_work(tmp_path: Path, path: str, value: float,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    data = _good()
    if path.startswith("start.home"):
        data["start"] = {"heading_deg": 0, "takeoff_leg_m": 500,
                         "home": {"lat": -35.36, "lon": 149.16, "alt_amsl_m": 584}}
    _set(data, path, value)
    line = _one_line_exit_2(tmp_path, data, capsys)
    rng = RANGES[path]
    assert f"field '{path}'" in line and f"must be in {rng.text()}" in line and repr(value) in line


def test_every_range_is_in_the_docs() -> None:
    doc = (ROOT / "docs" / "MISSIONS.md").read_text()
    for path, rng in RANGES.items():
        assert f"| `{path}` | {rng.text()} |" in doc, f"docs/MISSIONS.md has no range row for {path}"


def test_python_int_too_big_for_float() -> None:
    data = _good()
    data["vehicle"]["airspeed_m_s"] = 10 ** 400
    with pytest.raises(InputError, match="finite"):
        mission_from_dict(data)


def test_tree_depth_budget_says_what_to_change(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a small turn radius and a target 19 km away: about 10^5 moves of the tree
    data = _good()
    data["vehicle"] = {"airspeed_m_s": 3, "min_turn_radius_m": 5, "turn_radius_margin": 0}
    data["guidance"] = {"NAVL1_PERIOD": 1, "NAVL1_DAMPING": 0.6}
    data["planner"]["step_rad"] = 0.05
    lat, lon = data["start"]["lat"], data["start"]["lon"]
    # four targets 3 km (600 turn radii) apart, around the start: tens of thousands of moves
    data["targets"] = [{"name": f"T{i}", "lat": lat + dy, "lon": lon + dx}
                       for i, (dy, dx) in enumerate([(0.027, 0), (0, 0.033), (-0.027, 0), (0, -0.033)])]
    line = _one_line_exit_2(tmp_path, data, capsys)
    assert "budget" in line and "step" in line and "field 'targets'" in line
    data["targets"] = [{"name": "far", "lat": lat + 0.17, "lon": lon}]  # 3800 turn radii
    line = _one_line_exit_2(tmp_path, data, capsys)
    assert "turn radii away" in line and "closer" in line


def test_waypoint_count_budget(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    data = _good()
    data["waypoints"] = {"cross_track_tolerance_m": 0.5, "max_spacing_deg": 1}
    data["planner"]["step_rad"] = 1.5
    data["targets"] = [{"name": "far", "lat": data["start"]["lat"] + 0.1, "lon": data["start"]["lon"] + 0.1}]
    line = _one_line_exit_2(tmp_path, data, capsys)
    assert "mission items" in line and "cross_track_tolerance_m" in line


@pytest.mark.parametrize("name, words", [
    ("a\x00b", "U+0000"), ("esc\x1b[31m", "U+001B"), ("x\x01", "U+0001"), ("rtl\u202eevil", "U+202E"),
    ("line\nbreak", "U+000A"), ("n" * (MAX_NAME_CHARS + 1), "at most 64 characters"),
    ("n" * 100_000, "at most 64 characters"),
])
@pytest.mark.parametrize("where", ["name", "targets[0].name"])
def test_names_are_printable_and_bounded(tmp_path: Path, name: str, words: str, where: str,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    data = _good()
    _set(data, where, name)
    t0 = time.process_time()
    line = _one_line_exit_2(tmp_path, data, capsys)
    assert time.process_time() - t0 < 5  # a 100 KB name no longer takes minutes in the PNG
    assert f"field '{where}'" in line and words in line
    assert "\x1b" not in line and "\x00" not in line and len(line) < 600


def test_description_may_hold_lines_but_no_control_characters() -> None:
    data = _good()
    data["description"] = "first line\nsecond\tline"
    assert mission_from_dict(data).description.startswith("first line")
    data["description"] = "bell\x07"
    with pytest.raises(InputError, match="U\\+0007"):
        mission_from_dict(data)


def test_unicode_names_are_fine(tmp_path: Path) -> None:
    data = _good()
    data["name"] = "Zielgebiet Süd – Baum 3"
    data["targets"][0]["name"] = "木"
    m = mission_from_dict(data)
    assert m.name == "Zielgebiet Süd – Baum 3" and m.targets[0].name == "木"


def test_unprintable_file_stem_gives_a_clean_default_name() -> None:
    data = _good()
    del data["name"]
    assert mission_from_dict(data, source="dir/bad\x1bname.yaml").name == "bad?name"


#: ``python -m lrta_mav`` with the command's clock counting the process's CPU time: ``plan``'s budget
#: is wall time, which on a busy machine stretches with the share of a core the command does not
#: get; on this clock the budget is checked as on a machine that gives the command a whole core.
_CPU_CLOCK_CLI = ("import sys, time; time.monotonic = time.process_time; "
                  "from lrta_mav.cli import main; sys.exit(main(sys.argv[1:]))")


def test_time_budget_is_honoured(tmp_path: Path) -> None:
    """eight_targets with LRTA* and a 1000 s search limit, but a 6 s overall budget."""
    out = tmp_path / "o"
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-c", _CPU_CLOCK_CLI, "plan", str(MISSIONS / "eight_targets.yaml"), "-o",
                        str(out), "--algorithm", "lrta", "--time-limit", "1000", "--time-budget", "6"],
                       capture_output=True, text=True, timeout=600)
    wall = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    m = re.search(r"time: ([0-9.]+) s of the 6 s budget", r.stdout)
    assert m, r.stdout
    # documented tolerance: within the budget + 2 s from the command's start (imports not counted),
    # on a machine that gives the command a whole core (here: its own CPU time)
    assert float(m.group(1)) <= 6 + 2.0, r.stdout
    prep = re.search(r"and ([0-9.]+) s of one-off planner preparation", r.stdout)
    assert prep, r.stdout
    # the process as a whole in wall time, with a wide margin for a loaded machine; a cold cache's
    # one-off kernel build (about 30 s, reported apart) comes on top of the budget
    assert wall < 300, (r.stdout, wall)
    summary = json.loads((out / "eight_targets.summary.json").read_text())
    assert summary["planner"]["status"] in ("stopped:deadline", "converged")


def test_deadline_in_the_library(tmp_path: Path) -> None:
    from lrta_mav.mission import load_mission

    m = load_mission(MISSIONS / "eight_targets.yaml")
    t0, c0 = time.monotonic(), time.process_time()
    pm = plan_mission(m, algorithm="lrta", time_limit_s=1000, deadline=time.monotonic() + 4)
    wall = time.monotonic() - t0
    slowdown = max(1.0, wall / max(time.process_time() - c0, 1e-3))  # a busy machine: see above
    assert wall < 4 + 2.0 * slowdown, (wall, slowdown)
    assert pm.result is not None and pm.result.status in ("stopped:deadline", "converged")


def test_one_off_preparation_does_not_eat_the_search_budget(monkeypatch) -> None:
    """A cold first run (kernels compiled, tables built: 30 s seen) used to leave the search 0.0 s of
    a 20 s budget and fly the initial path; the deadline now moves by the preparation's time."""
    import lrta_mav.planner
    from lrta_mav.mission import load_mission

    real = lrta_mav.planner.prepare
    calls: list[float] = []

    def slow_prepare(*args: object, **kw: object):
        t0 = time.perf_counter()
        search = real(*args, **kw)  # type: ignore[arg-type]
        if not calls:
            time.sleep(3.0)  # what a first run's compilation costs, in wall time (once: then cached)
        calls.append(time.perf_counter() - t0)
        return dataclasses.replace(search, prepare_s=calls[-1])

    monkeypatch.setattr(lrta_mav.planner, "prepare", slow_prepare)
    m = load_mission(MISSIONS / "eight_targets.yaml")
    pm = plan_mission(m, algorithm="lrta", time_limit_s=1000, deadline=time.monotonic() + 4.0)
    assert calls[0] >= 3.0 and pm.result is not None
    # budget 4 s, reserve 2 s: the search still gets its ~2 s (before: stopped:deadline at once) and
    # converges in them on this mission (0.2 s warm)
    st = pm.result.stats
    assert pm.result.status == "converged" or (pm.result.status == "stopped:deadline" and st.time_s >= 1.0), \
        (pm.result.status, calls, st)
