"""Retry timing on an injected clock and fake links (no sockets, no real waiting): the adaptive
timeout (RFC 6298 rule, bounded) and the give-up rule (``retries`` timeouts AND ``patience_s``)."""

from __future__ import annotations

import io
from typing import Any

import pytest
from pymavlink.dialects.v20 import ardupilotmega as m

from lrta_mav.items import MissionItem
from lrta_mav.uplink import MissionTimeoutError, Timing
from lrta_mav.uplink.link import VehicleSession
from lrta_mav.uplink.timing import RttEstimator
from lrta_mav.uplink.transfer import download_items, upload_items
from lrta_mav.wire import encode_items


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class FakeConn:
    """A link whose vehicle answers MISSION_REQUEST_LIST with MISSION_COUNT after ``delay_s`` (or never)."""

    def __init__(self, clock: FakeClock, delay_s: float | None = None, count: int = 0) -> None:
        self.clock = clock
        self.out = io.BytesIO()
        self.mav = m.MAVLink(self.out, srcSystem=255, srcComponent=190)
        self.vehicle = m.MAVLink(io.BytesIO(), srcSystem=1, srcComponent=1)
        self.sent: list[tuple[float, str]] = []
        self._parser = m.MAVLink(None)
        self.delay_s = delay_s
        self.count = count
        self._due: list[tuple[float, Any]] = []

    def recv_match(self, type: Any = None, blocking: bool = False,  # noqa: A002 - pymavlink's name
                   timeout: float | None = None) -> Any:
        data = self.out.getvalue()
        self.out.seek(0)
        self.out.truncate()
        for msg in self._parser.parse_buffer(data) or []:
            self.sent.append((self.clock.t, msg.get_type()))
            if msg.get_type() == "MISSION_REQUEST_LIST" and self.delay_s is not None:
                reply = self.vehicle.mission_count_encode(255, 190, self.count, mission_type=0)
                reply.pack(self.vehicle)
                self._due.append((self.clock.t + self.delay_s, reply))
        if self._due:
            self._due.sort(key=lambda d: d[0])
            t, msg = self._due[0]
            if blocking and timeout and t > self.clock.t + timeout:
                self.clock.t += timeout
                return None
            self.clock.t = max(self.clock.t, t)
            self._due.pop(0)
            return msg
        if blocking and timeout:
            self.clock.t += timeout
        return None


def _session(timing: Timing, **kw: Any) -> tuple[VehicleSession, FakeConn, FakeClock]:
    clock = FakeClock()
    conn = FakeConn(clock, **kw)
    s = VehicleSession(conn, timing, clock=clock)
    s.target_system, s.target_component = 1, 1
    return s, conn, clock


def test_count_resent_until_retries_and_patience_both_used():
    s, conn, clock = _session(Timing())  # initial timeout 1.0 s, 5 retries, 5 s patience
    with pytest.raises(MissionTimeoutError) as ei:
        upload_items(s, encode_items([MissionItem(seq=i, command=16) for i in range(3)]))
    counts = [t for t, name in conn.sent if name == "MISSION_COUNT"]
    assert len(counts) == 6  # first try + 5 retries
    gaps = [b - a for a, b in zip(counts, counts[1:], strict=False)]
    assert gaps == pytest.approx([1.0] * 5)
    assert clock.t == pytest.approx(6.0) and ei.value.step == "upload: MISSION_COUNT"
    assert any(name == "HEARTBEAT" for _t, name in conn.sent)  # our HEARTBEAT kept going


def test_patience_keeps_a_short_timeout_from_giving_up_early():
    """With a 0.1 s timeout, 5 retries would be over in 0.6 s; patience keeps trying for 5 s."""
    timing = Timing(initial_response_s=0.1, min_response_s=0.1)
    s, conn, clock = _session(timing)
    with pytest.raises(MissionTimeoutError, match="MISSION_REQUEST_LIST"):
        download_items(s)
    lists = [t for t, n in conn.sent if n == "MISSION_REQUEST_LIST"]
    assert len(lists) >= 50 and clock.t == pytest.approx(5.1, abs=0.05)


def test_timeout_adapts_to_the_measured_round_trip():
    s, _conn, _clock = _session(Timing(), delay_s=0.02)
    assert download_items(s) == ()
    # one clean sample of 20 ms: SRTT 20 ms, RTTVAR 10 ms -> 60 ms, clamped to the 0.1 s floor
    assert s.rtt.srtt == pytest.approx(0.02, abs=1e-3)
    assert s.rtt.timeout_s == pytest.approx(0.1)
    slow, _c, _k = _session(Timing(), delay_s=0.8)
    download_items(slow)
    assert slow.rtt.timeout_s == pytest.approx(1.5)  # 0.8 + 4 * 0.4 = 2.4 s, clamped to the 1.5 s bound


def test_rtt_estimator_rfc6298():
    est = RttEstimator(Timing(min_response_s=0.0, response_s=100.0))
    assert est.timeout_s == Timing().initial_response_s
    est.sample(1.0)
    assert (est.srtt, est.rttvar, est.timeout_s) == (1.0, 0.5, 3.0)
    est.sample(2.0)
    assert est.rttvar == pytest.approx(0.625) and est.srtt == pytest.approx(1.125)
