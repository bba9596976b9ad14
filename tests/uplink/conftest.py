"""Shared fixtures: the recorded 25-item mission, a mock autopilot on loopback, fast timings."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import pytest

from lrta_mav.formats.reader import MissionFile
from lrta_mav.items import MissionItem
from lrta_mav.mock import Faults, MockAutopilot
from tests.helpers.uplink import MOCK_SCALE, as_file, rows_a, rows_b


@pytest.fixture(scope="session")
def mission_a() -> tuple[MissionItem, ...]:
    """The recorded test mission "A" as rows (25 items, home at 0, RTL last)."""
    return rows_a()


@pytest.fixture(scope="session")
def mission_b(mission_a: tuple[MissionItem, ...]) -> tuple[MissionItem, ...]:
    """Mission "B" rows: A with the waypoints at 150 m (as in the recordings' error cases)."""
    return rows_b(mission_a)


@pytest.fixture(scope="session")
def file_b(mission_b: tuple[MissionItem, ...]) -> MissionFile:
    """Mission "B" as the reader gives it (24 items + home)."""
    return as_file(mission_b, "B.waypoints")


MockFactory = Callable[..., tuple[MockAutopilot, str]]


@pytest.fixture
def make_mock() -> Iterator[MockFactory]:
    """``make_mock(**kw) -> (mock, url)``: a started mock on 127.0.0.1 (ephemeral port)."""
    started: list[MockAutopilot] = []

    def factory(*, transport: str = "udp", faults: Faults | None = None,
                **kw: object) -> tuple[MockAutopilot, str]:
        listen = "udpin:127.0.0.1:0" if transport == "udp" else "tcpin:127.0.0.1:0"
        kw.setdefault("time_scale", MOCK_SCALE)
        mock = MockAutopilot(listen, faults=faults, **kw)  # type: ignore[arg-type]
        mock.start()
        started.append(mock)
        assert mock.address is not None
        port = mock.address[1]
        url = f"udpout:127.0.0.1:{port}" if transport == "udp" else f"tcp:127.0.0.1:{port}"
        return mock, url

    yield factory
    for m in started:
        m.stop()
