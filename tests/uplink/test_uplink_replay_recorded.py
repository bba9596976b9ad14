"""The recorded ArduPlane 4.6 SITL sessions (sitl_fixtures/protocol/) replayed against the
uploader: the replay peer sends the vehicle's recorded bytes and checks that every mission
message the uploader sends matches the recording (contents, targets, order)."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from lrta_mav.formats.wpl import read_wpl
from lrta_mav.mock.replay_peer import Recording, ReplayPeer, Segment
from lrta_mav.uplink import MissionResultError, Timing, open_session, upload_mission
from lrta_mav.uplink.transfer import download_items, upload_items
from lrta_mav.uplink.verify import compare_missions
from lrta_mav.wire import encode_items
from tests.helpers.uplink import PROTOCOL, as_file

#: the peer plays at 20x; the uploader must wait longer than the largest scaled gap
TIMING = Timing(heartbeat_s=2.0, discovery_s=0.1, gcs_heartbeat_s=0.2, response_s=0.3, retries=4)


def rec(name: str) -> Recording:
    return Recording.load(PROTOCOL / f"{name}.tlog")


def url_of(peer: ReplayPeer) -> str:
    assert peer.address is not None
    return f"udpout:127.0.0.1:{peer.address[1]}"


def _clean(peer: ReplayPeer) -> None:
    res = peer.wait(10.0)
    assert res.mismatches == [], res.mismatches
    assert res.finished and res.matched > 0


def test_upload_ok_full_safe_upload():
    """Backup download (download_ok), upload (upload_ok), read-back (download_ok): verified."""
    items = read_wpl(PROTOCOL / "mission_25.waypoints")
    with ReplayPeer([rec("download_ok"), rec("upload_ok"), rec("download_ok")]) as peer:
        rep = upload_mission(url_of(peer), as_file(items), timing=TIMING)
        _clean(peer)
    assert rep.verified and rep.autopilot == "ArduPilot"
    assert (rep.target_system, rep.target_component) == (1, 1)
    # the recorded differences are exactly what ArduPilot's storage model explains: home replaced at
    # seq 0 (its current flag is execution state) and RTL stored without a frame
    recorded = json.loads((PROTOCOL / "download_ok.json").read_text())["diffs_vs_uploaded"]
    assert len(recorded) == 4
    assert len(rep.normalised) == 2
    assert "home" in rep.normalised[0] and "NAV_RETURN_TO_LAUNCH: frame 3 -> 0" in rep.normalised[1]


def test_upload_ok_items_encode_like_the_recording():
    """What we send for mission_25.waypoints is bit-identical to the recorded MISSION_ITEM_INTs."""
    sent = read_wpl(PROTOCOL / "mission_25.waypoints")
    recorded = rec("upload_ok").gcs_items()
    diffs, _ = compare_missions(sent, recorded, ardupilot=False)
    assert diffs == []


def test_download_ok():
    with ReplayPeer([rec("download_ok")]) as peer, open_session(url_of(peer), timing=TIMING) as s:
        got = download_items(s)
        _clean(peer)
    sent = read_wpl(PROTOCOL / "mission_25.waypoints")
    diffs, tolerated = compare_missions(sent, got, ardupilot=True)
    assert diffs == [] and len(tolerated) == 2  # home replaced; RTL without a frame
    strict, _ = compare_missions(sent, got, ardupilot=False)
    assert len(strict) == 3  # without ArduPilot's model: item 0's lon and alt (its current is execution state) and
    # RTL's frame differ


def test_err_wrong_seq_invalid_sequence_mid_transfer_tolerated():
    r = rec("err_wrong_seq")
    b = r.gcs_items()
    with ReplayPeer([r]) as peer, open_session(url_of(peer), timing=TIMING) as s:
        stats = upload_items(s, encode_items(b))
        got = download_items(s)
        res = peer.wait(10.0)
    assert res.mismatches == [] and res.finished
    assert any("on purpose" in n for n in res.notes)
    assert stats.tolerated_acks and stats.repeats >= 1  # ACK 13, then request 5 again
    diffs, _ = compare_missions(b, got, ardupilot=True)
    assert diffs == []


def test_err_count0_clears():
    with ReplayPeer([rec("err_count0")]) as peer, open_session(url_of(peer), timing=TIMING) as s:
        upload_items(s, ())
        assert download_items(s) == ()
        _clean(peer)


@pytest.mark.parametrize("name,code,field", [("err_bad_frame", 2, "frame"),
                                             ("err_bad_command", 3, "command")])
def test_err_bad_item_rejected_and_mixed_mission_seen(name, code, field):
    r = rec(name)
    a = read_wpl(PROTOCOL / "mission_25.waypoints")
    sent = r.gcs_items()  # items 0-5 of B as recorded, item 5 with the bad frame/command
    bad = sent[5]
    b = tuple(replace(it, alt_m=150.0) if it.command == 16 and it.seq > 0 else it for it in a)
    b = (*b[:5], bad, *b[6:])
    assert getattr(bad, field) != getattr(a[5], field)
    with ReplayPeer([r]) as peer, open_session(url_of(peer), timing=TIMING) as s:
        with pytest.raises(MissionResultError) as ei:
            upload_items(s, encode_items(b))
        got = download_items(s)
        _clean(peer)
    assert ei.value.result == code and ei.value.step == "upload: item 5"
    meta = json.loads((PROTOCOL / f"{name}.json").read_text())
    assert [i for i in range(1, 24) if got[i] == _as_read(b[i])] == [
        i for i in meta["after_items_equal_B"]]


def _as_read(it):  # type: ignore[no-untyped-def]
    """An item as it comes back over MISSION_ITEM_INT (lat/lon through degE7)."""
    return replace(it, lat_deg=round(it.lat_deg * 1e7) / 1e7, lon_deg=round(it.lon_deg * 1e7) / 1e7)


def test_err_abandon_cancelled_after_silence_and_mixed():
    """The link goes quiet after item 9: ArduPlane re-requests 10, then OPERATION_CANCELLED."""
    r = rec("err_abandon")
    a = read_wpl(PROTOCOL / "mission_25.waypoints")
    b = tuple(replace(it, alt_m=150.0) if it.command == 16 and it.seq > 0 else it for it in a)
    assert r.gcs_items() == tuple(_as_read(it) for it in b[:10])
    timing = replace(TIMING, retries=20, upload_attempts=1)  # the recording holds one attempt
    with ReplayPeer([Segment(r, deaf_after=11)]) as peer, open_session(url_of(peer),
                                                                       timing=timing) as s:
        with pytest.raises(MissionResultError) as ei:
            upload_items(s, encode_items(b))
        got = download_items(s)
        _clean(peer)
    assert ei.value.result == 15 and "cancelled" in str(ei.value)
    assert [i for i in range(1, 24) if got[i] == _as_read(b[i])] == list(range(1, 10))
    assert all(got[i] == _as_read(a[i]) for i in range(10, 24))  # old items kept: MIXED
