"""The whole loop on one machine: plan -> upload to the mock -> fly -> record -> replay.

Real sockets on 127.0.0.1 (UDP, ephemeral port); the mock flies the uploaded mission in the
flight model at 25x real time and streams telemetry; the ground station records it into a
.tlog, which ``replay`` checks against the mission file: every target must be seen.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.mission import plan_mission_file
from lrta_mav.mission.files import load_sim_mission, mission_of_planned
from lrta_mav.mock.autopilot import MockAutopilot
from lrta_mav.mock.flight import MAV_CMD_MISSION_START, MockFlight
from lrta_mav.replay.analysis import replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.replay.record import record_tlog
from lrta_mav.telemetry.tlog import read_tlog
from lrta_mav.uplink import upload_mission
from lrta_mav.uplink.link import open_connection

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "three_targets.yaml"


def test_plan_upload_fly_record_replay_sees_every_target(tmp_path: Path) -> None:
    pm = plan_mission_file(MISSION)
    cfg = load_sim_mission(MISSION).config
    rtl_seq = pm.items[-1].seq
    mock = MockAutopilot("udpin:127.0.0.1:0")
    vehicle_log = tmp_path / "vehicle.tlog"
    flight = MockFlight(mock, cfg, speedup=25.0, record_path=vehicle_log)
    mock.start()
    conn = None
    try:
        assert mock.address is not None
        conn = open_connection(f"udpout:127.0.0.1:{mock.address[1]}")
        report = upload_mission(conn, mission_of_planned(pm))
        assert report.verified
        assert len(mock.mission) == len(pm.items)
        conn.mav.command_long_send(1, 1, MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
        out = tmp_path / "flight.tlog"
        n = record_tlog(conn, out, timeout_s=180.0,
                        until=lambda m: m.get_type() == "MISSION_CURRENT" and m.seq == rtl_seq)
        assert n > 1000
        assert flight.finished.wait(timeout=120.0)  # the RTL circle round home
    finally:
        if conn is not None:
            conn.close()
        mock.stop()
    assert flight.error is None
    plan = load_plan(MISSION)
    reps = {}
    for log in (out, vehicle_log):  # what the ground station recorded, what the vehicle kept
        track = read_tlog(log)
        assert track.warnings == []
        rep = reps[log.name] = replay(track, plan)
        assert rep.targets_seen == len(pm.mission.targets) == 3, log.name
        assert all(t.margin_m is not None and t.margin_m > 0 for t in rep.targets), log.name
        assert rep.xtrack_rms_m < 30.0, log.name
    # the vehicle's own log (written, not sent) shows every waypoint reached; the ground station's
    # came over UDP, which drops datagrams on a machine too busy to read them in time (2 of about
    # 90 MISSION_ITEM_REACHED at a load of 7.7 on 2 cores, 4 at a load of 7): a waypoint whose
    # message did not arrive reads as skipped there, never as not reached, and only where the
    # vehicle reached it. How many drop depends on the load; that most arrive does not.
    assert {w.status for w in reps[vehicle_log.name].waypoints} == {"reached"}
    gcs = reps[out.name].waypoints
    assert {w.status for w in gcs} <= {"reached", "skipped"}
    assert [w.seq for w in gcs] == [w.seq for w in reps[vehicle_log.name].waypoints]
    skipped = [w.seq for w in gcs if w.status == "skipped"]
    assert len(skipped) <= len(gcs) // 4, skipped


def test_autostart_flies_a_newly_uploaded_mission(tmp_path: Path) -> None:
    pm = plan_mission_file(MISSION)
    mock = MockAutopilot("udpin:127.0.0.1:0")
    vehicle_log = tmp_path / "vehicle.tlog"
    flight = MockFlight(mock, load_sim_mission(MISSION).config, speedup=50.0, autostart_s=0.3,
                        record_path=vehicle_log)
    mock.start()
    try:
        assert mock.address is not None
        assert not flight.flying  # nothing new stored yet
        upload_mission(f"udpout:127.0.0.1:{mock.address[1]}", mission_of_planned(pm))
        assert flight.finished.wait(timeout=120.0)
    finally:
        mock.stop()
    rep = replay(read_tlog(vehicle_log), load_plan(MISSION))
    assert rep.targets_seen == 3
    assert rep.duration_s > 100.0  # model time, not the few wall seconds at 50x


def test_mission_start_without_a_mission_is_denied() -> None:
    mock = MockAutopilot("udpin:127.0.0.1:0")
    flight = MockFlight(mock, speedup=10.0)
    mock.start()
    conn = None
    try:
        assert mock.address is not None
        conn = open_connection(f"udpout:127.0.0.1:{mock.address[1]}")
        conn.mav.heartbeat_send(6, 8, 0, 0, 0)
        conn.mav.command_long_send(1, 1, MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
        ack = conn.recv_match(type="COMMAND_ACK", blocking=True, timeout=5.0)
        assert ack is not None and ack.command == MAV_CMD_MISSION_START and ack.result == 2
        assert flight.error is not None and "no mission" in flight.error
        assert not flight.flying
    finally:
        if conn is not None:
            conn.close()
        mock.stop()


@pytest.mark.parametrize("speedup", [0.0, -1.0])
def test_speedup_must_be_positive(speedup: float) -> None:
    mock = MockAutopilot("udpin:127.0.0.1:0")
    try:
        with pytest.raises(ValueError):
            MockFlight(mock, speedup=speedup)
    finally:
        mock.transport.close()


def test_fly_options_are_checked() -> None:
    from lrta_mav.errors import InputError
    from lrta_mav.mock.flight import attach_flight

    mock = MockAutopilot("udpin:127.0.0.1:0")
    try:
        with pytest.raises(InputError, match="'speedup'"):
            attach_flight(mock, speedup=0.0)
        with pytest.raises(InputError, match="'wind_speed_m_s'"):
            attach_flight(mock, wind_speed_m_s=-1.0)
        f = attach_flight(mock, speedup=5.0, wind_speed_m_s=5.0, wind_from_deg=450.0)
        assert f.config.wind.from_deg == 90.0 and f.autostart_s == 2.0
    finally:
        mock.transport.close()


def test_a_late_tick_does_not_burst_telemetry() -> None:
    """Ticks driven by a simulated clock: a stall of 10 s advances the model by at most the cap,
    so a loaded machine slows the flight instead of flooding the link (issue 11: flight tests on
    an injectable clock, results independent of load)."""
    pm = plan_mission_file(MISSION)
    mock = MockAutopilot("udpin:127.0.0.1:0", mission=pm.items)
    sent: list[object] = []
    mock.send = sent.append  # type: ignore[method-assign]
    try:
        flight = MockFlight(mock, load_sim_mission(MISSION).config, speedup=25.0, tick_s=0.05)
        flight.fly()
        flight._tick(mock, 100.0)  # first tick: the start
        sim = flight.simulator
        assert sim is not None
        t0, n0 = sim.t_s, len(sent)
        flight._tick(mock, 110.0)  # 10 s late: 250 s of model time at 25x, capped
        assert sim.t_s - t0 <= flight.max_tick_model_s + 0.05
        assert flight.max_tick_model_s == pytest.approx(4 * 0.05 * 25.0)
        per_tick = len(sent) - n0
        for k in range(1, 11):  # on time again: the same bounded step each tick
            flight._tick(mock, 110.0 + 0.05 * k)
        assert per_tick < 400  # 5 s of 10 Hz telemetry; uncapped, 250 s would be ~14000 messages
        assert sim.t_s - t0 == pytest.approx(5.0 + 10 * 0.05 * 25.0, abs=0.3)  # 0.02 s model steps
    finally:
        mock.transport.close()
