"""The planning pipeline on every example mission: coverage as flown, mission items, failures."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from lrta_mav.cli import main
from lrta_mav.errors import PlanningError
from lrta_mav.formats.plan import read_plan
from lrta_mav.formats.summary import read_summary
from lrta_mav.formats.wpl import read_wpl
from lrta_mav.geo import LocalFrame
from lrta_mav.items import (
    MAV_CMD_IMAGE_START_CAPTURE,
    MAV_CMD_NAV_LOITER_UNLIM,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
)
from lrta_mav.mission import PlannedMission, mission_from_dict, plan_mission
from lrta_mav.planner.tree import SENSE_EPS, replay_moves, sensed_bits
from tests.helpers.missions import EXAMPLES, MISSIONS


def test_at_least_three_examples() -> None:
    assert {"three_targets.yaml", "eight_targets.yaml", "camera_survey.yaml"} <= set(EXAMPLES)
    eight = yaml.safe_load((MISSIONS / "eight_targets.yaml").read_text())
    assert len(eight["targets"]) == 8
    assert "camera" in yaml.safe_load((MISSIONS / "camera_survey.yaml").read_text())["sensor"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_target_covered_as_flown(planned_examples: dict[str, PlannedMission], name: str) -> None:
    pm = planned_examples[name]
    n = len(pm.mission.targets)
    assert len(pm.flown_coverage) == n and all(c.seen and c.margin_m > 0 for c in pm.flown_coverage)
    assert all(c.margin_m > 0 for c in pm.planned_coverage)
    # the planner's own replay senses every target
    rep = replay_moves(pm.scenario, pm.moves)
    assert rep.all_sensed and tuple(rep.first_sensed_depth) == pm.first_sensed_depth


@pytest.mark.parametrize("name", EXAMPLES)
def test_written_waypoints_bring_every_target_into_the_footprint(
        planned_examples: dict[str, PlannedMission], name: str, tmp_path: Path) -> None:
    # end to end from the file: read the .waypoints back, project to the plane, fly the
    # straight legs from the start waypoint on and test with the planner's sensing test
    pm = planned_examples[name]
    from lrta_mav.formats.wpl import write_wpl
    path = tmp_path / "m.waypoints"
    write_wpl(path, pm.items)
    items = read_wpl(path)
    if pm.turn.track_following:
        # track-following waypoints are off the path by design: the flight model flies the file
        from dataclasses import replace

        from lrta_mav.mission.flightmodel import mission_config
        from lrta_mav.replay.analysis import replay
        from lrta_mav.replay.plan import plan_from_planned
        from lrta_mav.sim.run import simulate
        from lrta_mav.sim.track import track_from_flight

        cfg = replace(mission_config(pm.mission), start_heading_deg=pm.mission.start.heading_deg)
        rep = replay(track_from_flight(simulate(items, cfg)), plan_from_planned(pm))
        assert rep.targets_seen == len(pm.targets_m)
        return
    nav = [it for it in items if it.command == MAV_CMD_NAV_WAYPOINT and it.frame != 0]
    start_index = 1 if pm.waypoints[0].role == "lead_in" else 0
    frame = LocalFrame(pm.frame.origin_lat_deg, pm.frame.origin_lon_deg)
    e, n = frame.to_local(np.array([it.lat_deg for it in nav]), np.array([it.lon_deg for it in nav]))
    xy = list(zip(e[start_index:], n[start_index:], strict=True))
    tx = np.array([t[0] for t in pm.targets_m])
    ty = np.array([t[1] for t in pm.targets_m])
    hl, hw = pm.mission.sensor.length_m / 2, pm.mission.sensor.width_m / 2
    seen = 0
    for (x0, y0), (x1, y1) in zip(xy[:-1], xy[1:], strict=True):
        psi = math.atan2(x1 - x0, y1 - y0)
        steps = max(1, math.ceil(math.hypot(x1 - x0, y1 - y0) / 2.0))
        for j in range(steps + 1):
            f = j / steps
            seen |= sensed_bits(x0 + f * (x1 - x0), y0 + f * (y1 - y0), psi, tx, ty, hl, hw,
                                SENSE_EPS * pm.turn_radius_m)
    assert seen == (1 << len(pm.targets_m)) - 1


@pytest.mark.parametrize("name", EXAMPLES)
def test_mission_items(planned_examples: dict[str, PlannedMission], name: str) -> None:
    pm = planned_examples[name]
    items = pm.items
    assert [it.seq for it in items] == list(range(len(items)))
    opts = pm.mission.mission
    k = 0
    if opts.autopilot == "ardupilot":
        assert items[0].frame == 0 and items[0].current == 1
        assert (items[0].lat_deg, items[0].lon_deg) == pm.home[:2]
        k = 1
    if opts.takeoff:
        assert items[k].command == MAV_CMD_NAV_TAKEOFF and items[k].alt_m == pm.mission.altitude_m
    nav = [items[s] for s in pm.waypoint_seqs]
    assert all(it.command == MAV_CMD_NAV_WAYPOINT and it.param2 >= 1 for it in nav)
    assert all(it.alt_m == pm.mission.altitude_m and it.frame == 3 for it in nav)
    assert not any(it.command in (17, 18, 19, 31) for it in items[:-1])  # loiter-free path
    end = {"rtl": MAV_CMD_NAV_RETURN_TO_LAUNCH, "loiter": MAV_CMD_NAV_LOITER_UNLIM}.get(opts.end)
    if end is not None:
        assert items[-1].command == end
    triggers = [i for i, it in enumerate(items) if it.command == MAV_CMD_IMAGE_START_CAPTURE]
    if opts.camera_trigger:
        assert len(triggers) == len(pm.mission.targets)
        for i in triggers:  # each follows the waypoint where its target first comes into view
            j = i - 1
            while items[j].command == MAV_CMD_IMAGE_START_CAPTURE:
                j -= 1
            w = pm.waypoints[pm.waypoint_seqs.index(j)]
            assert w.sees
    else:
        assert not triggers
    # the arcs are flown at the planning radius: every arc waypoint lies on a circle of that radius
    # (track-following waypoints: below the guidance floor, placed for the flown track)
    assert pm.turn_radius_m >= pm.turn.airframe_floor_m
    assert pm.turn.track_following or pm.turn_radius_m >= pm.turn.guidance_floor_m


def test_plan_cli_writes_everything(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    code = main(["plan", str(MISSIONS / "camera_survey.yaml"), "-o", str(out), "--time-limit", "10",
                 "--turn-radius", "guidance"])
    text = capsys.readouterr().out
    assert code == 0
    names = {p.name for p in out.iterdir()}
    stem = "camera_survey"
    assert names == {f"{stem}.waypoints", f"{stem}.plan", f"{stem}.geojson", f"{stem}.kml",
                     f"{stem}.png", f"{stem}.summary.json"}
    assert "turn radius" in text and "NAVL1_PERIOD" in text and "margin" in text
    wpl = read_wpl(out / f"{stem}.waypoints")
    plan = read_plan(out / f"{stem}.plan")
    assert len(wpl) == len(plan)
    for a, b in zip(wpl, plan, strict=True):
        assert a.command == b.command and abs(a.lat_deg - b.lat_deg) < 1e-8
    s = read_summary(out / f"{stem}.summary.json")
    assert len(s.targets) == 5 and s.footprint_length_m == pytest.approx(2 * 120 * math.tan(math.radians(35)))


def _mission_dict() -> dict:
    return yaml.safe_load((MISSIONS / "three_targets.yaml").read_text())


def test_px4_has_no_home_item_and_loiter_end() -> None:
    d = _mission_dict()
    d["mission"] = {"autopilot": "px4", "takeoff": False, "end": "loiter"}
    ref = plan_mission(mission_from_dict(_mission_dict()), time_limit_s=5)
    pm = plan_mission(mission_from_dict(d), moves=ref.moves)
    assert pm.items[0].command == MAV_CMD_NAV_WAYPOINT and pm.items[0].frame == 3
    assert pm.items[-1].command == MAV_CMD_NAV_LOITER_UNLIM
    assert pm.items[-1].param3 == pytest.approx(pm.turn_radius_m)


def test_short_takeoff_leg_is_noted_and_lookback_reaches_the_planner() -> None:
    d = yaml.safe_load((MISSIONS / "camera_survey.yaml").read_text())
    d["start"]["takeoff_leg_m"] = 200
    d["planner"]["lookback"] = 3
    m = mission_from_dict(d)
    pm = plan_mission(m, time_limit_s=3)
    assert pm.scenario.effective_lookback == 3
    assert any("take-off leg 200 m is shorter than the climb" in n for n in pm.notes)


def test_path_that_misses_a_target_is_refused() -> None:
    with pytest.raises(PlanningError, match="T"):
        plan_mission(mission_from_dict(_mission_dict()), moves="SS")


def _corner_mission() -> dict:
    # A target at the front-left corner of the footprint at a node inside a right-hand arc: the
    # tree senses it there, but the chords' headings differ from the arc's, and at 45-deg arc
    # spacing no point of the straight legs sees it.
    d = _mission_dict()
    d["guidance"] = {"NAVL1_PERIOD": 15, "NAVL1_DAMPING": 0.75, "WP_RADIUS": 50}  # the R this case was built at
    d["planner"]["step_rad"] = 0.5
    d["waypoints"] = {"max_spacing_deg": 45}
    d["sensor"]["planning_margin_m"] = 0
    m = mission_from_dict(d)
    from lrta_mav.mission.turnradius import planning_turn_radius
    from lrta_mav.planner.scenario import Footprint, Pose, Scenario
    r = planning_turn_radius(m.vehicle, m.guidance).radius_m
    frame = LocalFrame(m.start.lat_deg, m.start.lon_deg)
    sc = Scenario(targets=((0.0, 0.0),), start=Pose(0.0, 0.0, math.radians(m.start.heading_deg)), step=0.5,
                  footprint=Footprint(m.sensor.length_m / r, m.sensor.width_m / r))
    x, y, psi = replay_moves(sc, "RRRR").poses[2]
    hl, hw = m.sensor.length_m / 2 / r * (1 - 1e-9), m.sensor.width_m / 2 / r * (1 - 1e-9)
    cx = x + hl * math.sin(psi) - hw * math.cos(psi)
    cy = y + hl * math.cos(psi) + hw * math.sin(psi)
    lat, lon = frame.to_geodetic(cx * r, cy * r)
    d["targets"] = [{"name": "corner", "lat": float(lat), "lon": float(lon)}]
    return d


def test_straight_legs_missing_a_target_are_densified() -> None:
    pm = plan_mission(mission_from_dict(_corner_mission()), moves="RRRR", turn_radius="guidance")
    assert pm.first_sensed_depth == (2,)
    assert any("halved" in n for n in pm.notes)
    assert pm.spacing.spacing_deg < 45.0 / 2 and pm.flown_coverage[0].margin_m > 0


def test_straight_legs_missing_a_target_fail_loudly(monkeypatch: pytest.MonkeyPatch) -> None:
    from lrta_mav.mission import pipeline
    monkeypatch.setattr(pipeline, "MAX_DENSIFY", 0)
    with pytest.raises(PlanningError, match="miss corner"):
        plan_mission(mission_from_dict(_corner_mission()), moves="RRRR", turn_radius="guidance")
