"""``lrta-mav upload/download/clear/mock-autopilot`` against the mock, exit codes included."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from lrta_mav.cli import main
from lrta_mav.formats.wpl import read_wpl
from lrta_mav.mock import Faults
from tests.helpers.uplink import PROTOCOL

FAST_ARGS = ["--timeout", "0.03", "--heartbeat-timeout", "1", "-q", "--target-system", "1", "--target-component", "1"]


def test_upload_download_clear(make_mock, mission_a, tmp_path, capsys):
    mock, url = make_mock(mission=mission_a)
    backup = tmp_path / "old.waypoints"
    rc = main(["upload", str(PROTOCOL / "mission_25.waypoints"), "--connect", url,
               "--backup", str(backup), *FAST_ARGS])
    out = capsys.readouterr().out
    assert rc == 0 and "verified by read-back" in out and str(backup) in out
    assert len(read_wpl(backup)) == 25
    got = tmp_path / "got.waypoints"
    assert main(["download", "--connect", url, "-o", str(got), *FAST_ARGS]) == 0
    items = read_wpl(got)
    assert [it.command for it in items] == [it.command for it in mission_a]
    assert main(["clear", "--connect", url, *FAST_ARGS]) == 0
    assert mock.mission == ()


def test_upload_json_report(make_mock, mission_a, tmp_path, capsys):
    _mock, url = make_mock(mission=mission_a)
    rc = main(["upload", str(PROTOCOL / "mission_25.waypoints"), "--connect", url, "--json",
               "--backup", str(tmp_path / "b.waypoints"), *FAST_ARGS])
    rep = json.loads(capsys.readouterr().out)
    assert rc == 0 and rep["verified"] is True and rep["items"] == 25 and rep["autopilot"] == "ArduPilot"


def test_exit_codes(make_mock, mission_a, tmp_path, capsys):
    wpl = str(PROTOCOL / "mission_25.waypoints")
    b = ["--backup", str(tmp_path / "b.waypoints")]
    _m, url = make_mock(mission=mission_a, faults=Faults(nack=14))
    assert main(["upload", wpl, "--connect", url, *b, *FAST_ARGS]) == 5
    assert "MAV_MISSION_DENIED" in capsys.readouterr().err
    _m, url = make_mock(mission=mission_a, faults=Faults(silent_after=8))
    assert main(["upload", wpl, "--connect", url, *b, *FAST_ARGS]) == 7
    assert "MIXED" in capsys.readouterr().err
    assert main(["upload", wpl, "--connect", "udpout:127.0.0.1:9", *b, *FAST_ARGS]) == 4
    bad = tmp_path / "bad.waypoints"
    bad.write_text("QGC WPL 110\n0\t1\t0\n")
    assert main(["upload", str(bad), "--connect", url, *FAST_ARGS]) == 2
    err = capsys.readouterr().err
    assert "bad.waypoints" in err and "line 2" in err and "Traceback" not in err


def test_upload_plan_file(make_mock, mission_a, tmp_path):
    from lrta_mav.formats.plan import write_plan

    plan = tmp_path / "m.plan"
    write_plan(plan, mission_a, autopilot="ardupilot")
    mock, url = make_mock(mission=())
    assert main(["upload", str(plan), "--connect", url, "--backup", str(tmp_path / "b.waypoints"),
                 *FAST_ARGS]) == 0
    assert mock.readback()[1:] == mock.readback(mission_a)[1:]  # a .plan has no current flag


def test_mock_autopilot_command_runs_and_stops(tmp_path):
    """The real CLI process: start, upload to it, stop it with SIGTERM (by its pid)."""
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-m", "lrta_mav", "mock-autopilot", "--listen",
                             "udpin:127.0.0.1:0", "--personality", "px4", "--fault",
                             "write_count_first_response"],
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        assert "mock px4 autopilot" in line
        port = int(line.split("bound to 127.0.0.1:")[1].split(")")[0])
        rc = main(["upload", str(PROTOCOL / "mission_25.waypoints"), "--connect",
                   f"udpout:127.0.0.1:{port}", "--backup", str(tmp_path / "b.waypoints"),
                   "--timeout", "0.2", "-q"])
        assert rc == 0
    finally:
        proc.send_signal(signal.SIGTERM)  # stops as cleanly as Ctrl-C
        t0 = time.monotonic()
        proc.wait(timeout=10)
    assert time.monotonic() - t0 < 10
    rest = proc.stderr.read() if proc.stderr else ""
    assert "it held 24 items" in rest  # PX4: the home placeholder was dropped
    assert Path(tmp_path / "b.waypoints").exists()


def test_upload_mission_yaml_is_planned_first(make_mock, tmp_path, capsys):
    yaml = Path(__file__).resolve().parents[2] / "missions" / "three_targets.yaml"
    mock, url = make_mock(mission=())
    rc = main(["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), "--set-params",
               *FAST_ARGS])
    assert rc == 0 and "verified by read-back" in capsys.readouterr().out
    assert len(mock.mission) > 3 and mock.mission[0].frame == 0  # ArduPilot: home first
    # the file turns ArduPlane's sideslip controller on, and the plan returns onto its RTL circle
    assert {n for n, _v in mock.param_sets} == {"NAVL1_PERIOD", "NAVL1_DAMPING", "WP_RADIUS", "ROLL_LIMIT_DEG",
                                               "AIRSPEED_CRUISE", "YAW2SRV_DAMP", "YAW2SRV_INT", "YAW2SRV_SLIP",
                                               "RTL_RADIUS"}


def test_a_plan_with_the_sideslip_controller_is_refused_by_a_vehicle_without_it(make_mock, tmp_path, capsys):
    """three_targets is planned at 1.5 x the bank radius with coordinated turns (YAW2SRV_* on); the
    mock has ArduPlane's defaults (off): refused before anything is uploaded, exit 9, saying why."""
    yaml = Path(__file__).resolve().parents[2] / "missions" / "three_targets.yaml"
    mock, url = make_mock(mission=())
    params = dict(mock.params)
    for name, value in (("NAVL1_PERIOD", 10.0), ("WP_RADIUS", 50.0), ("RTL_RADIUS", 0.0)):
        params[name] = value
    mock.params.update(params)
    rc = main(["upload", str(yaml), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *FAST_ARGS])
    err = capsys.readouterr().err
    assert rc == 9 and "sideslip controller" in err and "nothing was uploaded" in err, err
    assert len(mock.mission) <= 1
