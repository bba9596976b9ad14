"""Constants and helpers shared by the uplink and mock tests."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from lrta_mav.formats.reader import MissionFile, mission_from_wpl_rows
from lrta_mav.formats.wpl import read_wpl
from lrta_mav.items import MissionItem
from lrta_mav.mock import MockAutopilot
from lrta_mav.uplink import Timing

ROOT = Path(__file__).resolve().parents[2]
PROTOCOL = ROOT / "sitl_fixtures" / "protocol"
MISSIONS = ROOT / "missions"

#: vehicle timings x0.05: re-request every 51 ms, upload abort after 0.4 s, HEARTBEAT 50 ms
MOCK_SCALE = 0.05
#: ground timings: 30 ms per answer, 5 retries
FAST = Timing.fast(0.02)


def received(mock: MockAutopilot, name: str) -> list[int | None]:
    """Seqs (or None) of the messages of type ``name`` the mock received."""
    return [seq for _t, d, n, seq in mock.log if d == "rx" and n == name]


def rows_a() -> tuple[MissionItem, ...]:
    """The recorded test mission "A" as QGC WPL rows (25: home at 0, RTL last)."""
    return read_wpl(PROTOCOL / "mission_25.waypoints")


def rows_b(a: tuple[MissionItem, ...]) -> tuple[MissionItem, ...]:
    """Mission "B": A with the waypoints at 150 m (as in the recordings' error cases)."""
    return tuple(replace(it, alt_m=150.0) if it.command == 16 and it.seq > 0 else it for it in a)


def as_file(rows: tuple[MissionItem, ...], name: str = "mission") -> MissionFile:
    """QGC WPL rows as the reader would give them (home row split off when row 0 is one)."""
    return mission_from_wpl_rows(tuple(rows), name)


def vehicle_rows(personality: str, rows: tuple[MissionItem, ...]) -> tuple[MissionItem, ...]:
    """What a vehicle of ``personality`` stores for the QGC WPL ``rows`` (ArduPilot keeps the home row)."""
    if personality == "ardupilot":
        return tuple(rows)
    return tuple(it.with_seq(i) for i, it in enumerate(rows[1:]))
