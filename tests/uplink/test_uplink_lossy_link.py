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


def test_lossy_link_never_false_success() -> None:
    old = _mission(N_ITEMS, 100.0)
    new = _mission(N_ITEMS, 150.0)
    outcomes: list[str] = []
    t0 = time.monotonic()
    for run in range(RUNS):
        faults = Faults(uplink=LinkFaults(loss=LOSS), downlink=LinkFaults(loss=LOSS), seed=run)
        with MockAutopilot("udpin:127.0.0.1:0", faults=faults, mission=old,
                           time_scale=SCALE) as mock:
            assert mock.address is not None
            url = f"udpout:127.0.0.1:{mock.address[1]}"
            try:
                rep = upload_mission(url, new, timing=TIMING)
            except MixedMissionError:
                outcomes.append("mixed (loud)")
            except MissionError as exc:
                # a clean failure must tell the truth about what the vehicle holds
                assert exc.restored, exc
                diffs, _ = compare_missions(mock.readback(old), mock.readback(), ardupilot=False)
                assert diffs == [], f"run {run}: claimed restored but {diffs[:3]}"
                outcomes.append(f"clean failure: {type(exc).__name__} ({exc.result}) at {exc.step}")
            else:
                assert rep.verified
                # the vehicle really holds the new mission: never a false success
                diffs, _ = compare_missions(new, mock.readback(), ardupilot=True)
                assert diffs == [], f"run {run}: false success {diffs[:3]}"
                outcomes.append("verified")
    elapsed = time.monotonic() - t0
    ok = outcomes.count("verified")
    print(f"\nlossy link: {RUNS} runs, {LOSS:.0%} loss both ways, {N_ITEMS} items, "
          f"{elapsed:.1f} s: {ok} verified, {RUNS - ok} clean failures, 0 false successes")
    for o in sorted(set(outcomes)):
        print(f"  {outcomes.count(o)} x {o}")
    assert ok >= RUNS // 2  # the retries must actually work on such a link
