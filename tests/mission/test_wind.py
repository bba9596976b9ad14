"""Wind in mission files (issue 12 part 2): the field and its ranges, the planner's scenario
wind, the ground track the waypoints follow, and ``simulate`` flying the mission's wind."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import load_mission, plan_mission
from lrta_mav.mission.flightmodel import mission_config
from lrta_mav.mission.loader import mission_from_dict
from lrta_mav.mission.pipeline import scenario_wind
from lrta_mav.mission.schema import MissionWind
from lrta_mav.replay.analysis import distance_to_polyline
from lrta_mav.sim.config import AircraftParams
from lrta_mav.sim.run import simulate
from lrta_mav.telemetry.tlog import read_tlog

ROOT = Path(__file__).resolve().parents[2]
THREE = ROOT / "missions" / "three_targets.yaml"
WINDY = ROOT / "missions" / "three_targets_wind.yaml"


def _with_wind(wind: object) -> dict[str, object]:
    import yaml

    d = yaml.safe_load(THREE.read_text())
    d["wind"] = wind
    return d


def test_wind_field_convention_and_ranges() -> None:
    m = mission_from_dict(_with_wind({"speed_m_s": 10, "from_deg": -270}), "x.yaml")
    assert m.wind == MissionWind(10.0, 90.0)
    # FROM the east: the air moves west; the planner gets the velocity over the true airspeed the
    # aircraft flies (the flight model's: AIRSPEED_CRUISE 22 m/s x the SITL plane's TAS ratio)
    we, wn = scenario_wind(m)
    tas = mission_config(m).aircraft.airspeed_m_s
    assert tas == pytest.approx(22.0 * AircraftParams().tas_ratio) and tas > 22.0
    assert we == pytest.approx(-10.0 / tas) and wn == pytest.approx(0.0, abs=1e-12)
    for bad, field in (({"speed_m_s": -1}, "wind.speed_m_s"), ({"speed_m_s": 41}, "wind.speed_m_s"),
                       ({"speed_m_s": 5, "from_deg": 400}, "wind.from_deg"), ({"from_deg": 10}, "wind.speed_m_s"),
                       ({"speed_m_s": 5, "gust": 3}, "wind.gust")):
        with pytest.raises(InputError, match=field.replace(".", r"\.")):
            mission_from_dict(_with_wind(bad), "x.yaml")
    assert load_mission(THREE).wind == MissionWind()  # none given: still air


def test_windy_example_follows_its_ground_track_in_the_flight_model() -> None:
    pm = plan_mission(load_mission(WINDY))
    assert any(pm.scenario.wind) and pm.turn.track_following
    cfg = replace(mission_config(pm.mission), start_heading_deg=pm.mission.start.heading_deg)
    assert cfg.wind.speed_m_s == 10.0 and cfg.wind.from_deg == 0.0
    log = simulate(pm.items, cfg)
    seq0 = pm.waypoint_seqs[next(i for i, w in enumerate(pm.waypoints) if w.depth == 0.0)]
    seq1 = pm.waypoint_seqs[max(i for i, w in enumerate(pm.waypoints) if w.depth is not None)]
    t0 = next(e.t_s for e in log.events if e.kind == "reached" and e.seq == seq0)
    t1 = next(e.t_s for e in log.events if e.kind == "reached" and e.seq == seq1)
    win = [s for s in log.samples if t0 <= s.t_s <= t1]
    # the autopilot reports the start reached a few metres early: measure from its line on
    path = pm.dense_path_m(1.0)
    u = path[1] - path[0]
    u = u / np.hypot(*u)
    win = [s for s in win if (s.east_m - path[0, 0]) * u[0] + (s.north_m - path[0, 1]) * u[1] >= 0.0]
    d = distance_to_polyline(np.array([s.east_m for s in win]), np.array([s.north_m for s in win]), path)
    assert float(np.max(d)) < 0.1 * pm.turn_radius_m
    # the planned ground track is not the still-air one: the wind drifts it
    from lrta_mav.planner.tree import replay_moves

    still = replay_moves(replace(pm.scenario, wind=(0.0, 0.0)), pm.moves).poses[-1, :2] * pm.turn_radius_m
    assert float(np.hypot(*(still - pm.dense_path_m(1.0)[-1]))) > 20.0
    # and the crab: in a crosswind leg the heading differs from the course
    crab = [abs(math.degrees(math.remainder(s.yaw_rad - math.atan2(s.ve_m_s, s.vn_m_s), 2 * math.pi)))
            for s in win if abs(s.roll_rad) < 0.02]
    assert max(crab) > 10.0


def test_simulate_flies_the_mission_wind_by_default(tmp_path: Path) -> None:
    out = tmp_path / "w.tlog"
    assert main(["simulate", str(WINDY), "-o", str(out)]) == 0
    tr = read_tlog(out)
    from lrta_mav.telemetry.resample import estimate_wind

    est = estimate_wind(tr)
    assert est is not None and est.speed_m_s == pytest.approx(10.0, abs=0.5)
    assert abs(math.remainder(math.radians(est.from_deg), 2 * math.pi)) < math.radians(5.0)
    calm = tmp_path / "calm.tlog"
    assert main(["simulate", str(WINDY), "-o", str(calm), "--wind-speed", "0"]) == 0
    e2 = estimate_wind(read_tlog(calm))
    assert e2 is not None and e2.speed_m_s < 0.5
