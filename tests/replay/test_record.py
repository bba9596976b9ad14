"""``record_tlog`` speaks while it listens: a ground-station HEARTBEAT once a second, so that a UDP
peer that forgets silent ground stations (the mock's ``udpin`` after ``PEER_TTL_S``) keeps sending."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.errors import LrtaMavError
from lrta_mav.mock import transport
from lrta_mav.replay.record import record_tlog
from lrta_mav.uplink.link import open_connection
from lrta_mav.uplink.timing import Timing


class _FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class _SilentLink:
    """A link that never delivers anything; every receive advances the fake clock by 0.2 s."""

    def __init__(self, clock: _FakeClock) -> None:
        self.clock = clock
        self.sent: list[tuple[float, tuple[Any, ...]]] = []
        self.mav = self

    def heartbeat_send(self, *fields: Any) -> None:
        self.sent.append((self.clock.t, fields))

    def recv_match(self, blocking: bool, timeout: float) -> None:
        self.clock.t += timeout
        return None


def test_a_heartbeat_each_second_from_the_start(tmp_path: Path) -> None:
    clock = _FakeClock()
    link = _SilentLink(clock)
    with pytest.raises(LrtaMavError, match="without the end condition"):
        record_tlog(link, tmp_path / "x.tlog", until=lambda m: True, timeout_s=5.0, clock=clock)
    times = [t for t, _ in link.sent]
    assert times[0] == 0.0
    assert len(times) == 5  # at 0, 1, 2, 3, 4 s (to the 0.2 s receive step)
    assert all(0.99 <= b - a <= 1.21 for a, b in zip(times, times[1:], strict=False)), times
    assert {f[:2] for _, f in link.sent} == {(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID)}


def test_none_listens_without_sending(tmp_path: Path) -> None:
    clock = _FakeClock()
    link = _SilentLink(clock)
    with pytest.raises(LrtaMavError):
        record_tlog(link, tmp_path / "x.tlog", until=lambda m: True, timeout_s=3.0, clock=clock, heartbeat_s=None)
    assert link.sent == []


def _record_from_a_forgetful_vehicle(out: Path, *, stream_s: float, timeout_s: float,
                                     heartbeat_s: float | None, greet: bool) -> int:
    """Record from the mock's ``udpin`` transport (``PEER_TTL_S`` set by the caller) on 127.0.0.1:
    it sends MISSION_CURRENT at about 50 Hz to the stations it has heard from, seq 0-99 for
    ``stream_s`` [s], then 999 (the end condition). ``greet`` sends one heartbeat before recording."""
    vehicle = transport.UdpTransport("127.0.0.1", 0, listen=True)
    gcs = open_connection(f"udpout:127.0.0.1:{vehicle.address[1]}")
    if greet:
        gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    stop = threading.Event()
    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)

    def vehicle_side() -> None:
        seq = 0
        t_end = time.monotonic() + stream_s
        while not stop.is_set():
            vehicle.read_chunks(0.02)  # learns the station from its datagrams (heartbeats)
            if time.monotonic() < t_end:
                vehicle.write(mav.mission_current_encode(seq % 100).pack(mav))
                seq += 1
            else:
                vehicle.write(mav.mission_current_encode(999).pack(mav))

    th = threading.Thread(target=vehicle_side, daemon=True)
    try:
        th.start()
        return record_tlog(gcs, out, timeout_s=timeout_s, heartbeat_s=heartbeat_s,
                           until=lambda m: m.get_type() == "MISSION_CURRENT" and m.seq == 999)
    finally:
        stop.set()
        th.join(timeout=5.0)
        gcs.close()
        vehicle.close()


def test_a_udp_peer_with_a_short_peer_ttl_keeps_sending_to_the_recorder(tmp_path: Path,
                                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    """Real sockets on 127.0.0.1: the mock's transport forgets a silent station after PEER_TTL_S
    (here 0.2 s); the recorder, which sends nothing but its heartbeats, still gets a stream that
    lasts 1.5 s (over seven TTLs, and over one heartbeat period)."""
    monkeypatch.setattr(transport, "PEER_TTL_S", 0.2)
    n = _record_from_a_forgetful_vehicle(tmp_path / "r.tlog", stream_s=1.5, timeout_s=30.0,
                                         heartbeat_s=Timing.gcs_heartbeat_s, greet=False)  # the default
    # record_tlog returned: the end condition, sent only after 1.5 s, arrived (the control below
    # never sees it); how many of the stream's messages came before depends on the machine's load
    # (about 75 on a quiet machine, 19 at a load of 7), that some did does not
    assert n >= 2


def test_without_heartbeats_the_same_peer_goes_silent(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The control: the same exchange with ``heartbeat_s=None`` (heard once, before recording)
    never sees the end condition."""
    monkeypatch.setattr(transport, "PEER_TTL_S", 0.2)
    with pytest.raises(LrtaMavError, match="without the end condition"):
        _record_from_a_forgetful_vehicle(tmp_path / "r.tlog", stream_s=1.0, timeout_s=2.0,
                                         heartbeat_s=None, greet=True)
