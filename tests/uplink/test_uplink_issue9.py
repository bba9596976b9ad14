"""The other defects of issue 9, each with a test that fails on the previous uploader:
values that do not fit MAVLink found before the first MISSION_COUNT, any exception mid-transfer
restored, true history in messages, ``--json`` for failures, vehicle choice, URL spellings, per-user
backups, empty ``.plan``, the mock deaf after a corrupted flood, the parameter protocol."""

from __future__ import annotations

import json
import socket
import time
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.formats.plan import plan_text
from lrta_mav.formats.wpl import write_wpl
from lrta_mav.mock import Faults, MockAutopilot
from lrta_mav.uplink import MissionError, upload_mission
from tests.helpers.uplink import FAST, MOCK_SCALE, PROTOCOL, as_file, received, rows_b

ARGS = ["--timeout", "0.03", "--heartbeat-timeout", "2", "-q"]
WPL = str(PROTOCOL / "mission_25.waypoints")


# ----------------------------------------------------------------------- fault 3: encode first
@pytest.mark.parametrize("field, value", [("param3", 3.5e38), ("alt_m", -1e39), ("param1", float("inf"))])
def test_values_that_do_not_fit_are_refused_before_the_first_count(make_mock, mission_a, tmp_path, capsys,
                                                                   field, value):
    """An item with a param >= 3.4e38 used to raise OverflowError from struct.pack in the middle of
    the upload (traceback, exit 1, a mixed mission)."""
    from dataclasses import replace

    rows = list(mission_a)
    rows[3] = replace(rows[3], **{field: value})
    f = tmp_path / "huge.waypoints"
    f.write_text(_wpl_text(rows))
    mock, url = make_mock(mission=mission_a)
    rc = main(["upload", str(f), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *ARGS])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err and err.count("\n") == 1
    assert "huge.waypoints" in err and (f"item 3.{field}" in err or "line 5" in err)  # row 3 of the file
    assert received(mock, "MISSION_COUNT") == [] and mock.mission == mission_a


def _wpl_text(rows) -> str:  # type: ignore[no-untyped-def]
    # write even values the writer would refuse (inf), as a user's file could hold them
    lines = ["QGC WPL 110"]
    for it in rows:
        lines.append("\t".join([str(it.seq), str(it.current), str(it.frame), str(it.command),
                                *(repr(float(v)) for v in (it.param1, it.param2, it.param3, it.param4,
                                                           it.lat_deg, it.lon_deg, it.alt_m)),
                                str(it.autocontinue)]))
    return "\n".join(lines) + "\n"


def test_an_unexpected_exception_mid_transfer_is_cancelled_and_restored(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a)

    def progress(phase: str, done: int, total: int) -> None:
        if phase == "upload" and done == 9:
            raise RuntimeError("simulated bug")

    with pytest.raises(MissionError, match="unexpected error RuntimeError: simulated bug") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST, progress=progress)
    assert ei.value.vehicle == "restored" and ei.value.exit_code == 5
    assert any("OPERATION_CANCELLED" in h for h in ei.value.history)
    assert mock.readback() == mock.readback(mission_a)


# ----------------------------------------------------------------------- messages tell the truth
def test_a_failure_after_every_item_was_accepted_says_so(make_mock, mission_a, mission_b):
    """It once said "nothing new was uploaded" after all new items had been accepted and replaced."""
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_final_ack_error_ack"))
    with pytest.raises(MissionError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    text = str(ei.value)
    assert "nothing new was uploaded" not in text
    assert "requested 25 of the new items" in text and "then restored and verified" in text
    assert mock.readback() == mock.readback(mission_a)


def test_json_result_for_a_failure(make_mock, mission_a, tmp_path, capsys):
    _mock, url = make_mock(mission=mission_a, faults=Faults(nack=14))
    backup = tmp_path / "b.waypoints"
    rc = main(["upload", WPL, "--connect", url, "--backup", str(backup), "--json", *ARGS])
    res = json.loads(capsys.readouterr().out)
    assert rc == 5 and res["ok"] is False and res["code"] == 5
    assert res["step"] == "upload: MISSION_COUNT" and res["result"] == 14 and "MAV_MISSION_DENIED" in res["message"]
    assert res["vehicle"] == "unchanged" and res["backup"] == str(backup) and res["history"]


def test_json_result_for_no_link(tmp_path, capsys):
    rc = main(["upload", WPL, "--connect", "udpout:127.0.0.1:9", "--json", "--heartbeat-timeout", "0.3", "-q"])
    res = json.loads(capsys.readouterr().out)
    assert rc == 4 and res["code"] == 4 and res["vehicle"] == "unchanged" and res["error"] == "LinkError"


# ----------------------------------------------------------------------- several vehicles
def _two_vehicles():  # type: ignore[no-untyped-def]
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    a = MockAutopilot(f"udpout:127.0.0.1:{port}", system_id=1, time_scale=MOCK_SCALE).start()
    b = MockAutopilot(f"udpout:127.0.0.1:{port}", system_id=2, personality="px4", time_scale=MOCK_SCALE).start()
    return a, b, f"udpin:127.0.0.1:{port}"


def test_two_vehicles_and_no_choice_is_refused_with_the_list(tmp_path, capsys):
    a, b, url = _two_vehicles()
    try:
        rc = main(["upload", WPL, "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *ARGS])
        err = capsys.readouterr().err
        assert rc == 2 and "2 vehicles answer" in err and "system 1 component 1 (ArduPilot" in err
        assert "system 2 component 1 (PX4" in err and "--target-system" in err
        assert received(a, "MISSION_COUNT") == received(b, "MISSION_COUNT") == []
        rc = main(["upload", WPL, "--connect", url, "--backup", str(tmp_path / "b.waypoints"),
                   "--target-system", "2", *ARGS])
        assert rc == 0 and len(b.mission) == 24 and a.mission == ()  # only the chosen one got it
    finally:
        a.stop()
        b.stop()


# ----------------------------------------------------------------------- URLs
@pytest.mark.parametrize("spelling", ["udpout://127.0.0.1:{p}", "udpout:127.0.0.1:{p}"])
def test_mavsdk_and_mavproxy_spellings_work(make_mock, mission_a, tmp_path, spelling):
    mock, url = make_mock(mission=mission_a)
    port = url.rsplit(":", 1)[1]
    rc = main(["download", "--connect", spelling.format(p=port), "-o", str(tmp_path / "d.waypoints"), *ARGS])
    assert rc == 0


@pytest.mark.parametrize("url, words", [
    ("udpout:127.0.0.1", "expected HOST:PORT"),
    ("tcp:127.0.0.1:99999", "outside 1..65535"),
    ("http://127.0.0.1:80", "unknown scheme"),
    ("mission.waypoints", "not a connection URL"),
    ("/dev/ttyUSB0:abc", "not a connection URL"),
])
def test_malformed_url_exits_2_at_once_with_the_accepted_forms(url, words, capsys):
    t0 = time.monotonic()
    rc = main(["clear", "--connect", url, "--heartbeat-timeout", "5", "-q"])
    err = capsys.readouterr().err
    assert rc == 2 and words in err and "accepted forms" in err and "udpout://" in err
    assert time.monotonic() - t0 < 2.0  # refused before any socket, not after a timeout


def test_serial_device_with_a_colon_baud_is_a_serial_link():
    from lrta_mav.uplink.urls import parse_url

    link = parse_url("/dev/pts/2:57600")
    assert (link.device, link.baud, link.kind) == ("/dev/pts/2", 57600, "serial")


# ----------------------------------------------------------------------- backups, empty .plan
def test_backup_goes_to_the_per_user_data_folder(make_mock, mission_a, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    monkeypatch.chdir(tmp_path)
    _mock, url = make_mock(mission=mission_a)
    assert main(["upload", WPL, "--connect", url, *ARGS]) == 0
    out = capsys.readouterr().out
    saved = list((tmp_path / "data" / "lrta-mav" / "backups").glob("mission-backup-*-sys1.waypoints"))
    assert len(saved) == 1 and str(saved[0]) in out
    assert not list(tmp_path.glob("mission-backup-*"))  # not in the current folder any more


def test_an_empty_plan_is_refused_like_an_empty_waypoints(make_mock, mission_a, tmp_path, capsys):
    """A 0-item .plan used to upload a home-only mission over a 32-item one, exit 0."""
    plan = tmp_path / "empty.plan"
    plan.write_text(plan_text([], (-35.36, 149.16, 584.0)))
    wpl = tmp_path / "empty.waypoints"
    write_wpl(wpl, [])
    mock, url = make_mock(mission=mission_a)
    for f in (plan, wpl):
        rc = main(["upload", str(f), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *ARGS])
        err = capsys.readouterr().err
        assert rc == 2 and "no items" in err and f.name in err
    assert received(mock, "MISSION_COUNT") == [] and mock.mission == mission_a


# ----------------------------------------------------------------------- the mock serves everyone
def test_corrupted_flood_from_one_sender_never_deafens_the_mock_to_another(mission_a):
    """A flood of valid HEARTBEATs with a corrupted byte from one sender made the mock ignore the
    legitimate ground station (it answered only the last sender heard). Now every sender is served:
    the upload verifies while the flood goes on."""
    import threading

    from pymavlink.dialects.v20 import ardupilotmega as m

    with MockAutopilot("udpin:127.0.0.1:0", mission=mission_a, time_scale=MOCK_SCALE) as mock:
        assert mock.address is not None
        stop = threading.Event()
        sent = [0]

        def flood() -> None:
            sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            mav = m.MAVLink(None, srcSystem=77, srcComponent=1)
            frames = [mav.heartbeat_encode(6, 8, 0, 0, 0).pack(mav) for _ in range(64)]
            bad = bytearray(b"".join(frames))
            bad[len(bad) // 2] ^= 0xFF  # one corrupted byte in a long burst
            while not stop.is_set():
                sock.sendto(bytes(bad) if sent[0] % 50 == 0 else frames[sent[0] % 64], mock.address)
                sent[0] += 1
                if sent[0] % 20 == 0:
                    time.sleep(0.0005)
            sock.close()

        th = threading.Thread(target=flood, daemon=True)
        th.start()
        try:
            time.sleep(0.5)
            rep = upload_mission(f"udpout:127.0.0.1:{mock.address[1]}", as_file(rows_b(mission_a)), timing=FAST)
            assert rep.verified and mock.mission[1:] == rows_b(mission_a)[1:]
        finally:
            stop.set()
            th.join(5.0)
        assert sent[0] > 1000


# ----------------------------------------------------------------------- the parameter protocol
def test_mock_answers_the_parameter_protocol_and_the_check_refuses(make_mock, tmp_path, capsys):
    yaml = Path(__file__).resolve().parents[2] / "missions" / "three_targets.yaml"
    mock, url = make_mock(mission=(), params={"NAVL1_PERIOD": 25.0})
    rc = main(["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), "--json", *ARGS])
    cap = capsys.readouterr()
    res = json.loads(cap.out)
    assert rc == 9 and res["code"] == 9 and res["vehicle"] == "unchanged"
    assert "NAVL1_PERIOD 25 (planned" in cap.err and "wider than the" in cap.err and "--set-params" in cap.err
    assert mock.mission == () and received(mock, "MISSION_COUNT") == []
    rc = main(["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), "--set-params",
               "--json", *ARGS])
    res = json.loads(capsys.readouterr().out)
    assert rc == 0 and mock.params["NAVL1_PERIOD"] != 25.0 and any("params: set" in h for h in res["history"])
    assert main(["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"),
                 "--no-param-check", *ARGS]) == 0


def test_px4_parameter_check_compares_its_own_names(make_mock, tmp_path, capsys):
    """PX4's names (NPFG_PERIOD, FW_R_LIM, ...): its defaults fly no wider than planned; a smaller roll
    limit is refused with the vehicle's and the planned value."""
    yaml = Path(__file__).resolve().parents[2] / "missions" / "three_targets.yaml"
    mock, url = make_mock(personality="px4", mission=())
    args = ["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *ARGS]
    assert main(args) == 0
    capsys.readouterr()
    mock.params["FW_R_LIM"] = 30.0
    assert main(args) == 9
    err = capsys.readouterr().err
    assert "FW_R_LIM 30 (planned 45)" in err and err.count("\n") == 1
