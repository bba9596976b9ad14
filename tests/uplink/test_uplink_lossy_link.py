"""Lossy link beyond MAVSDK's system test: 20 % of all messages lost in BOTH directions, a
100-item mission, many seeded runs. Every run must end in a verified upload or a clean, specific
failure whose claim about the vehicle is true -- never a false success."""

from __future__ import annotations

import time

from lrta_mav.items import MissionItem
from lrta_mav.mock import Faults, LinkFaults, MockAutopilot
from lrta_mav.uplink import MissionError, MixedMissionError, Timing, upload_mission
from lrta_mav.uplink.verify import compare_missions

RUNS = 10
LOSS = 0.20
N_ITEMS = 100
#: vehicle: re-request every 10 ms, abort after 80 ms without an item (ArduPilot x0.015)
SCALE = 0.01
TIMING = Timing(heartbeat_s=2.0, gcs_heartbeat_s=0.05, response_s=0.01, retries=12, max_repeats=40)


def _mission(n: int, alt: float) -> tuple[MissionItem, ...]:
    home = MissionItem(seq=0, command=16, frame=0, current=1, lat_deg=-35.363261,
                       lon_deg=149.16523, alt_m=584.0)
    wps = [MissionItem(seq=i, command=16, frame=3, lat_deg=-35.363261 + 0.0005 * (i // 10),
                       lon_deg=149.16523 + 0.0007 * (i % 10), alt_m=alt) for i in range(1, n - 1)]
    rtl = MissionItem(seq=n - 1, command=20, frame=3)
    return (home, *wps, rtl)


def _runs(runs: int, loss: float, n_items: int, timing: Timing, scale: float,
          stop_after_failures: int | None = None) -> list[str]:
    """Upload ``n_items`` over a link losing ``loss`` each way; return one outcome per run."""
    old = _mission(n_items, 100.0)
    new = _mission(n_items, 150.0)
    outcomes: list[str] = []
    for run in range(runs):
        faults = Faults(uplink=LinkFaults(loss=loss), downlink=LinkFaults(loss=loss), seed=run)
        with MockAutopilot("udpin:127.0.0.1:0", faults=faults, mission=old,
                           time_scale=scale) as mock:
            assert mock.address is not None
            url = f"udpout:127.0.0.1:{mock.address[1]}"
            try:
                rep = upload_mission(url, new, timing=timing)
            except MixedMissionError:
                # loud; say whether the vehicle really differs from both missions
                held = mock.readback()
                really = (compare_missions(mock.readback(old), held, ardupilot=False)[0]
                          and compare_missions(new, held, ardupilot=True)[0])
                outcomes.append("loud MixedMissionError (vehicle " +
                                ("really mixed" if really else "state unknown to the GCS") + ")")
            except MissionError as exc:
                # a clean failure must tell the truth about what the vehicle holds
                assert exc.previous_mission_kept, exc
                diffs, _ = compare_missions(mock.readback(old), mock.readback(), ardupilot=False)
                assert diffs == [], f"run {run}: claimed restored but {diffs[:3]}"
                outcomes.append(f"clean failure: {type(exc).__name__} ({exc.result}) at {exc.step}")
            else:
                assert rep.verified
                # the vehicle really holds the new mission: never a false success
                diffs, _ = compare_missions(new, mock.readback(), ardupilot=True)
                assert diffs == [], f"run {run}: false success {diffs[:3]}"
                outcomes.append("verified")
            fails = len(outcomes) - outcomes.count("verified")
            if stop_after_failures is not None and fails >= stop_after_failures and run >= 1:
                break
    return outcomes


def _summary(label: str, outcomes: list[str], elapsed: float) -> None:
    ok = outcomes.count("verified")
    print(f"\n{label}, {elapsed:.1f} s: {len(outcomes)} runs, {ok} verified, "
          f"{len(outcomes) - ok} clean or loud failures, 0 false successes")
    for o in sorted(set(outcomes)):
        print(f"  {outcomes.count(o)} x {o}")


def test_lossy_link_never_false_success() -> None:
    t0 = time.monotonic()
    outcomes = _runs(RUNS, LOSS, N_ITEMS, TIMING, SCALE)
    _summary(f"lossy link {LOSS:.0%} both ways, {N_ITEMS} items", outcomes, time.monotonic() - t0)
    assert outcomes.count("verified") >= RUNS // 2  # the retries must actually work on such a link


def test_harsh_link_failures_are_clean() -> None:
    """35 % loss: ArduPilot's upload abort (8 re-requests) fires; every failure says the truth."""
    t0 = time.monotonic()
    harsh = Timing(heartbeat_s=2.0, gcs_heartbeat_s=0.05, response_s=0.01, retries=12, max_repeats=40)
    outcomes = _runs(12, 0.35, 40, harsh, SCALE, stop_after_failures=1)
    _summary("harsh link 35% both ways, 40 items", outcomes, time.monotonic() - t0)
    assert any(o != "verified" for o in outcomes)  # the failure path was exercised
