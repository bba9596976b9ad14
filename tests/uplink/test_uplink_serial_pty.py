"""Serial for real: the mock on the master side of a pseudo-terminal pair, the uploader opening
the slave device through pymavlink/pyserial at 57600 baud (the mock paces its writes at that
rate, so a 25-item round trip takes serial-like time)."""

from __future__ import annotations

import os
import time
import tty

import pytest

from lrta_mav.mock import MockAutopilot
from lrta_mav.uplink import download_mission, upload_mission
from tests.helpers.uplink import FAST, MOCK_SCALE, as_file

BAUD = 57600


@pytest.fixture
def pty_mock(mission_a):  # type: ignore[no-untyped-def]
    master, slave = os.openpty()
    tty.setraw(slave)  # no echo / line editing before pyserial opens it
    path = os.ttyname(slave)
    mock = MockAutopilot(f"fd:{master}", baud=BAUD, mission=mission_a, time_scale=MOCK_SCALE)
    mock.start()
    try:
        yield mock, path
    finally:
        mock.stop()
        os.close(slave)
        os.close(master)


def test_upload_over_pty_serial(pty_mock, mission_a, mission_b):
    mock, path = pty_mock
    t0 = time.monotonic()
    rep = upload_mission(path, as_file(mission_b), baud=BAUD, timing=FAST)
    elapsed = time.monotonic() - t0
    assert rep.verified and rep.autopilot == "ArduPilot"
    assert mock.mission[1:] == mission_b[1:]
    got = download_mission(path, baud=BAUD, timing=FAST).rows
    assert [it.alt_m for it in got[2:24]] == [150.0] * 22
    # 3 transfers x 25 items of ~50-byte vehicle messages at 5760 byte/s: at least ~0.6 s
    assert elapsed > 3 * 25 * 40 * 10 / BAUD
