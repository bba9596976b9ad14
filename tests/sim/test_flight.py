"""Flying whole missions: item sequencing, acceptance, wind, and the written .tlog."""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.errors import InputError
from lrta_mav.geo import LocalFrame
from lrta_mav.guidance import Guidance
from lrta_mav.items import MAV_CMD_DO_SET_CAM_TRIGG_DIST, MissionItem
from lrta_mav.sim.config import SimConfig, Wind
from lrta_mav.sim.run import simulate
from lrta_mav.sim.telemetry import tlog_bytes, write_tlog
from tests.sim.helpers import HOME, square_mission


def test_square_flies_every_item_in_order_and_ends_circling_home(square: list[MissionItem]) -> None:
    log = simulate(square, SimConfig(guidance=Guidance(navl1_period_s=15.0, wp_radius_m=30.0)))
    assert [s for _t, s in log.reached()] == [1, 2, 3, 4, 5]
    assert log.end_reason == "rtl"
    last = log.samples[-1]
    # circling home at WP_LOITER_RAD 80 m
    assert math.hypot(last.north_m, last.east_m) == pytest.approx(80.0, abs=15.0)
    # altitude reached after take-off
    assert max(s.alt_m for s in log.samples) == pytest.approx(100.0, abs=1.0)
    # roll never beyond the limit (45 deg)
    assert max(abs(s.roll_rad) for s in log.samples) <= math.radians(45.0) + 1e-9


def test_corner_waypoints_are_accepted_early_by_the_turn_anticipation() -> None:
    # 90 deg corners: acceptance min(WP_RADIUS, L1) = 50 m; param2 = 5 m forces a late switch
    wide = simulate(square_mission(), SimConfig(guidance=Guidance(navl1_period_s=15.0, wp_radius_m=50.0)))
    tight = simulate(square_mission(accept_m=5.0), SimConfig(guidance=Guidance(navl1_period_s=15.0)))
    t_wide = dict((s, t) for t, s in wide.reached())
    t_tight = dict((s, t) for t, s in tight.reached())
    # the corner at seq 3 is reached about 50 m (2 s) earlier with the 50 m acceptance
    assert t_tight[3] - t_wide[3] > 1.0
    texts = [e.text for e in tight.events if e.kind == "text"]
    assert any(t.startswith("Passed waypoint #3") or t.startswith("Reached waypoint #3") for t in texts)


def test_wind_changes_ground_speed_and_drift(square: list[MissionItem]) -> None:
    cfg = SimConfig(wind=Wind(speed_m_s=8.0, from_deg=270.0))  # blows towards the east
    log = simulate(square, cfg)
    gs = np.array([math.hypot(s.vn_m_s, s.ve_m_s) for s in log.samples])
    assert gs.max() > cfg.aircraft.airspeed_m_s + 6.0
    assert gs.min() < cfg.aircraft.airspeed_m_s - 6.0
    assert [s for _t, s in log.reached()] == [1, 2, 3, 4, 5]


def test_do_commands_are_passed_over() -> None:
    items = square_mission()
    items.insert(2, MissionItem(2, MAV_CMD_DO_SET_CAM_TRIGG_DIST, param1=10.0))
    items = [it.with_seq(i) for i, it in enumerate(items)]
    log = simulate(items)
    assert [s for _t, s in log.reached()] == [1, 3, 4, 5, 6]


def test_mission_without_navigation_items_is_refused() -> None:
    items = [MissionItem(0, MAV_CMD_DO_SET_CAM_TRIGG_DIST, param1=10.0)]
    with pytest.raises(InputError, match="no item with a position"):
        simulate(items)


def test_tlog_is_mavlink2_with_timestamps_and_readable_by_pymavlink(tmp_path: Path,
                                                                    square: list[MissionItem]) -> None:
    from pymavlink import mavutil

    log = simulate(square)
    path = tmp_path / "f.tlog"
    n = write_tlog(path, log)
    raw = path.read_bytes()
    assert n == len(raw) == len(tlog_bytes(log))
    (t0,) = struct.unpack(">Q", raw[:8])
    assert t0 == int(log.config.start_epoch_s * 1e6)
    assert raw[8] == 0xFD  # MAVLink 2 magic
    conn = mavutil.mavlink_connection(str(path))
    counts: dict[str, int] = {}
    last_t = 0.0
    reached = []
    fr = LocalFrame(HOME[0], HOME[1])
    first_pos = None
    while (m := conn.recv_match()) is not None:
        counts[m.get_type()] = counts.get(m.get_type(), 0) + 1
        assert m._timestamp >= last_t
        last_t = m._timestamp
        assert m.get_srcSystem() == 1
        if m.get_type() == "MISSION_ITEM_REACHED":
            reached.append(m.seq)
        if m.get_type() == "GLOBAL_POSITION_INT" and first_pos is None:
            first_pos = fr.to_local(m.lat * 1e-7, m.lon * 1e-7)
    for t in ("HEARTBEAT", "GLOBAL_POSITION_INT", "ATTITUDE", "MISSION_CURRENT", "MISSION_ITEM_REACHED"):
        assert counts.get(t, 0) > 0, t
    assert reached == [1, 2, 3, 4, 5]
    assert counts["GLOBAL_POSITION_INT"] == len(log.samples)
    assert abs(float(first_pos[0])) < 0.05 and abs(float(first_pos[1])) < 0.05  # starts at home
    assert last_t - t0 * 1e-6 == pytest.approx(log.duration_s, abs=0.2)
