"""Cross-track window and leg projection: only the planned path, each sample against its own leg.

A synthetic flight over a self-crossing plan (known offsets, so the expected figures follow from
the construction), logs without the last MISSION_ITEM_REACHED, and plans of every kind.
"""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.cli import main
from lrta_mav.formats.wpl import write_wpl
from lrta_mav.geo import LocalFrame
from lrta_mav.items import (
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    MAV_FRAME_GLOBAL,
    MissionItem,
)
from lrta_mav.replay.analysis import distance_to_polyline, replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.telemetry.tlog import read_tlog

HOME = (-35.363261, 149.165230, 584.0)
ROOT = Path(__file__).resolve().parents[2]
#: A bow-tie: leg 4 (D -> E, southbound at x = 500) crosses leg 1 (A -> B, eastbound at y = 0).
CORNERS = [(0.0, 0.0), (1000.0, 0.0), (1000.0, 600.0), (500.0, 600.0), (500.0, -600.0), (0.0, -600.0)]
FIRST_SEQ = 2
OFFSET_M = 40.0  # flown east of leg 4


def _items() -> list[MissionItem]:
    fr = LocalFrame(HOME[0], HOME[1])
    items = [MissionItem(0, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, lat_deg=HOME[0], lon_deg=HOME[1],
                         alt_m=HOME[2], current=1),
             MissionItem(1, MAV_CMD_NAV_TAKEOFF, param1=15.0, lat_deg=HOME[0], lon_deg=HOME[1], alt_m=100.0)]
    for i, (e, n) in enumerate(CORNERS):
        lat, lon = fr.to_geodetic(e, n)
        items.append(MissionItem(FIRST_SEQ + i, MAV_CMD_NAV_WAYPOINT, lat_deg=float(lat), lon_deg=float(lon),
                                 alt_m=100.0))
    items.append(MissionItem(FIRST_SEQ + len(CORNERS), MAV_CMD_NAV_RETURN_TO_LAUNCH))
    return items


def _flight(step_m: float = 5.0) -> tuple[list[tuple[float, float, int]], list[float]]:
    """Samples (x, y, target seq) of the synthetic flight and the expected leg distance of each
    sample on the path (NaN outside it).

    Take-off / lead-in: far south-west (target = first waypoint). Legs 1-3 and 5 flown exactly on
    the line, leg 4 OFFSET_M east of it from 100 m after D to 50 m before E (so its nearest
    point on the leg and on the leg before it is the perpendicular foot). After the last
    waypoint: an RTL track 1500 m north (target = the RTL item).
    """
    pts: list[tuple[float, float, int]] = []
    expect: list[float] = []
    for k in range(40):  # approach, off the path
        pts.append((-800.0 + 10.0 * k, -900.0 + 20.0 * k, FIRST_SEQ))
        expect.append(math.nan)
    for leg in range(1, len(CORNERS)):
        (x0, y0), (x1, y1) = CORNERS[leg - 1], CORNERS[leg]
        length = math.hypot(x1 - x0, y1 - y0)
        s_from, s_to, off = (100.0, length - 50.0, OFFSET_M) if leg == 4 else (0.0, length, 0.0)
        for s in np.arange(s_from, s_to, step_m):
            f = s / length
            pts.append((x0 + f * (x1 - x0) + off, y0 + f * (y1 - y0), FIRST_SEQ + leg))
            expect.append(off)
    for k in range(60):  # RTL: far from the path
        pts.append((0.0, -600.0 + 35.0 * k, FIRST_SEQ + len(CORNERS)))
        expect.append(math.nan)
    return pts, expect


def _tlog(path: Path, pts: list[tuple[float, float, int]], reached: bool = True, current: bool = True,
          drop_reached: tuple[int, ...] = ()) -> None:
    """Write the samples as a real tlog: GLOBAL_POSITION_INT + ATTITUDE at 2 Hz, MISSION_CURRENT
    on every sample, MISSION_ITEM_REACHED when the target moves on (unless dropped)."""
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    fr = LocalFrame(HOME[0], HOME[1])
    t0_us = 1_700_000_000_000_000
    out = bytearray()

    def rec(t_ms: int, msg: object) -> None:
        out.extend(struct.pack(">Q", t0_us + t_ms * 1000) + msg.pack(mav))  # type: ignore[attr-defined]

    prev_seq = pts[0][2]
    for i, (x, y, seq) in enumerate(pts):
        t_ms = 500 * i
        if seq != prev_seq and reached and prev_seq not in drop_reached:
            rec(t_ms, mavlink.MAVLink_mission_item_reached_message(prev_seq))
        if current:
            rec(t_ms, mavlink.MAVLink_mission_current_message(seq))
        nx, ny = pts[min(i + 1, len(pts) - 1)][:2]
        yaw = math.atan2(nx - x, ny - y)
        lat, lon = fr.to_geodetic(x, y)
        rec(t_ms, mavlink.MAVLink_attitude_message(t_ms, 0.0, 0.0, yaw, 0.0, 0.0, 0.0))
        rec(t_ms, mavlink.MAVLink_global_position_int_message(
            t_ms, int(round(float(lat) * 1e7)), int(round(float(lon) * 1e7)), int((HOME[2] + 100) * 1000),
            100_000, 0, 0, 0, 65535))
        prev_seq = seq
    path.write_bytes(bytes(out))


@pytest.fixture()
def bowtie(tmp_path: Path) -> tuple[Path, Path, np.ndarray]:
    wp = tmp_path / "bowtie.waypoints"
    write_wpl(wp, _items())
    log = tmp_path / "bowtie.tlog"
    pts, expect = _flight()
    _tlog(log, pts)
    return wp, log, np.array(expect)


def test_self_crossing_path_each_sample_against_its_own_leg(bowtie: tuple[Path, Path, np.ndarray]) -> None:
    wp, log, expect = bowtie
    plan, track = load_plan(wp), read_tlog(log)
    rep = replay(track, plan)
    on = expect[np.isfinite(expect)]
    # every leg-4 sample is OFFSET_M from its leg, every other path sample on its line
    assert rep.window_samples == on.size
    assert rep.xtrack_max_m == pytest.approx(OFFSET_M, abs=0.05)
    assert rep.xtrack_rms_m == pytest.approx(float(np.sqrt(np.mean(on * on))), abs=0.05)
    assert rep.xtrack_p95_m == pytest.approx(float(np.percentile(on, 95)), abs=0.05)
    # the nearest point of the whole path (the old measure) is closer near the crossing: leg 1
    x, y = plan.frame.to_local(track.lat_deg, track.lon_deg)
    sel = np.isfinite(expect)
    nearest = distance_to_polyline(np.asarray(x)[sel], np.asarray(y)[sel], plan.path_xy_m)
    assert float(np.min(nearest[expect[sel] > 0])) < 5.0
    assert float(np.sqrt(np.mean(nearest ** 2))) < rep.xtrack_rms_m - 0.5
    w = rep.window
    assert (w.method, w.from_seq, w.to_seq, w.complete) == ("MISSION_CURRENT", FIRST_SEQ,
                                                           FIRST_SEQ + len(CORNERS) - 1, True)
    # flown length over the window: the samples on the path only (not the approach, not RTL)
    pts, _ = _flight()
    xy = np.array([(px, py) for (px, py, _s), e in zip(pts, expect, strict=True) if np.isfinite(e)])
    assert rep.flown_length_m == pytest.approx(float(np.sum(np.hypot(*np.diff(xy, axis=0).T))), abs=1.0)
    assert rep.planned_length_m == pytest.approx(3800.0, abs=0.1)
    assert rep.warnings == ()


def test_rtl_is_outside_the_window_when_the_last_reached_is_missing(tmp_path: Path,
                                                                    bowtie: tuple[Path, Path, np.ndarray]) -> None:
    wp, _log, expect = bowtie
    log = tmp_path / "nolast.tlog"
    pts, _ = _flight()
    last = FIRST_SEQ + len(CORNERS) - 1
    _tlog(log, pts, drop_reached=(last,))
    rep = replay(read_tlog(log), load_plan(wp))
    assert rep.xtrack_max_m == pytest.approx(OFFSET_M, abs=0.05)  # the RTL track is 1500 m away
    assert rep.window_samples == int(np.sum(np.isfinite(expect)))
    assert rep.window.complete and rep.window.to_seq == last
    # the waypoint itself is not reported reached, so it is listed as such
    assert [w.status for w in rep.waypoints][-1] == "not reached"


def test_legs_from_item_reached_alone_give_the_same_figures(tmp_path: Path,
                                                           bowtie: tuple[Path, Path, np.ndarray]) -> None:
    wp, log, _expect = bowtie
    only = tmp_path / "reached_only.tlog"
    pts, _ = _flight()
    _tlog(only, pts, current=False)
    plan = load_plan(wp)
    a, b = replay(read_tlog(log), plan), replay(read_tlog(only), plan)
    assert b.window.method == "MISSION_ITEM_REACHED"
    assert b.window_samples == a.window_samples
    assert b.xtrack_rms_m == pytest.approx(a.xtrack_rms_m, abs=1e-9)


def test_log_ending_on_the_path_is_partial_with_a_warning(tmp_path: Path,
                                                          bowtie: tuple[Path, Path, np.ndarray]) -> None:
    wp, _log, expect = bowtie
    pts, _ = _flight()
    n_cut = int(np.flatnonzero(np.isfinite(expect))[0]) + 150
    cut = tmp_path / "cut.tlog"
    _tlog(cut, pts[:n_cut])
    rep = replay(read_tlog(cut), load_plan(wp))
    assert not rep.window.complete
    # (the window starts where the track crosses the start line: a sample may fall before it)
    assert abs(rep.window_samples - int(np.sum(np.isfinite(expect[:n_cut])))) <= 2
    assert any("ends before the last path waypoint" in w for w in rep.warnings)


def test_window_is_stated_in_text_and_json(bowtie: tuple[Path, Path, np.ndarray],
                                           capsys: pytest.CaptureFixture[str]) -> None:
    wp, log, _expect = bowtie
    assert main(["replay", str(log), "--plan", str(wp)]) == 0
    out = capsys.readouterr().out
    assert (f"window: path from seq {FIRST_SEQ} (waypoint) reached to seq {FIRST_SEQ + len(CORNERS) - 1} "
            "(waypoint) reached") in out
    assert "leg flown from MISSION_CURRENT" in out
    assert main(["replay", str(log), "--plan", str(wp), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    win = d["cross_track_m"]["window"]
    assert win["method"] == "MISSION_CURRENT" and win["complete"] is True
    assert win["from_seq"] == FIRST_SEQ and win["start_s"] < win["end_s"]
    assert d["plan_mismatch"] is False


def test_summary_waypoints_placed_along_the_path_with_or_without_depth(tmp_path: Path) -> None:
    """The summary's ``depth`` and the in-order projection agree; the mission YAML agrees too
    (waypoints on the arcs: the guidance radius; track-following waypoints are off the path)."""
    import yaml

    d = yaml.safe_load((ROOT / "missions" / "three_targets.yaml").read_text())
    d["planner"]["turn_radius"] = "guidance"
    mission = tmp_path / "three_targets.yaml"
    mission.write_text(yaml.safe_dump(d))
    assert main(["plan", str(mission), "-o", str(tmp_path / "p")]) == 0
    summary = tmp_path / "p" / "three_targets.summary.json"
    with_depth = load_plan(summary)
    raw = json.loads(summary.read_text())
    for w in raw["waypoints"]:
        del w["depth"]
    nodepth_file = tmp_path / "nodepth.summary.json"
    nodepth_file.write_text(json.dumps(raw))
    projected = load_plan(nodepth_file)
    from_yaml = load_plan(mission)
    a = [w.path_s_m for w in with_depth.path_waypoints]
    b = [w.path_s_m for w in projected.path_waypoints]
    c = [w.path_s_m for w in from_yaml.path_waypoints]
    assert len(a) == len(b) == len(c) > 10
    assert a[0] == pytest.approx(0.0, abs=1e-6)
    assert a[-1] == pytest.approx(with_depth.planned_length_m, abs=1e-6)
    assert np.all(np.diff(a) > 0)
    assert np.max(np.abs(np.array(a) - np.array(b))) < 2.0  # arc waypoints are <= 1.6 m off the chords
    assert np.max(np.abs(np.array(a) - np.array(c))) < 2.0  # chords vs the exact arcs
    # off the planned path: the lead-in, the exit and the return onto the RTL circle
    assert {w.role for w in with_depth.waypoints if w.path_s_m is None} == {"lead_in", "exit", "return"}


def test_log_of_another_plan_is_flagged_in_the_cross_track_line(tmp_path: Path,
                                                                 bowtie: tuple[Path, Path, np.ndarray],
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """The same waypoint seqs flown 600 m further north: a log of another mission."""
    wp, _log, _expect = bowtie
    pts, _ = _flight()
    other = tmp_path / "other.tlog"
    _tlog(other, [(x, y + 600.0, s) for x, y, s in pts])
    assert main(["replay", str(other), "--plan", str(wp), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["plan_mismatch"] is True
    assert main(["replay", str(other), "--plan", str(wp)]) == 0
    assert "log and plan do not match" in capsys.readouterr().out
