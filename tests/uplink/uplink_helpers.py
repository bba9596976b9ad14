"""Constants and helpers shared by the uplink tests (imported as a plain module)."""

from __future__ import annotations

from pathlib import Path

from lrta_mav.mock import MockAutopilot
from lrta_mav.uplink import Timing

PROTOCOL = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "protocol"

#: vehicle timings x0.05: re-request every 51 ms, upload abort after 0.4 s, HEARTBEAT 50 ms
MOCK_SCALE = 0.05
#: ground timings: 30 ms per answer, 5 retries
FAST = Timing.fast(0.02)


def received(mock: MockAutopilot, name: str) -> list[int | None]:
    """Seqs (or None) of the messages of type ``name`` the mock received."""
    return [seq for _t, d, n, seq in mock.log if d == "rx" and n == name]
