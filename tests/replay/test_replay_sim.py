"""Replay of simulated flights: a planned mission flown in the model, and damaged logs."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.sim.run import simulate
from lrta_mav.sim.telemetry import tlog_bytes
from lrta_mav.telemetry.tlog import read_tlog
from tests.helpers.tlog_records import join, msgid, records
from tests.sim.helpers import square_mission

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "three_targets.yaml"


@pytest.fixture(scope="module")
def flown(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The three-target example mission flown by ``lrta-mav simulate``."""
    out = tmp_path_factory.mktemp("sim") / "three.tlog"
    assert main(["simulate", str(MISSION), "--out", str(out)]) == 0
    return out


def test_planned_mission_flown_in_the_model_sees_every_target(flown: Path, capsys: pytest.CaptureFixture[str]
                                                             ) -> None:
    assert main(["replay", str(flown), "--plan", str(MISSION), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["targets_total"] == 3 and d["targets_seen"] == 3
    assert all(t["margin_m"] > 0 for t in d["targets"])
    assert d["waypoints_skipped"] == 0 and d["waypoints_not_reached"] == 0
    assert d["cross_track_m"]["rms"] < 30.0
    assert d["length_m"]["flown"] == pytest.approx(d["length_m"]["planned"], rel=0.25)
    assert d["warnings"] == []


def test_replay_against_the_plan_summary_and_plot(flown: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", str(MISSION), "-o", str(tmp_path / "p")]) == 0
    capsys.readouterr()
    summary = tmp_path / "p" / "three_targets.summary.json"
    png = tmp_path / "track.png"
    assert main(["replay", str(flown), "--plan", str(summary), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "targets: 3 of 3 seen" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_target_missed_when_the_footprint_is_far(flown: Path) -> None:
    plan = load_plan(MISSION)
    from dataclasses import replace

    from lrta_mav.replay.plan import PlanTarget

    far = replace(plan, targets=(*plan.targets, PlanTarget("FAR", 5000.0, 5000.0)))
    rep = replay(read_tlog(flown), far)
    res = {t.name: t for t in rep.targets}
    assert not res["FAR"].seen and res["FAR"].margin_m is not None and res["FAR"].margin_m < 0
    assert res["FAR"].closest_m > 5000.0
    assert res["FAR"].first_seen_s is None


@pytest.fixture(scope="module")
def square_raw() -> bytes:
    return tlog_bytes(simulate(square_mission()))


def test_truncated_log_gives_partial_results_with_a_warning(tmp_path: Path, square_raw: bytes) -> None:
    p = tmp_path / "cut.tlog"
    p.write_bytes(square_raw[: len(square_raw) // 2 + 7])
    tr = read_tlog(p)
    assert 0 < tr.n_samples
    assert any("truncated" in w for w in tr.warnings)
    rep = replay(tr, load_plan_for_square(tmp_path))
    assert any(w.status == "not reached" for w in rep.waypoints)


def load_plan_for_square(tmp_path: Path):  # type: ignore[no-untyped-def]
    from lrta_mav.formats.wpl import write_wpl

    wp = tmp_path / "square.waypoints"
    write_wpl(wp, square_mission())
    return load_plan(wp)


@pytest.mark.parametrize("where", ["middle", "start", "bitflips"])
def test_garbage_bytes_are_skipped_with_a_warning(tmp_path: Path, square_raw: bytes, where: str) -> None:
    import random

    rng = random.Random(6)
    recs = records(square_raw)
    junk = bytes(rng.randrange(256) for _ in range(300))
    mid = len(recs) // 2
    if where == "middle":
        raw = join(recs[:mid]) + junk + join(recs[mid:])
    elif where == "start":
        raw = junk + square_raw
    else:
        b = bytearray(square_raw)
        for _ in range(20):
            b[rng.randrange(len(b))] ^= 0x10
        raw = bytes(b)
    p = tmp_path / "junk.tlog"
    p.write_bytes(raw)
    tr = read_tlog(p)
    clean = read_tlog_bytes(tmp_path, square_raw)
    assert any("unreadable" in w or "garbage" in w for w in tr.warnings)
    assert tr.n_samples >= clean.n_samples - 25
    rep = replay(tr, load_plan_for_square(tmp_path))
    assert sum(w.status == "reached" for w in rep.waypoints) >= len(rep.waypoints) - 1


def read_tlog_bytes(tmp_path: Path, raw: bytes):  # type: ignore[no-untyped-def]
    p = tmp_path / "clean.tlog"
    p.write_bytes(raw)
    return read_tlog(p)


@pytest.mark.parametrize("jump_us, words", [(3_600_000_000, "jumps forward"), (-600_000_000, "backwards")])
def test_time_jump_is_reported_and_file_order_kept(tmp_path: Path, square_raw: bytes, jump_us: int,
                                                   words: str) -> None:
    recs = records(square_raw)
    mid = len(recs) // 2
    recs = recs[:mid] + [(t + jump_us, f) for t, f in recs[mid:]]  # +1 h / -10 min
    p = tmp_path / "jump.tlog"
    p.write_bytes(join(recs))
    tr = read_tlog(p)
    assert any(words in w for w in tr.warnings)
    rep = replay(tr, load_plan_for_square(tmp_path))
    assert all(w.status == "reached" for w in rep.waypoints)
    assert rep.duration_s < 1000.0  # the autopilot clock, not the jumped log clock


def test_missing_message_types(tmp_path: Path, square_raw: bytes) -> None:
    recs = records(square_raw)
    # no GLOBAL_POSITION_INT (33): the track comes from GPS_RAW_INT (24)
    p = tmp_path / "nogpi.tlog"
    p.write_bytes(join([r for r in recs if msgid(r[1]) != 33]))
    tr = read_tlog(p)
    assert tr.position_source == "GPS_RAW_INT" and tr.n_samples > 100
    assert any("GPS_RAW_INT" in w for w in tr.warnings)
    # no ATTITUDE (30) and no MISSION_ITEM_REACHED (46): warnings, heading from hdg
    p2 = tmp_path / "noatt.tlog"
    p2.write_bytes(join([r for r in recs if msgid(r[1]) not in (30, 46)]))
    tr2 = read_tlog(p2)
    assert any("ATTITUDE" in w for w in tr2.warnings) and any("MISSION_ITEM_REACHED" in w for w in tr2.warnings)
    plan = load_plan_for_square(tmp_path)
    rep = replay(tr2, plan)
    assert all(w.status == "not reached" for w in rep.waypoints)
    # the legs are still known from MISSION_CURRENT: same window as the whole log
    full = replay(read_tlog_bytes(tmp_path, square_raw), plan)
    assert rep.window.method == "MISSION_CURRENT" and rep.window.complete
    assert not any("closest approach" in w for w in rep.warnings)
    assert rep.window_samples == full.window_samples
    assert rep.xtrack_max_m == pytest.approx(full.xtrack_max_m, abs=0.5)
    # without MISSION_CURRENT (42) as well: closest approach to the path's ends, with a warning
    p2b = tmp_path / "nocur.tlog"
    p2b.write_bytes(join([r for r in recs if msgid(r[1]) not in (30, 46, 42)]))
    rep2 = replay(read_tlog(p2b), plan)
    assert rep2.window.method == "closest approach"
    assert any("closest approach" in w for w in rep2.warnings)
    # no position at all: one clear error
    p3 = tmp_path / "nopos.tlog"
    p3.write_bytes(join([r for r in recs if msgid(r[1]) not in (33, 24)]))
    with pytest.raises(InputError, match="no GLOBAL_POSITION_INT or GPS_RAW_INT"):
        read_tlog(p3)


@pytest.mark.parametrize("content", [b"", b"not a tlog at all" * 10])
def test_unusable_files_give_one_line_error_exit_2(tmp_path: Path, content: bytes) -> None:
    p = tmp_path / "bad.tlog"
    p.write_bytes(content)
    r = subprocess.run([sys.executable, "-m", "lrta_mav", "replay", str(p), "--plan", str(MISSION)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.strip().count("\n") == 0 and "bad.tlog" in r.stderr


def test_simulate_rejects_bad_arguments(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(MISSION), "--out", str(tmp_path / "x.tlog"), "--wind-speed", "-3"]) == 2
    assert "--wind-speed" in capsys.readouterr().err
    assert not (tmp_path / "x.tlog").exists()
    assert main(["simulate", str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "x.tlog")]) == 2
