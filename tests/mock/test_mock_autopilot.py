"""The mock autopilot: fault parsing, personalities, the flight-model extension point."""

from __future__ import annotations

import threading
import time
from dataclasses import replace

import pytest

from lrta_mav.formats.wpl import read_wpl
from lrta_mav.mock import MOCKLINK_MODES, Faults, LinkFaults, MockAutopilot, parse_fault
from lrta_mav.uplink import MissionError, Timing, open_session, upload_mission
from lrta_mav.uplink.transfer import upload_items
from lrta_mav.wire import encode_items
from tests.helpers.uplink import FAST, PROTOCOL, as_file


@pytest.fixture(scope="module")
def mission_a():  # type: ignore[no-untyped-def]
    return read_wpl(PROTOCOL / "mission_25.waypoints")


def test_parse_fault_words():
    f = parse_fault("write_request1_error_ack")
    assert f.mode == "write_request1_error_ack"
    f = parse_fault("nack=4@7", f)
    assert (f.nack, f.nack_at, f.mode) == (4, 7, "write_request1_error_ack")
    f = parse_fault("loss=0.2", parse_fault("down.delay=0.05"))
    assert f.uplink == LinkFaults(loss=0.2) and f.downlink == LinkFaults(loss=0.2, delay_s=0.05)
    assert parse_fault("nack=15@final").nack_at == "final"
    assert parse_fault("capacity=10").capacity == 10
    for bad in ("nope", "nack=99", "loss=2", "sideways.loss=0.1", "capacity=x"):
        with pytest.raises(ValueError):
            parse_fault(bad)
    assert len(MOCKLINK_MODES) == 17


def test_extension_point_tick_send_handler_mission(mission_a):
    ticks: list[float] = []
    got: list[str] = []
    with MockAutopilot("udpin:127.0.0.1:0", mission=mission_a, time_scale=0.05) as mock:
        mock.add_tick(lambda m, now: (ticks.append(now),
                                      m.send(m.mav.mission_item_reached_encode(3))), 0.02)
        mock.add_handler(lambda m, msg: got.append(msg.get_type()))
        assert mock.address is not None
        with open_session(f"udpout:127.0.0.1:{mock.address[1]}", timing=FAST) as s:
            s.conn.mav.command_long_send(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)  # arm, unhandled
            msg = s.conn.recv_match(type="MISSION_ITEM_REACHED", blocking=True, timeout=2)
            assert msg is not None and msg.seq == 3
            time.sleep(0.1)
        # send() is thread-safe: hammer it from other threads while the mock runs
        threads = [threading.Thread(target=lambda: [mock.send(mock.mav.mission_current_encode(1))
                                                    for _ in range(50)]) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert mock.mission == mission_a and isinstance(mock.mission, tuple)
    assert len(ticks) >= 3 and "COMMAND_LONG" in got and mock.errors == []


def test_broken_callback_does_not_kill_the_mock(mission_a, capsys):
    with MockAutopilot("udpin:127.0.0.1:0", mission=mission_a, time_scale=0.05) as mock:
        mock.add_tick(lambda m, now: 1 / 0, 0.01)
        time.sleep(0.05)
        assert mock.address is not None
        rep = upload_mission(f"udpout:127.0.0.1:{mock.address[1]}", as_file(mission_a), timing=FAST)
        assert rep.verified
    assert mock.errors and isinstance(mock.errors[0], ZeroDivisionError)
    assert "ZeroDivisionError" in capsys.readouterr().err


def test_px4_commits_only_complete_missions(mission_a):
    """Unlike ArduPilot, a failed PX4 upload leaves the old mission whole."""
    start = tuple(it.with_seq(i) for i, it in enumerate(mission_a[1:]))
    with MockAutopilot("udpin:127.0.0.1:0", personality="px4", mission=start, time_scale=0.05,
                       faults=Faults(nack=1, nack_at=10, transfers=0)) as mock:
        assert mock.address is not None
        new = tuple(replace(it, alt_m=150.0) for it in start)
        with open_session(f"udpout:127.0.0.1:{mock.address[1]}", timing=FAST) as s:
            with pytest.raises(MissionError):
                upload_items(s, encode_items(new))
            assert s.autopilot_name == "PX4"
        assert mock.mission == start
        requests = {n for _t, d, n, _s in mock.log if d == "tx" and n.startswith("MISSION_REQ")}
        assert requests == {"MISSION_REQUEST_INT"}


def test_reorder_delay_duplicate_link_still_verifies(mission_a):
    faults = Faults(uplink=LinkFaults(duplicate=0.1, reorder=0.1, delay_s=0.005),
                    downlink=LinkFaults(duplicate=0.1, reorder=0.1, delay_s=0.005), seed=7)
    # timers of 0.1 s and more on both sides: a loaded machine slows this down, never breaks it
    timing = Timing(heartbeat_s=5.0, discovery_s=0.2, patience_s=3.0)
    with MockAutopilot("udpin:127.0.0.1:0", mission=(), faults=faults, time_scale=0.1) as mock:
        assert mock.address is not None
        rep = upload_mission(f"udpout:127.0.0.1:{mock.address[1]}", as_file(mission_a), timing=timing)
        assert rep.verified and mock.mission[1:] == mission_a[1:]


def test_mock_stops_promptly():
    mock = MockAutopilot("tcpin:127.0.0.1:0").start()
    t0 = time.monotonic()
    mock.stop()
    assert time.monotonic() - t0 < 1.0
    assert mock._thread is not None and not mock._thread.is_alive()
