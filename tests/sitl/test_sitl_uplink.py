"""The uploader against the real ArduPlane SITL (marker ``sitl``; one SITL boot, a few minutes at 5x).

Runs the real ``lrta-mav`` commands inside a private network namespace (``tests/helpers/sitl.py``):
upload + verify, download, clear, the round trip of every file lrta-mav writes, ArduPilot's storage
model checked field by field on a probe mission, the parameter check and ``--set-params``, an
interrupted upload, and ``lrta-mav upload`` of every example mission. Skips, saying why, without the
SITL binary (``$LRTA_MAV_SITL`` or ``../shared/sitl/arduplane``) or without ``unshare -n``.
"""

from __future__ import annotations

import json
import signal
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.formats.reader import read_mission_file
from lrta_mav.formats.wpl import mission_wpl_text, write_wpl
from lrta_mav.items import MissionItem as M
from tests.helpers.sitl import SitlRun, Step, run_with_sitl, skip_reason

pytestmark = pytest.mark.sitl
ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "missions").glob("*.yaml"))
LINK = ["--connect", "tcp:127.0.0.1:5760"]


def _probe_rows() -> list[M]:
    """A mission with every command lrta-mav generates and values ArduPilot stores in its own form."""
    f = np.float32
    lat, lon = -35.36, 149.16
    read_back_cm = float(f(f(12345) * f(0.01)))  # 123.4499969: truncating it again would lose a cm
    return [
        M(0, 16, 0, lat_deg=lat, lon_deg=lon, alt_m=584.0, current=1),
        M(1, 22, 3, param1=12.5, lat_deg=lat + 1e-3, lon_deg=lon, alt_m=50.004),
        M(2, 16, 3, param1=3, param2=12.7, param3=7.9, param4=45, lat_deg=lat + 2e-3, lon_deg=lon, alt_m=123.456),
        M(3, 16, 3, lat_deg=lat + 3e-3, lon_deg=lon + 1e-3, alt_m=read_back_cm),
        M(4, 16, 6, param2=300, lat_deg=lat + 3e-3, lon_deg=lon + 2e-3, alt_m=100.0),
        M(5, 2000, 2, param1=0, param2=1.5, param3=3.7, param4=2),
        M(6, 206, 2, param1=25.5, param2=4, param3=1, param4=9),
        M(7, 203, 2, param1=1, param2=2, param3=-1, param4=1, lat_deg=1e-7),
        M(8, 178, 2, param1=0, param2=18.5, param3=-1),
        M(9, 112, 2, param1=2.5),
        M(10, 19, 3, param1=30.7, param3=-50, param4=1, lat_deg=lat + 4e-3, lon_deg=lon, alt_m=80),
        M(11, 18, 0, param1=2.5, param3=300, lat_deg=lat + 5e-3, lon_deg=lon, alt_m=700),
        M(12, 17, 3, param3=-120.6, lat_deg=lat + 6e-3, lon_deg=lon, alt_m=100.0),
        M(13, 177, 2, param1=2, param2=3),
        M(14, 20, 3),
    ]


@pytest.fixture(scope="module")
def sitl(tmp_path_factory: pytest.TempPathFactory) -> tuple[SitlRun, Path]:
    """One SITL session running every step below; the tests then check its results."""
    why = skip_reason()
    if why:
        pytest.skip(why)
    d = tmp_path_factory.mktemp("sitl")
    write_wpl(d / "probe.waypoints", _probe_rows())
    big = [M(i, 16, 3, lat_deg=-35.36 + 1e-4 * i, lon_deg=149.16, alt_m=100.0 + i % 7) for i in range(300)]
    (d / "big.waypoints").write_text(mission_wpl_text(big, (-35.363261, 149.16523, 584.0)))
    mission_25 = ROOT / "sitl_fixtures" / "protocol" / "mission_25.waypoints"

    def up(f: Path | str, name: str, *extra: str) -> Step:
        return Step(["lrta-mav", "upload", str(f), *LINK, "--backup", str(d / f"{name}.backup.waypoints"), "--json",
                     *extra], timeout_s=300)

    steps = [
        up(mission_25, "first"),                                                       # 0
        Step(["lrta-mav", "download", *LINK, "-o", str(d / "m25.waypoints"), "--json"]),   # 1
        Step(["lrta-mav", "download", *LINK, "-o", str(d / "m25.plan"), "--json"]),        # 2
        up(d / "probe.waypoints", "probe"),                                            # 3
        Step(["lrta-mav", "download", *LINK, "-o", str(d / "probe_back.waypoints"), "--json"]),  # 4
        up(d / "probe_back.waypoints", "probe_back"),                                  # 5
        up(d / "m25.plan", "m25plan"),                                                 # 6
        up(d / "m25.waypoints", "m25wpl"),                                             # 7
        up(d / "m25wpl.backup.waypoints", "restore_from_backup"),                      # 8
        Step(["lrta-mav", "upload", str(d / "big.waypoints"), *LINK, "--backup", str(d / "int.backup.waypoints"),
              "--json"], signal_on_line="upload: sending", signal_delay_s=1.0, signal_num=int(signal.SIGINT)),  # 9
        Step(["lrta-mav", "download", *LINK, "-o", str(d / "after_int.waypoints"), "--json"]),  # 10
        Step(["lrta-mav", "clear", *LINK, "--json"]),                                  # 11
        Step(["lrta-mav", "download", *LINK, "-o", str(d / "cleared.waypoints"), "--json"]),  # 12
        up(EXAMPLES[0], "param_check"),                                                # 13 (vehicle's own params)
    ]
    for m in EXAMPLES:                                                                 # 14..
        steps.append(up(m, f"example_{m.stem}", "--set-params"))
    run = run_with_sitl(steps, speedup=5.0, timeout_s=1500)
    return run, d


def _ok(run: SitlRun, i: int) -> dict:  # type: ignore[type-arg]
    s = run.steps[i]
    assert s.returncode == 0, f"step {i} {s.argv}: exit {s.returncode}\n{s.stderr[-2000:]}"
    assert "Traceback" not in s.stderr
    return dict(s.json())


def test_upload_verify_download(sitl: tuple[SitlRun, Path]) -> None:
    run, d = sitl
    res = _ok(run, 0)
    assert res["verified"] and res["items"] == 25 and res["autopilot"] == "ArduPilot"
    assert any("NAV_RETURN_TO_LAUNCH: frame 3 -> 0" in n for n in res["normalised"])
    assert len(read_mission_file(d / "m25.waypoints").items) == 24
    assert _ok(run, 2)["format"] == "plan"


def test_storage_model_matches_real_arduplane_field_by_field(sitl: tuple[SitlRun, Path]) -> None:
    """Every field of the probe read back exactly as AP_Mission's model predicts (else verify fails),
    and what ArduPlane changed is reported."""
    run, _d = sitl
    res = _ok(run, 3)
    assert res["verified"]
    notes = " | ".join(res["normalised"])
    for expect in ("NAV_TAKEOFF: param1 12.5 -> 12", "z 123.456 -> 123.45", "param2 300 -> 255",
                   "IMAGE_START_CAPTURE: frame 2 -> 0", "IMAGE_START_CAPTURE: param3 3.7 -> 3",
                   "NAV_LOITER_UNLIM: param3 -120.6 -> -120", "NAV_LOITER_TIME: param3 -50 -> -1"):
        assert expect in notes
    # item 3 (a read-back altitude) must not lose a centimetre: no z note for it
    assert not any(n.startswith("item 3 ") for n in res["normalised"])


def test_round_trip_of_every_file_is_the_identity(sitl: tuple[SitlRun, Path]) -> None:
    run, _d = sitl
    back = _ok(run, 5)
    # the downloaded probe is already in stored form; only home may move (SITL's home altitude drifts
    # by centimetres between a download and the next upload, and ArduPilot writes its own home at 0)
    assert back["verified"] and all(n.startswith("item 0 (home)") for n in back["normalised"]), back["normalised"]
    for i in (6, 7, 8):  # the .plan and .waypoints downloads and the backup file
        res = _ok(run, i)
        assert res["verified"] and res["items"] == 25
        assert all("home" in n or "RTL" in n or "NAV_RETURN_TO_LAUNCH" in n or "current flag" in n
                   for n in res["normalised"]), res["normalised"]


def test_interrupted_upload_restores_the_previous_mission(sitl: tuple[SitlRun, Path]) -> None:
    run, d = sitl
    s = run.steps[9]
    assert s.signalled and s.returncode == 130, s.stderr[-2000:]
    res = s.json()
    assert res["vehicle"] == "restored" and "restored and verified" in s.stderr
    assert _ok(run, 10)["items"] == 24  # the previous mission (mission 25) is there, not the 300 items
    assert [it.alt_m for it in read_mission_file(d / "after_int.waypoints").items] == \
        [it.alt_m for it in read_mission_file(d / "m25.waypoints").items]


def test_clear(sitl: tuple[SitlRun, Path]) -> None:
    run, _d = sitl
    _ok(run, 11)
    assert _ok(run, 12)["items"] == 0


def test_parameter_check_reads_the_real_parameters(sitl: tuple[SitlRun, Path]) -> None:
    run, _d = sitl
    s = run.steps[13]
    text = s.stdout + s.stderr
    assert s.returncode in (0, 9), s.stderr[-2000:]
    assert "NAVL1_PERIOD 15" in text and "ROLL_LIMIT_DEG 65" in text  # SITL's plane.parm values, read back
    if s.returncode == 9:
        assert json.loads(s.stdout)["code"] == 9 and "wider than planned" in s.stderr


@pytest.mark.parametrize("index, mission", list(enumerate(EXAMPLES)), ids=[m.stem for m in EXAMPLES])
def test_every_example_mission_uploads_and_verifies(sitl: tuple[SitlRun, Path], index: int, mission: Path) -> None:
    run, _d = sitl
    res = _ok(run, 14 + index)
    assert res["verified"] and res["vehicle"] == "new"
    kinds = sorted({n.split(": ", 1)[0].split(" ", 2)[-1] + " " + n.split(": ", 1)[1].split(" ", 1)[0]
                    for n in res["normalised"] if ": " in n})  # "NAV_LOITER_UNLIM param3", ...
    print(f"\n{mission.stem}: {res['items']} items verified on ArduPlane SITL, {len(res['normalised'])} "
          f"normalisations ({'; '.join(kinds)})")
    assert any(h.startswith("params: set NAVL1_PERIOD=") for h in res["history"])  # PARAM_SET on ArduPlane
