"""The vehicle model of the mission layer's own flights (``plan_mission(check_dynamics=...)``):
the placement and the plan's checks fly the model asked for, and the point mass, with a note,
where the SITL plane port cannot fly the mission."""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
import yaml

import lrta_mav.mission.placement as placement
from lrta_mav.errors import InputError
from lrta_mav.mission import PlannedMission, mission_from_dict, plan_mission
from lrta_mav.mission.coverage import target_coverage
from lrta_mav.mission.flightmodel import DEFAULT_CHECK_DYNAMICS, flyable_config, mission_config
from lrta_mav.mission.outputs import summary_dict
from tests.helpers.missions import MISSIONS


def _one_target(airspeed_m_s: float = 22.0) -> dict[str, Any]:
    """three_targets' first target alone (a short plan); at 35 m/s AIRSPEED_CRUISE (37.5 m/s true)
    the port has no trim."""
    d = yaml.safe_load((MISSIONS / "three_targets.yaml").read_text())
    d["vehicle"]["airspeed_m_s"] = airspeed_m_s
    d["targets"] = d["targets"][:1]
    d["planner"]["time_limit_s"] = 2
    d["sensor"]["planning_margin_m"] = 20  # one placement flight of the port sees it
    return d


@pytest.fixture(scope="module")
def port_placed() -> tuple[PlannedMission, list[Any]]:
    """The one-target path (searched with the point mass) placed against the port with one flight
    (deadline reached), and every flight the placement flew: (config, log)."""
    m = mission_from_dict(_one_target())
    ref = plan_mission(m)
    flights: list[Any] = []
    fly = placement.simulate

    def recording(items: Any, config: Any, source: str = "") -> Any:
        log = fly(items, config, source=source)
        flights.append((config, log))
        return log

    mp = pytest.MonkeyPatch()
    mp.setattr(placement, "simulate", recording)
    try:
        pm = plan_mission(m, moves=ref.moves, check_dynamics="sitl_plane", deadline=time.monotonic())
    finally:
        mp.undo()
    return pm, flights


def test_the_default_is_the_point_mass(planned_examples: dict[str, PlannedMission]) -> None:
    pm = planned_examples["three_targets.yaml"]
    assert DEFAULT_CHECK_DYNAMICS == "point_mass"
    assert pm.check_dynamics == "point_mass" and pm.check_dynamics_fallback is None
    assert summary_dict(pm)["check_dynamics"] == "point_mass"
    assert any(n.startswith("track-following waypoints: point-mass model track") for n in pm.notes)


def test_the_port_is_what_the_placement_flies_and_scores(port_placed: tuple[PlannedMission, list[Any]]) -> None:
    pm, flights = port_placed
    assert pm.check_dynamics == "sitl_plane" and pm.check_dynamics_fallback is None
    assert len(flights) == 1 and flights[0][0].aircraft.dynamics == "sitl_plane"
    # the kept track is the port flight's window, and the flown margins are measured on it
    cfg, log = flights[0]
    seqs = pm.waypoint_seqs
    start = seqs[next(i for i, w in enumerate(pm.waypoints) if w.depth == 0.0)]
    last = seqs[max(i for i, w in enumerate(pm.waypoints) if w.depth is not None)]
    hx, hy = pm.frame.to_local(log.home.lat_deg, log.home.lon_deg)
    poses = placement.window_poses(log, start, last, (float(hx), float(hy)))
    assert poses.shape[0] > 20 and np.array_equal(pm.placement.track_poses, poses)
    for t, c in zip(pm.targets_m, pm.flown_coverage, strict=True):
        ref = target_coverage(poses, None, t, pm.mission.sensor.length_m, pm.mission.sensor.width_m,
                              pm.turn_radius_m)
        assert c.margin_m == pytest.approx(ref.margin_m)
    assert summary_dict(pm)["check_dynamics"] == "sitl_plane"
    assert any(n.startswith("track-following waypoints: SITL-plane port track") for n in pm.notes)
    # the point mass flies the same waypoints differently (what makes the choice matter)
    pm_log = placement.simulate(pm.items, replace(cfg, aircraft=replace(cfg.aircraft, dynamics="point_mass")))
    pm_poses = placement.window_poses(pm_log, start, last, (float(hx), float(hy)))
    assert pm_poses.shape != poses.shape or not np.allclose(pm_poses, poses, atol=0.5)


def test_no_trim_falls_back_to_the_point_mass_and_says_so() -> None:
    m = mission_from_dict(_one_target(35.0))
    probe = mission_config(m, dynamics="sitl_plane")
    pm = plan_mission(m, check_dynamics="sitl_plane")
    assert pm.check_dynamics == "point_mass"
    assert pm.check_dynamics_fallback is not None and "cannot fly" in pm.check_dynamics_fallback
    assert any("instead of the sitl_plane asked for" in n and "cannot fly" in n for n in pm.notes)
    assert summary_dict(pm)["check_dynamics"] == "point_mass"
    assert pm.placement is not None and pm.placement.check.iterations >= 0
    # flyable_config: the port's config refused, the point mass's returned as it is
    cfg, why = flyable_config(pm.items, probe)
    assert cfg.aircraft.dynamics == "point_mass" and why is not None and why.message == pm.check_dynamics_fallback
    same, none = flyable_config(pm.items, replace(probe, aircraft=replace(probe.aircraft, dynamics="point_mass")))
    assert none is None and same.aircraft.dynamics == "point_mass"


def test_an_unknown_model_is_refused() -> None:
    with pytest.raises(InputError, match="point_mass, sitl_plane"):
        plan_mission(mission_from_dict(_one_target(35.0)), check_dynamics="rigid_body")  # type: ignore[arg-type]
