"""Every file lrta-mav writes, read back by lrta-mav, uploads to the same vehicle as exactly the same
mission: ``download`` output and ``upload``'s backup, as ``.waypoints`` and ``.plan``, for ArduPilot,
PX4 and generic vehicles (the mock's personalities and real MAVSDK's ``MissionRawServer``).

Fault 1 of issue 9: against a vehicle without a home row, a download / backup re-uploaded lost its
first item (row 0 taken for the home placeholder).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from lrta_mav.autopilots import compare, for_heartbeat
from lrta_mav.cli import main
from lrta_mav.formats.reader import read_mission_file
from lrta_mav.items import MissionItem
from lrta_mav.mock import PERSONALITIES
from tests.helpers.mavsdk_peer import MavsdkVehicle, gcs_upload, have_mavsdk
from tests.helpers.uplink import rows_a, vehicle_rows

FAST = ["--timeout", "0.05", "--heartbeat-timeout", "3", "-q", "--target-system", "1", "--target-component", "1"]


def _camera_like_rows() -> tuple[MissionItem, ...]:
    """Mission A with the commands lrta-mav generates: take-off, waypoints, a camera trigger, loiter."""
    rows = list(rows_a())
    rows[5] = MissionItem(seq=5, command=2000, frame=2, param3=1.0)  # IMAGE_START_CAPTURE
    rows[-1] = MissionItem(seq=len(rows) - 1, command=17, frame=3, param3=123.0, lat_deg=rows[-2].lat_deg,
                           lon_deg=rows[-2].lon_deg, alt_m=100.0)  # NAV_LOITER_UNLIM
    return tuple(rows)


@pytest.mark.parametrize("fmt", ["waypoints", "plan"])
@pytest.mark.parametrize("personality", ["ardupilot", "px4", "generic"])
def test_download_then_upload_is_the_identity(make_mock, tmp_path: Path, personality: str, fmt: str) -> None:
    original = vehicle_rows(personality, _camera_like_rows())
    mock, url = make_mock(personality=personality, mission=original)
    before = mock.readback()
    f = tmp_path / f"down.{fmt}"
    assert main(["download", "--connect", url, "-o", str(f), *FAST]) == 0
    mock.set_mission(vehicle_rows(personality, rows_a()))  # something else on the vehicle meanwhile
    assert main(["upload", str(f), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *FAST]) == 0
    after = mock.readback()
    assert len(after) == len(before)
    prof = for_heartbeat(mock.personality.autopilot)
    assert compare(prof, before, after).equal  # same mission, every item (home: the vehicle's own)


@pytest.mark.parametrize("fmt", ["waypoints", "plan"])
@pytest.mark.parametrize("personality", ["ardupilot", "px4", "generic"])
def test_backup_file_re_uploads_the_previous_mission(make_mock, tmp_path: Path, personality: str,
                                                    fmt: str) -> None:
    previous = vehicle_rows(personality, _camera_like_rows())
    mock, url = make_mock(personality=personality, mission=previous)
    before = mock.readback()
    new = tmp_path / "new.waypoints"
    new.write_text((Path(__file__).resolve().parents[2] / "sitl_fixtures" / "protocol" / "mission_25.waypoints")
                   .read_text())
    backup = tmp_path / f"backup.{fmt}"
    assert main(["upload", str(new), "--connect", url, "--backup", str(backup), *FAST]) == 0
    assert main(["upload", str(backup), "--connect", url, "--backup", str(tmp_path / "b2.waypoints"), *FAST]) == 0
    after = mock.readback()
    assert len(after) == len(before) and compare(for_heartbeat(mock.personality.autopilot), before, after).equal


def test_a_row_0_that_is_not_a_home_row_is_kept(make_mock, tmp_path: Path) -> None:
    """A file written for a vehicle without home (row 0 = NAV_TAKEOFF) keeps every row as an item."""
    rows = vehicle_rows("px4", rows_a())  # no home row: row 0 is the take-off
    f = tmp_path / "no_home.waypoints"
    from lrta_mav.formats.wpl import write_wpl

    write_wpl(f, rows)
    mf = read_mission_file(f)
    assert mf.home is None and len(mf.items) == len(rows) and "kept as the first mission item" in mf.notes[0]
    for personality in ("px4", "ardupilot"):
        mock, url = make_mock(personality=personality, mission=())
        assert main(["upload", str(f), "--connect", url, "--backup", str(tmp_path / "b.waypoints"), *FAST]) == 0
        stored = mock.mission if personality == "px4" else mock.mission[1:]  # ArduPilot: a home placeholder first
        assert [it.command for it in stored] == [it.command for it in rows]  # the take-off survived


@pytest.mark.skipif(not have_mavsdk(), reason="MAVSDK (pip install 'mavsdk>=4') is not installed")
def test_round_trip_against_mavsdk_vehicle(tmp_path: Path) -> None:
    """The reported case: MAVSDK's server (autopilot GENERIC, no home row); a 27-item backup re-uploaded
    as 26 items with the take-off gone, and download -> upload went 26 -> 25."""
    mission = tuple(replace(it, current=int(it.seq == 0)) for it in vehicle_rows("generic", _camera_like_rows()))
    new = tmp_path / "new.waypoints"
    new.write_text((Path(__file__).resolve().parents[2] / "sitl_fixtures" / "protocol" / "mission_25.waypoints")
                   .read_text())
    with MavsdkVehicle() as vehicle:
        gcs_upload(vehicle.url, mission)  # put it there with MAVSDK's own ground station
        held0 = vehicle.held()
        files = []
        for fmt in ("waypoints", "plan"):
            down, backup = tmp_path / f"down.{fmt}", tmp_path / f"backup.{fmt}"
            assert main(["download", "--connect", vehicle.url, "-o", str(down), *FAST]) == 0
            assert main(["upload", str(new), "--connect", vehicle.url, "--backup", str(backup), *FAST]) == 0
            assert len(vehicle.held()) == 24
            assert main(["upload", str(backup), "--connect", vehicle.url, "--backup", str(tmp_path / "x.waypoints"),
                         *FAST]) == 0
            files += [backup, down]
        for f in files:
            assert main(["upload", str(new), "--connect", vehicle.url, "--backup", str(tmp_path / "y.waypoints"),
                         *FAST]) == 0  # something else
            assert main(["upload", str(f), "--connect", vehicle.url, "--backup", str(tmp_path / "x.waypoints"),
                         *FAST]) == 0
            held = vehicle.held()
            assert len(held) == len(held0) and held[0].command == 22, f  # the take-off is still there
            assert compare(PERSONALITIES["generic"].profile, held0, held).equal, f
