"""A real ArduPlane SITL flight of the tight mission (``sitl_fixtures/flights/three_targets_tight.*``,
provenance in its ``.json``): the flown track follows the planned path within 0.1 R, every target
is seen inside the planned window, the start pose is met within 5 deg, and the flight model
flying the same ``.waypoints`` agrees with it (issue 12 parts 1 and 4)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.formats.wpl import read_wpl
from lrta_mav.mission import load_mission
from lrta_mav.mission.flightmodel import mission_config
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.sim.run import simulate
from lrta_mav.sim.track import track_from_flight
from lrta_mav.telemetry.resample import local_track
from lrta_mav.telemetry.tlog import read_tlog

ROOT = Path(__file__).resolve().parents[2]
FIX = ROOT / "sitl_fixtures" / "flights"


@pytest.fixture(scope="module")
def plan():  # type: ignore[no-untyped-def]
    return load_plan(FIX / "three_targets_tight.summary.json")


def test_sitl_flew_the_tight_path_and_saw_every_target(plan) -> None:  # type: ignore[no-untyped-def]
    track = read_tlog(FIX / "three_targets_tight.tlog")
    rep = replay(track, plan)
    r = plan.turn_radius_m
    assert r < 2.4 * 49.4  # 113.6 m: 2.3 x the bank-limited radius (the guidance rule: 184.8 m)
    assert rep.achieved and rep.targets_seen == 3
    assert rep.xtrack_max_m < 0.1 * r
    assert abs(rep.flown_length_m / rep.planned_length_m - 1.0) < 0.05
    start = next(w for w in plan.waypoints if w.role == "start")
    lt = local_track(track, plan.frame)
    psi0 = math.atan2(*(plan.path_xy_m[1] - plan.path_xy_m[0]))
    along = (lt.x_m - start.x_m) * math.sin(psi0) + (lt.y_m - start.y_m) * math.cos(psi0)
    i = min(track.sample_at(track.reached_index()[start.seq]), track.n_samples - 1)
    while along[i] < 0:
        i += 1
    assert abs(math.degrees(math.remainder(float(lt.heading_rad[i]) - psi0, 2 * math.pi))) < 5.0


def test_the_flight_model_agrees_with_sitl_on_the_same_waypoints(plan) -> None:  # type: ignore[no-untyped-def]
    items = read_wpl(FIX / "three_targets_tight.waypoints")
    m = load_mission(ROOT / "missions" / "three_targets_tight.yaml")
    cfg = replace(mission_config(m), start_heading_deg=m.start.heading_deg)
    model = replay(track_from_flight(simulate(items, cfg)), plan)
    sitl = replay(read_tlog(FIX / "three_targets_tight.tlog"), plan)
    assert model.targets_seen == sitl.targets_seen == 3
    assert abs(model.xtrack_rms_m - sitl.xtrack_rms_m) < 1.0
    assert abs(model.xtrack_max_m - sitl.xtrack_max_m) < 1.5
    assert abs(model.flown_length_m - sitl.flown_length_m) < 0.03 * sitl.flown_length_m
    # the margins: what is measured, not what was hoped (issue 12 part 4 asks for 1 m)
    d = np.array([a.margin_m - b.margin_m for a, b in zip(model.targets, sitl.targets, strict=True)])
    assert np.all(np.abs(d) < 6.0)


def test_the_prediction_model_agrees_with_sitl_on_every_margin_within_1_m(plan) -> None:  # type: ignore[no-untyped-def]
    """The model ``lrta-mav simulate`` flies by default (``PREDICTION_DYNAMICS``, the SITL physics
    port) scores every target of this real flight within 1 m of SITL's margin, as ``replay``
    scores both (issue 12 part 4; measured: +0.28, -0.70, -0.17 m with SIM_Plane's aerodynamics on
    the equivalent airspeed, as SITL flies them, since branch h23; -0.20, -0.68, -0.48 m on the true
    airspeed before). The point mass, the mission
    layer's own model, does not on this flight (T3 +1.42 m), so the test knows which one it flies."""
    from lrta_mav.sim.config import PREDICTION_DYNAMICS

    items = read_wpl(FIX / "three_targets_tight.waypoints")
    m = load_mission(ROOT / "missions" / "three_targets_tight.yaml")
    cfg = replace(mission_config(m), start_heading_deg=m.start.heading_deg)
    cfg = replace(cfg, aircraft=replace(cfg.aircraft, dynamics=PREDICTION_DYNAMICS))
    model = replay(track_from_flight(simulate(items, cfg)), plan)
    sitl = replay(read_tlog(FIX / "three_targets_tight.tlog"), plan)
    gaps = {t.name: t.margin_m - s.margin_m for t, s in zip(model.targets, sitl.targets, strict=True)}
    assert all(abs(g) <= 1.0 for g in gaps.values()), gaps
    assert abs(model.xtrack_rms_m - sitl.xtrack_rms_m) < 0.5
