"""Ctrl-C (SIGINT) and SIGTERM of the real command in every phase, against real MAVSDK's vehicle and
the mock's ArduPilot: the open transfer is cancelled, the vehicle settles, the previous mission is
restored and verified, and the message, ``--json`` and the exit code say what the vehicle holds.

The phase is chosen by watching the messages that pass a small UDP relay (3 ms each way), never
by wall-clock guesses, so machine load changes only how long a run takes.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lrta_mav.formats.wpl import mission_wpl_text
from lrta_mav.items import MissionItem
from lrta_mav.mock import MockAutopilot
from tests.helpers.mavsdk_peer import MavsdkVehicle, gcs_upload, have_mavsdk
from tests.helpers.relay import UdpRelay

ROOT = Path(__file__).resolve().parents[2]
N_NEW, N_OLD = 200, 40
needs_mavsdk = pytest.mark.skipif(not have_mavsdk(), reason="MAVSDK (pip install 'mavsdk>=4') is not installed")


def _mission(n: int, alt: float) -> tuple[MissionItem, ...]:
    return tuple(MissionItem(seq=i, command=16, frame=3, lat_deg=-35.36 + 1e-4 * i, lon_deg=149.16, alt_m=alt,
                             current=int(i == 0)) for i in range(n))


def _start(tmp: Path, url: str) -> subprocess.Popen[str]:
    new = tmp / "new.waypoints"
    new.write_text(mission_wpl_text(_mission(N_NEW, 150.0), (-35.36, 149.16, 0.0)))
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-m", "lrta_mav", "upload", str(new), "--connect", url, "--backup",
                             str(tmp / "backup.waypoints"), "--json", "--target-system", "1", "--target-component",
                             "1"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)


def _wait(proc: subprocess.Popen[str], cond, what: str, timeout: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout
    while not cond():
        assert proc.poll() is None, f"the upload ended before {what}: {proc.communicate()}"
        assert time.monotonic() < deadline, f"never reached {what}"
        time.sleep(0.002)


def _phase_reached(relay: UdpRelay, phase: str):  # type: ignore[no-untyped-def]
    if phase == "backup":
        return lambda: relay.count("up", "MISSION_REQUEST_INT") >= 10
    if phase == "upload":
        return lambda: relay.count("up", "MISSION_ITEM_INT") >= 60
    # read-back: all new items sent, then some read-back requests
    return lambda: (relay.count("up", "MISSION_ITEM_INT") >= N_NEW
                    and relay.count("up", "MISSION_REQUEST_INT") >= N_OLD + 20)


def _finish(proc: subprocess.Popen[str]) -> tuple[int, str, dict]:  # type: ignore[type-arg]
    out, err = proc.communicate(timeout=120)
    result = json.loads(out)
    assert "Traceback" not in err
    return proc.returncode, err, result


@needs_mavsdk
@pytest.mark.parametrize("phase, sig", [("backup", signal.SIGINT), ("upload", signal.SIGINT),
                                        ("verify", signal.SIGTERM)])
def test_interrupt_against_mavsdk_restores_the_previous_mission(tmp_path: Path, phase: str, sig: int) -> None:
    with MavsdkVehicle() as vehicle, UdpRelay(vehicle.port, delay_s=0.003) as relay:
        gcs_upload(vehicle.url, _mission(N_OLD, 100.0))
        proc = _start(tmp_path, relay.url)
        _wait(proc, _phase_reached(relay, phase), phase)
        proc.send_signal(sig)
        rc, err, res = _finish(proc)
        held = vehicle.held()
    assert rc == 130 and res["code"] == 130 and res["ok"] is False
    want = "unchanged" if phase == "backup" else "restored"
    assert res["vehicle"] == want and res["step"] == phase
    assert ("not changed" if phase == "backup" else "restored and verified") in err
    # and it is true: MAVSDK's server holds the previous mission, every item of it
    assert len(held) == N_OLD and all(it.alt_m == 100.0 for it in held)
    if phase != "backup":
        assert any("cancelled (MISSION_ACK OPERATION_CANCELLED sent)" in h for h in res["history"])


@needs_mavsdk
def test_second_interrupt_aborts_the_restore_and_says_so(tmp_path: Path) -> None:
    with MavsdkVehicle() as vehicle, UdpRelay(vehicle.port, delay_s=0.003) as relay:
        gcs_upload(vehicle.url, _mission(N_OLD, 100.0))
        proc = _start(tmp_path, relay.url)
        _wait(proc, _phase_reached(relay, "upload"), "upload")
        proc.send_signal(signal.SIGINT)
        counts_before = relay.count("up", "MISSION_COUNT")
        _wait(proc, lambda: relay.count("up", "MISSION_ITEM_INT") >= 60 + 5
              and relay.count("up", "MISSION_COUNT") > counts_before, "the restore")
        proc.send_signal(signal.SIGINT)
        rc, err, res = _finish(proc)
    assert rc == 7 and res["vehicle"] == "mixed" and "MIXED" in err and "DO NOT FLY" in err
    assert "restore was aborted" in err and str(tmp_path / "backup.waypoints") in err


def test_sigterm_mid_upload_to_ardupilot_mock_restores(tmp_path: Path) -> None:
    old = (MissionItem(seq=0, command=16, frame=0, lat_deg=-35.36, lon_deg=149.16, alt_m=584.0),
           *(it.with_seq(it.seq + 1) for it in _mission(N_OLD - 1, 100.0)))
    with MockAutopilot("udpin:127.0.0.1:0", mission=old) as mock:
        assert mock.address is not None
        with UdpRelay(mock.address[1], delay_s=0.003) as relay:
            proc = _start(tmp_path, relay.url)
            _wait(proc, _phase_reached(relay, "upload"), "upload")
            proc.send_signal(signal.SIGTERM)
            rc, err, res = _finish(proc)
        assert rc == 130 and res["vehicle"] == "restored"
        assert mock.readback() == mock.readback(old)


def test_a_stale_request_of_the_cancelled_upload_does_not_break_the_restore() -> None:
    """ArduPlane ignores the cancel and asks for the interrupted upload's next item until the
    restore's MISSION_COUNT reaches it; a request already on its way arrives after that count. The
    previous uploader took it for a protocol error and declared a MIXED mission (seen on SITL)."""
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    from lrta_mav.formats.reader import MissionFile
    from lrta_mav.uplink import Interrupted, Timing, upload_mission

    old = (MissionItem(seq=0, command=16, frame=0, lat_deg=-35.36, lon_deg=149.16, alt_m=584.0),
           *(it.with_seq(it.seq + 1) for it in _mission(N_OLD - 1, 100.0)))
    new = MissionFile(_mission(N_NEW, 150.0), None, "items", "new")
    vehicle = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    injected: list[int] = []

    def stale_request_after_the_restore_count(direction: str, msgs: list) -> list[bytes]:  # type: ignore[type-arg]
        if direction == "up" and not injected and any(
                m.get_type() == "MISSION_COUNT" and int(m.count) == N_OLD for m in msgs):
            injected.append(N_NEW - 50)
            return [vehicle.mission_request_encode(255, 0, N_NEW - 50, mission_type=0).pack(vehicle)]
        return []

    def interrupt_at(phase: str, done: int, total: int) -> None:
        if phase == "upload" and done == N_NEW - 51:
            raise KeyboardInterrupt

    with MockAutopilot("udpin:127.0.0.1:0", mission=old, time_scale=0.1) as mock:
        assert mock.address is not None
        with UdpRelay(mock.address[1], reply=stale_request_after_the_restore_count) as relay:
            with pytest.raises(Interrupted) as ei:
                upload_mission(relay.url, new, timing=Timing(patience_s=1.0), progress=interrupt_at)
        assert injected, "the restore never sent its MISSION_COUNT"
        assert ei.value.vehicle == "restored", ei.value.message
        assert mock.readback() == mock.readback(old)
