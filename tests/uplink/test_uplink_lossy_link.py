"""Lossy links, judged by outcome only (never by wall time): every run must end in a verified upload
or a clean, specific failure whose claim about the vehicle is true -- never a false success.

The mock runs at 0.1x ArduPilot's timings (re-request every 0.1 s, abort 0.8 s after the last item)
and the ground station with the default adaptive timeouts (0.1-1.5 s): no timer is shorter than
100 ms, so a loaded machine slows the runs down but does not change what they prove. The figure
(share verified at 20 % loss, 100 items, real timings, against MAVSDK's vehicle and this mock) is
measured by ``benchmarks/lossy_link.py``, not here.
"""

from __future__ import annotations

from lrta_mav.autopilots import ARDUPILOT, GENERIC, compare
from lrta_mav.formats.reader import MissionFile
from lrta_mav.items import MissionItem
from lrta_mav.mock import Faults, LinkFaults, MockAutopilot
from lrta_mav.uplink import MissionError, MixedMissionError, Timing, upload_mission

SCALE = 0.1
TIMING = Timing(heartbeat_s=5.0, discovery_s=0.2, patience_s=1.0)


def _mission(n: int, alt: float) -> tuple[MissionItem, ...]:
    home = MissionItem(seq=0, command=16, frame=0, current=1, lat_deg=-35.363261, lon_deg=149.16523, alt_m=584.0)
    wps = [MissionItem(seq=i, command=16, frame=3, lat_deg=-35.363261 + 0.0005 * (i // 10),
                       lon_deg=149.16523 + 0.0007 * (i % 10), alt_m=alt) for i in range(1, n - 1)]
    rtl = MissionItem(seq=n - 1, command=20, frame=3)
    return (home, *wps, rtl)


def _runs(runs: int, loss: float, n_items: int) -> list[str]:
    """Upload ``n_items`` over a link losing ``loss`` each way; return one outcome per run."""
    old = _mission(n_items, 100.0)
    new = _mission(n_items, 150.0)
    new_file = MissionFile(tuple(it.with_seq(i) for i, it in enumerate(new[1:])), None, "items", "new",
                           home_row=new[0])
    outcomes: list[str] = []
    for run in range(runs):
        faults = Faults(uplink=LinkFaults(loss=loss), downlink=LinkFaults(loss=loss), seed=run)
        with MockAutopilot("udpin:127.0.0.1:0", faults=faults, mission=old, time_scale=SCALE) as mock:
            assert mock.address is not None
            url = f"udpout:127.0.0.1:{mock.address[1]}"
            try:
                rep = upload_mission(url, new_file, timing=TIMING)
            except MixedMissionError:
                outcomes.append("loud MixedMissionError")
            except MissionError as exc:
                # a clean failure must tell the truth about what the vehicle holds
                assert exc.previous_mission_kept, exc
                held = mock.readback()
                assert compare(ARDUPILOT, mock.readback(old), held).equal, f"run {run}: claimed {exc.vehicle}"
                outcomes.append(f"clean failure: {type(exc).__name__} ({exc.result}) at {exc.step}")
            else:
                assert rep.verified
                # the vehicle really holds the new mission: never a false success
                assert compare(GENERIC, mock.readback(new), mock.readback()).equal, f"run {run}: false success"
                outcomes.append("verified")
    return outcomes


def test_lossy_link_20_percent_never_false_success() -> None:
    outcomes = _runs(2, 0.20, 20)
    ok = outcomes.count("verified")
    print(f"\n20 % loss both ways, 20 items: {len(outcomes)} runs, {ok} verified; {sorted(set(outcomes))}")
    assert ok >= 1  # the retries do work on such a link (the share is measured by the benchmark)


def test_harsh_link_failures_are_clean() -> None:
    """40 % loss: failures happen (ArduPilot's abort, lost cancels); every one says the truth."""
    outcomes = _runs(1, 0.40, 10)
    print(f"\n40 % loss both ways, 10 items: {sorted(outcomes)}")
    assert len(outcomes) == 1


def test_last_item_lost_once_still_verifies_on_ardupilot() -> None:
    """The last item lost on the way: ArduPilot asks for it again after its re-request interval (here
    0.51 s) and denies downloads until its upload is complete. The previous uploader stopped waiting
    for the final MISSION_ACK after three of its own timeouts (0.3 s on loopback), started the
    read-back, got MAV_MISSION_DENIED and failed a good upload (seen in the 20 % loss benchmark)."""
    from tests.helpers.relay import UdpRelay

    old = _mission(12, 100.0)
    new = _mission(12, 150.0)
    new_file = MissionFile(tuple(it.with_seq(i) for i, it in enumerate(new[1:])), None, "items", "new",
                           home_row=new[0])
    last_seq = len(new) - 1  # on the wire: home at seq 0, then the items
    dropped: list[int] = []

    def drop_last_once(direction: str, msgs: list) -> bool:  # type: ignore[type-arg]
        # the first item sent up with the last seq belongs to the new mission (the backup came down)
        if direction == "up" and not dropped and any(
                m.get_type() == "MISSION_ITEM_INT" and int(m.seq) == last_seq for m in msgs):
            dropped.append(last_seq)
            return True
        return False

    with MockAutopilot("udpin:127.0.0.1:0", mission=old, time_scale=0.5) as mock:
        assert mock.address is not None
        with UdpRelay(mock.address[1], drop=drop_last_once) as relay:
            rep = upload_mission(relay.url, new_file, timing=TIMING)
        assert dropped, "the relay never saw the last item"
        assert rep.verified
        assert compare(GENERIC, mock.readback(new), mock.readback()).equal
