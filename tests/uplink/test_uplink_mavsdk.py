"""Real peers the project did not write: MAVSDK's vehicle (``MissionRawServer``) and MAVSDK's ground
station (``MissionRaw``), from PyPI ``mavsdk>=4`` (MAVSDK's C++ library). Skips without it.

The lossy-link run here is small and judged by outcome only; the figure (share of uploads verified
at 20 % loss both ways, 100 items, default options) is measured by ``benchmarks/lossy_link.py``.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from lrta_mav.autopilots import GENERIC, compare
from lrta_mav.cli import main
from lrta_mav.formats.reader import MissionFile, read_mission_file
from lrta_mav.items import MissionItem
from lrta_mav.uplink import MissionError, MixedMissionError, Timing, upload_mission
from tests.helpers.mavsdk_peer import MavsdkVehicle, gcs_download, gcs_upload, have_mavsdk
from tests.helpers.relay import UdpRelay
from tests.helpers.uplink import rows_a, vehicle_rows

pytestmark = pytest.mark.skipif(not have_mavsdk(), reason="MAVSDK (pip install 'mavsdk>=4') is not installed")
ARGS = ["--timeout", "0.05", "--heartbeat-timeout", "3", "-q", "--target-system", "1", "--target-component", "1"]


def _mission(n: int, alt: float) -> tuple[MissionItem, ...]:
    return tuple(MissionItem(seq=i, command=16, frame=3, lat_deg=-35.36 + 1e-4 * i, lon_deg=149.16, alt_m=alt,
                             current=int(i == 0)) for i in range(n))


def test_lrta_mav_upload_download_clear_against_mavsdk_vehicle(tmp_path: Path) -> None:
    with MavsdkVehicle() as vehicle:
        gcs_upload(vehicle.url, _mission(10, 100.0))
        wpl = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "protocol" / "mission_25.waypoints"
        assert main(["upload", str(wpl), "--connect", vehicle.url, "--backup", str(tmp_path / "b.plan"), *ARGS]) == 0
        held = vehicle.held()
        assert len(held) == 24 and held[0].command == 22  # no home row to a generic vehicle, take-off kept
        assert len(read_mission_file(tmp_path / "b.plan").items) == 10  # the previous mission, every item
        assert gcs_download(vehicle.url) == held  # MAVSDK's own ground station agrees
        assert main(["download", "--connect", vehicle.url, "-o", str(tmp_path / "d.waypoints"), *ARGS]) == 0
        assert compare(GENERIC, held, read_mission_file(tmp_path / "d.waypoints").items).equal
        assert main(["clear", "--connect", vehicle.url, *ARGS]) == 0
        vehicle.wait_for(lambda e: e["event"] == "clear", 5.0)
        assert vehicle.held() == ()


@pytest.mark.parametrize("personality", ["ardupilot", "px4", "generic"])
def test_mavsdk_ground_station_against_the_mock(make_mock, personality: str) -> None:
    rows = tuple(replace(it, current=int(it.seq == 0)) for it in vehicle_rows(personality, rows_a()))
    mock, url = make_mock(personality=personality, mission=(), time_scale=1.0)
    gcs_upload(url, rows)  # MAVSDK's GCS: its own timeouts (0.5 s, 5 retries) against the mock
    assert len(mock.mission) == len(rows)
    got = gcs_download(url)
    assert compare(GENERIC, mock.readback(), got).equal  # MAVSDK reads exactly what the mock's profile returns
    assert compare(mock.personality.profile, rows, got).equal


def test_lossy_link_to_mavsdk_vehicle_never_false_success() -> None:
    """20 % loss both ways through a relay, default timing: verified or a clean, true failure.

    One seeded run (about 20 s, bound by the vehicle's own timers); the 40-run measurement of the
    same exchange is ``benchmarks/lossy_link.py --vehicle mavsdk`` (benchmarks/results/lossy_link.md).
    """
    outcomes = []
    old, new = _mission(30, 100.0), _mission(40, 150.0)
    for seed in range(1):
        with MavsdkVehicle() as vehicle:
            gcs_upload(vehicle.url, old)
            with UdpRelay(vehicle.port, loss_up=0.2, loss_down=0.2, seed=seed) as relay:
                try:
                    rep = upload_mission(relay.url, MissionFile(new, None, "items", "new"),
                                         timing=Timing(discovery_s=0.2), target_system=1, target_component=1)
                except MixedMissionError:
                    outcomes.append("loud mixed")
                except MissionError as exc:
                    assert exc.previous_mission_kept
                    assert [it.alt_m for it in vehicle.held()] == [100.0] * 30, exc
                    outcomes.append(f"clean failure at {exc.step}")
                else:
                    assert rep.verified
                    assert [it.alt_m for it in vehicle.held()] == [150.0] * 40  # never a false success
                    outcomes.append("verified")
    print(f"\nMAVSDK vehicle, 20 % loss both ways, 40 items: {outcomes}")
    assert len(outcomes) == 1
