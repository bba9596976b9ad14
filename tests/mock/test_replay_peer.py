"""The replay peer itself: it must catch a ground station that deviates from the recording."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from lrta_mav.formats.wpl import read_wpl
from lrta_mav.mock.replay_peer import Recording, ReplayPeer
from lrta_mav.uplink import MissionError, Timing, open_session
from lrta_mav.uplink.transfer import upload_items
from lrta_mav.wire import encode_items

PROTOCOL = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "protocol"
TIMING = Timing(heartbeat_s=2.0, discovery_s=0.1, gcs_heartbeat_s=0.2, response_s=0.3, retries=2, patience_s=1.0)


def _run(items):  # type: ignore[no-untyped-def]
    with ReplayPeer([Recording.load(PROTOCOL / "upload_ok.tlog")],
                    expect_timeout_s=1.0) as peer:
        assert peer.address is not None
        with open_session(f"udpout:127.0.0.1:{peer.address[1]}", timing=TIMING) as s:
            try:
                upload_items(s, encode_items(items))
            except MissionError:
                pass
        return peer.wait(5.0)


def test_recording_parses_both_directions():
    r = Recording.load(PROTOCOL / "upload_ok.tlog")
    names = [(e.from_gcs, e.msg.get_type()) for e in r.events]
    assert names.count((True, "MISSION_ITEM_INT")) == 25
    assert names.count((False, "MISSION_REQUEST")) == 25
    assert r.heartbeat() is not None
    assert len(r.gcs_items()) == 25 and r.gcs_items()[24].command == 20


def test_peer_accepts_the_recorded_items():
    res = _run(read_wpl(PROTOCOL / "mission_25.waypoints"))
    assert res.mismatches == [] and res.finished and res.matched == 26  # COUNT + 25 items


def test_peer_catches_a_changed_item():
    items = list(read_wpl(PROTOCOL / "mission_25.waypoints"))
    items[7] = replace(items[7], lon_deg=items[7].lon_deg + 1e-7)  # one degE7 step
    res = _run(items)
    assert res.mismatches and "MISSION_ITEM_INT(seq=7" in res.mismatches[0]
    assert "y: " in res.mismatches[0]  # names the differing field


def test_peer_catches_a_wrong_count():
    items = read_wpl(PROTOCOL / "mission_25.waypoints")[:24]
    res = _run(items)
    assert res.mismatches and "count=25" in res.mismatches[0] and not res.finished
