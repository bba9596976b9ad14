"""The tight mission flown on the real ArduPlane SITL (marker ``sitl``; about a minute at 8x).

Skips, saying why, without the SITL binary (``$LRTA_MAV_SITL`` or ``../shared/sitl/arduplane``)
or without ``unshare -n`` (a private network namespace: root).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from lrta_mav.mission import plan_mission_file
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import plan_from_planned
from lrta_mav.telemetry.resample import local_track
from lrta_mav.telemetry.tlog import read_tlog
from tests.helpers.sitl import skip_reason
from tests.helpers.sitl_flight import fly_sitl

pytestmark = pytest.mark.sitl
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def sitl_ready() -> None:
    why = skip_reason()
    if why:
        pytest.skip(why)


def test_tight_mission_on_sitl_follows_the_path_and_sees_every_target(sitl_ready: None, tmp_path: Path) -> None:
    pm = plan_mission_file(ROOT / "missions" / "three_targets_tight.yaml")
    m = pm.mission
    params = {k: v for k, v in pm.guidance.params().items() if k != "NAVL1_XTRACK_I"}  # + the RTL_RADIUS chosen
    params.update({"SIM_WIND_SPD": 0.0, "SIM_WIND_DIR": 0.0})
    log = tmp_path / "sitl.tlog"
    prov = fly_sitl(list(pm.items), params, (m.start.lat_deg, m.start.lon_deg, 584.0, m.start.heading_deg),
                    log, pm.items[-1].seq, speedup=float(os.environ.get("LRTA_MAV_SITL_SPEEDUP", "8")),
                    tail_s=5.0, max_wall_s=400.0)
    assert prov["upload_verified"] and prov["armed"] and prov["completed"]
    plan = plan_from_planned(pm)
    track = read_tlog(log)
    rep = replay(track, plan)
    r = pm.turn_radius_m
    assert rep.targets_seen == 3 and rep.achieved
    assert rep.xtrack_max_m < 0.1 * r  # the flown track, not the waypoints, follows the planned path
    assert abs(rep.flown_length_m / rep.planned_length_m - 1.0) < 0.05
    # the start pose is met within 5 degrees
    start = next(w for w in plan.waypoints if w.role == "start")
    lt = local_track(track, plan.frame)
    i = min(track.sample_at(track.reached_index()[start.seq]), track.n_samples - 1)
    psi0 = float(pm.poses_m[0, 2])
    along = (lt.x_m - start.x_m) * math.sin(psi0) + (lt.y_m - start.y_m) * math.cos(psi0)
    while i < track.n_samples - 1 and along[i] < 0:
        i += 1
    assert abs(math.degrees(math.remainder(float(lt.heading_rad[i]) - psi0, 2 * math.pi))) < 5.0
    # simulate's prediction model on the same items scores every target close to SITL (issue 12
    # part 4; measured on two such flights: gaps up to 1.07-1.32 m, where the point mass, plan's own
    # model, is 7.2 m optimistic on T1)
    from dataclasses import replace

    from lrta_mav.mission.flightmodel import mission_config
    from lrta_mav.sim.config import PREDICTION_DYNAMICS
    from lrta_mav.sim.run import simulate
    from lrta_mav.sim.track import track_from_flight

    cfg = replace(mission_config(m, guidance=pm.guidance), start_heading_deg=m.start.heading_deg)
    cfg = replace(cfg, aircraft=replace(cfg.aircraft, dynamics=PREDICTION_DYNAMICS))
    model = replay(track_from_flight(simulate(pm.items, cfg)), plan)
    gaps = {t.name: round(t.margin_m - s.margin_m, 2) for t, s in zip(model.targets, rep.targets, strict=True)}
    assert all(abs(g) <= 2.0 for g in gaps.values()), gaps
