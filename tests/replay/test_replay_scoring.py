"""Replay scores the plan, not the whole flight (issue 12 part 3), says what a bad log path is,
reads logs whose timestamps are all 0 / all 0xFF, and exits 8 when the mission was not achieved
(issue 10)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import EXIT_MISSION_NOT_ACHIEVED, InputError
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.telemetry.tlog import read_tlog
from tests.helpers.tlog_records import join, records

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "three_targets.yaml"


@pytest.fixture(scope="module")
def flown(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """three_targets planned (summary JSON) and flown in the model (tlog)."""
    d = tmp_path_factory.mktemp("plan")
    assert main(["plan", str(MISSION), "-o", str(d / "out")]) == 0
    out = d / "three.tlog"
    assert main(["simulate", str(MISSION), "-o", str(out)]) == 0
    return d / "out" / "three_targets.summary.json", out


def test_targets_are_scored_inside_the_planned_window(flown: tuple[Path, Path]) -> None:
    _summary, tlog = flown
    rep = replay(read_tlog(tlog), load_plan(MISSION))
    assert rep.targets_seen == 3 and rep.achieved
    win = rep.window
    assert win.complete and win.start_s is not None and win.end_s is not None
    for t in rep.targets:
        assert t.first_seen_s is not None and win.start_s <= t.first_seen_s <= win.end_s
    # roll: the window's maximum is never above the whole log's (RTL and lead-in turns are outside)
    assert rep.max_roll_deg <= rep.max_roll_whole_flight_deg


def test_a_target_seen_only_outside_the_window_is_not_counted(flown: tuple[Path, Path], tmp_path: Path) -> None:
    summary, tlog = flown
    s = json.loads(summary.read_text())
    # a target beside the take-off point (home = the lead-in start): seen during take-off / RTL only
    lead = next(w for w in s["waypoints"] if w["role"] == "lead_in")
    s["targets"].append({**s["targets"][0], "name": "EARLY", "x_m": lead["x_m"], "y_m": lead["y_m"]})
    p = tmp_path / "early.summary.json"
    p.write_text(json.dumps(s))
    rep = replay(read_tlog(tlog), load_plan(p))
    early = next(t for t in rep.targets if t.name == "EARLY")
    assert not early.seen and early.seen_outside
    assert early.margin_outside_m is not None and early.margin_outside_m > 0
    assert not rep.achieved
    assert main(["replay", str(tlog), "--plan", str(p)]) == EXIT_MISSION_NOT_ACHIEVED


def test_replay_exits_8_when_no_target_was_seen(flown: tuple[Path, Path], tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    summary, tlog = flown
    s = json.loads(summary.read_text())
    for t in s["targets"]:
        t["x_m"] += 3000.0
    p = tmp_path / "far.summary.json"
    p.write_text(json.dumps(s))
    out = tmp_path / "report.json"
    assert main(["replay", str(tlog), "--plan", str(p), "--out", str(out)]) == EXIT_MISSION_NOT_ACHIEVED
    assert "MISSION NOT ACHIEVED" in capsys.readouterr().out
    d = json.loads(out.read_text())
    assert d["targets_seen"] == 0 and d["achieved"] is False
    assert main(["replay", str(tlog), "--plan", str(summary), "-o", str(out)]) == 0


@pytest.mark.parametrize("stamp", [0, 0xFFFF_FFFF_FFFF_FFFF])
def test_log_with_implausible_timestamps_still_has_its_positions(flown: tuple[Path, Path], tmp_path: Path,
                                                                  stamp: int) -> None:
    _summary, tlog = flown
    bad = tmp_path / "stamps.tlog"
    bad.write_bytes(join([(stamp, frame) for _t, frame in records(tlog.read_bytes())]))  # every record restamped
    track = read_tlog(bad)
    good = read_tlog(tlog)
    assert track.n_samples == good.n_samples
    assert any("timestamps are not plausible" in w for w in track.warnings)
    rep = replay(track, load_plan(MISSION))
    assert rep.targets_seen == 3
    assert rep.duration_s == pytest.approx(replay(good, load_plan(MISSION)).duration_s, abs=0.5)


def test_a_directory_or_device_given_as_a_log_says_what_it_is(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="is a folder"):
        read_tlog(tmp_path)
    with pytest.raises(InputError, match="character device"):
        read_tlog("/dev/null")
    with pytest.raises(InputError, match="no such file"):
        read_tlog(tmp_path / "missing.tlog")


def test_the_estimated_wind_is_reported_beside_the_planned_one(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "windy.tlog"
    assert main(["simulate", str(MISSION), "-o", str(out), "--wind-speed", "8", "--wind-from", "200"]) == 0
    capsys.readouterr()
    main(["replay", str(out), "--plan", str(MISSION), "--json", "--wind-speed", "8", "--wind-from", "200"])
    d = json.loads(capsys.readouterr().out)
    est = d["wind"]["estimated"]
    assert est["method"] == "ground vs air"
    assert est["speed_m_s"] == pytest.approx(8.0, abs=0.5)
    assert abs((est["from_deg"] - 200.0 + 180.0) % 360.0 - 180.0) < 5.0
    assert d["wind"]["planned"] == {"speed_m_s": 8.0, "from_deg": 200.0}
