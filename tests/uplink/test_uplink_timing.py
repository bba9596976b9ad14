"""Retry timing with the spec defaults, on an injected clock and a fake link (no sockets, no
real waiting): MISSION_COUNT every 1.5 s, 5 retries, then a specific error."""

from __future__ import annotations

import io
from typing import Any

import pytest
from pymavlink.dialects.v20 import ardupilotmega as m

from lrta_mav.items import MissionItem
from lrta_mav.uplink import MissionTimeoutError, Timing
from lrta_mav.uplink.link import VehicleSession
from lrta_mav.uplink.transfer import download_items, upload_items


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class SilentConn:
    """A link on which the vehicle never answers; every wait advances the fake clock."""

    def __init__(self, clock: FakeClock) -> None:
        self.clock = clock
        self.out = io.BytesIO()
        self.mav = m.MAVLink(self.out, srcSystem=255, srcComponent=190)
        self.sent: list[tuple[float, str]] = []
        self._parser = m.MAVLink(None)

    def recv_match(self, type: Any = None, blocking: bool = False,  # noqa: A002 - pymavlink's name
                   timeout: float | None = None) -> None:
        if blocking and timeout:
            self.clock.t += timeout
        data = self.out.getvalue()
        self.out.seek(0)
        self.out.truncate()
        for msg in self._parser.parse_buffer(data) or []:
            self.sent.append((self.clock.t, msg.get_type()))
        return None


def _session() -> tuple[VehicleSession, SilentConn, FakeClock]:
    clock = FakeClock()
    conn = SilentConn(clock)
    s = VehicleSession(conn, Timing(), clock=clock)
    s.target_system, s.target_component = 1, 1
    return s, conn, clock


def test_count_resent_every_1500ms_five_times_then_error():
    s, conn, clock = _session()
    items = [MissionItem(seq=i, command=16) for i in range(3)]
    with pytest.raises(MissionTimeoutError) as ei:
        upload_items(s, items)
    counts = [t for t, name in conn.sent if name == "MISSION_COUNT"]
    assert len(counts) == 6  # first try + 5 retries
    gaps = [b - a for a, b in zip(counts, counts[1:], strict=False)]
    assert gaps == pytest.approx([1.5] * 5)
    assert clock.t == pytest.approx(9.0) and ei.value.step == "upload: MISSION_COUNT"
    assert any(name == "HEARTBEAT" for _t, name in conn.sent)  # our HEARTBEAT kept going


def test_request_list_resent_then_error():
    s, conn, clock = _session()
    with pytest.raises(MissionTimeoutError, match="6 MISSION_REQUEST_LIST"):
        download_items(s)
    assert [n for _t, n in conn.sent].count("MISSION_REQUEST_LIST") == 6
    assert clock.t == pytest.approx(9.0)
