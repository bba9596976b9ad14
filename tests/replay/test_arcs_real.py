"""Per-arc metrics and replay on real ArduPlane recordings (sitl_fixtures/flights)."""

from __future__ import annotations

import json

import pytest

from lrta_mav.geo import LocalFrame
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.telemetry.arcs import ArcSpec, arc_metrics
from lrta_mav.telemetry.tlog import read_tlog
from tests.sim.helpers import FIXTURES


@pytest.mark.parametrize("name", ["arc_roll65_wprad90", "arc_roll45_wprad30"])
def test_arc_metrics_reproduce_the_recorded_analysis(name: str) -> None:
    track = read_tlog(FIXTURES / f"{name}.tlog")
    assert track.warnings == []
    meta = json.loads((FIXTURES / f"{name}.json").read_text())
    ref = json.loads((FIXTURES / f"{name}.arcs.json").read_text())["arcs"]
    got = arc_metrics(track, LocalFrame(meta["home"][0], meta["home"][1]),
                      [ArcSpec.from_recording(a) for a in meta["arcs"]])
    for g, r in zip(got, ref, strict=True):
        assert g.n_samples == r["n_samples"]
        assert g.mean_radius_m == pytest.approx(r["mean_dist_from_centre_m"], abs=0.3)
        assert g.xtrack_rms_m == pytest.approx(r["xtrack_rms_m"], abs=0.3)
        assert g.turn_deg == pytest.approx(r["turn_deg"], abs=1.0)
        assert g.cut == (not r["arc_flown"])


def test_replay_of_a_real_flight_against_its_waypoints() -> None:
    plan = load_plan(FIXTURES / "arc_roll65_wprad90.waypoints")
    rep = replay(read_tlog(FIXTURES / "arc_roll65_wprad90.tlog"), plan)
    d = rep.to_dict()
    assert d["targets_total"] == 0
    # every NAV_WAYPOINT from the lead-in to the exit was reported reached (README: no skipped seq)
    assert d["waypoints_reached"] == len(plan.waypoints) and d["waypoints_skipped"] == 0
    assert d["mission_current_backwards"] == 0
    # circles at R = 23 m were flown at ~65-77 m: the track is far off the planned polygon
    assert 30.0 < d["cross_track_m"]["max"] < 130.0
    assert d["length_m"]["flown"] > d["length_m"]["planned"]


def test_log_of_another_mission_is_flagged() -> None:
    plan = load_plan(FIXTURES / "arc_roll65_wprad90.waypoints")
    # the 25-item lawn-mower of the protocol recordings: seq 2-23 exist in the arc flight too
    other = load_plan(FIXTURES.parent / "protocol" / "mission_25.waypoints")
    track = read_tlog(FIXTURES / "arc_roll65_wprad90.tlog")
    assert not any("this plan" in w for w in replay(track, plan).warnings)
    assert any("is this log a flight of this plan" in w for w in replay(track, other).warnings)
