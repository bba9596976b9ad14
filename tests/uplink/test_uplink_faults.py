"""One test per failure case of MAVLINK.md: QGroundControl MockLink modes, MAVSDK checks,
ArduPilot/PX4 behaviours. Each asserts success after retry, or the specific error with the
vehicle left holding its previous mission (nothing reported as uploaded)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from lrta_mav.errors import InputError
from lrta_mav.formats.reader import MissionFile
from lrta_mav.items import MissionItem
from lrta_mav.mock import PX4, Faults, LinkFaults
from lrta_mav.uplink import (
    Interrupted,
    LinkError,
    MissionProtocolError,
    MissionResultError,
    MissionTimeoutError,
    MixedMissionError,
    VerificationError,
    download_mission,
    upload_mission,
)
from lrta_mav.uplink.results import RESULTS
from tests.helpers.uplink import FAST, as_file, received


def _assert_untouched(exc: BaseException, mock, mission_a) -> None:  # type: ignore[no-untyped-def]
    """The error says the vehicle holds its old mission (restored, or never changed), and it does."""
    assert getattr(exc, "previous_mission_kept", False) is True
    assert ("restored and verified" in str(exc)) or ("untouched" in str(exc))
    # the restore sends what it read back, so compare as a ground station sees it
    assert mock.readback() == mock.readback(mission_a)


# ----------------------------------------------------------------- MockLink: upload family
def test_ok_upload_ardupilot(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a)
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and rep.autopilot == "ArduPilot"
    assert mock.mission[1:] == mission_b[1:]
    assert received(mock, "MISSION_ITEM_INT") == list(range(25))  # answered id 40 with ITEM_INT
    assert all(n != "MISSION_REQUEST_INT" for _t, d, n, _s in mock.log if d == "tx")
    assert any("NAV_RETURN_TO_LAUNCH: frame 3 -> 0" in t for t in rep.normalised)
    assert rep.backup[1:] == mock.readback(mission_a)[1:]
    assert rep.backup[0].alt_m == pytest.approx(mock.home[2], abs=1e-3)


def test_no_response_to_count_gives_up_after_retries(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_count_no_response"))
    with pytest.raises(MissionTimeoutError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.step == "upload: MISSION_COUNT" and ei.value.result is None
    counts = received(mock, "MISSION_COUNT")
    assert len(counts) == FAST.retries + 1  # 6 tries; no restore: the read-back shows nothing changed
    assert ei.value.vehicle == "unchanged" and "none of the 24 new items had been requested" in str(ei.value)
    _assert_untouched(ei.value, mock, mission_a)


def test_no_response_to_first_count_succeeds_after_retry(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_count_first_response"))
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and rep.retries >= 1
    assert mock.mission[1:] == mission_b[1:]


def test_no_request_for_item_1(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_request1_no_response"))
    with pytest.raises(MissionTimeoutError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.step == "upload: item 1"
    _assert_untouched(ei.value, mock, mission_a)


@pytest.mark.parametrize("mode", ["write_request0_incorrect_sequence",
                                  "write_request1_incorrect_sequence"])
def test_request_out_of_range(make_mock, mission_a, mission_b, mode):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode=mode))
    with pytest.raises(MissionProtocolError, match="outside the 25 items") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.step == "upload: item 25"
    _assert_untouched(ei.value, mock, mission_a)


@pytest.mark.parametrize("mode,step", [("write_request0_error_ack", "upload: MISSION_COUNT"),
                                       ("write_request1_error_ack", "upload: item 0")])
def test_error_ack_at_item(make_mock, mission_a, mission_b, mode, step):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode=mode))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.result == 1 and ei.value.step == step
    assert "MAV_MISSION_ERROR" in str(ei.value)
    _assert_untouched(ei.value, mock, mission_a)


def test_no_final_ack_the_read_back_decides(make_mock, mission_a, mission_b):
    """Nothing is sent after the last item (a lost final ACK is never resent); the read-back shows
    whether the vehicle holds the whole new mission."""
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_final_ack_no_response"))
    rep = upload_mission(url, as_file(mission_b), timing=FAST, verify=False)
    assert rep.verified and mock.mission[1:] == mission_b[1:]
    assert any("final MISSION_ACK did not arrive" in h for h in rep.history)
    assert received(mock, "MISSION_ITEM_INT").count(24) == 1  # the last item was not sent again


def test_no_final_ack_and_a_wrong_vehicle_mission_restores(make_mock, mission_a, mission_b):
    """Final ACK missing and the vehicle does not hold the new mission: a failure, restored."""
    from lrta_mav.autopilots import Stored

    def store(w, t):  # type: ignore[no-untyped-def]  # keeps B's 150 m waypoints at 149 m
        return Stored(replace(w, z=149.0)) if w.z == 150.0 else PX4.profile.store(w, t)

    odd = replace(PX4, profile=replace(PX4.profile, store=store))
    start = tuple(it.with_seq(i) for i, it in enumerate(mission_a[1:24]))
    mock, url = make_mock(personality=odd, mission=start, faults=Faults(mode="write_final_ack_no_response"))
    with pytest.raises(VerificationError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.restored and "all 24 new items but its final MISSION_ACK never came" in str(ei.value)


def test_error_final_ack(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_final_ack_error_ack"))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.result == 1 and ei.value.step == "upload: final MISSION_ACK"
    _assert_untouched(ei.value, mock, mission_a)


def test_early_accepted_is_an_error(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="write_final_ack_missing_requests"))
    with pytest.raises(MissionProtocolError, match="ACCEPTED before requesting every item") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    _assert_untouched(ei.value, mock, mission_a)


# ----------------------------------------------------------------- MockLink: download family
def test_download_no_response_to_request_list(make_mock, mission_a):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="read_request_list_no_response"))
    with pytest.raises(MissionTimeoutError) as ei:
        download_mission(url, timing=FAST)
    assert ei.value.step == "download: MISSION_REQUEST_LIST"
    assert len(received(mock, "MISSION_REQUEST_LIST")) == FAST.retries + 1


@pytest.mark.parametrize("seq", [0, 1])
def test_download_no_response_to_request(make_mock, mission_a, seq):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode=f"read_request{seq}_no_response"))
    with pytest.raises(MissionTimeoutError) as ei:
        download_mission(url, timing=FAST)
    assert ei.value.step == f"download: item {seq}"


@pytest.mark.parametrize("seq", [0, 1])
def test_download_incorrect_sequence(make_mock, mission_a, seq):
    """A vehicle that always answers with the wrong item: a protocol error after every attempt."""
    _mock, url = make_mock(mission=mission_a,
                           faults=Faults(mode=f"read_request{seq}_incorrect_sequence", transfers=0))
    with pytest.raises(MissionProtocolError, match=f"request for item {seq} with item {seq + 1}"):
        download_mission(url, timing=replace(FAST, upload_attempts=2))


@pytest.mark.parametrize("seq", [0, 1])
def test_download_stuck_on_a_wrong_item_asks_again_from_request_list(make_mock, mission_a, seq):
    """A server stuck answering another item (MAVSDK's, once in 40 runs at 20 % loss) is asked
    again from MISSION_REQUEST_LIST, which starts a new transfer on MAVSDK's server; a vehicle that
    stays wrong still ends in the protocol error."""
    mock, url = make_mock(mission=mission_a,
                          faults=Faults(mode=f"read_request{seq}_incorrect_sequence", transfers=0))
    with pytest.raises(MissionProtocolError, match=f"request for item {seq} with item {seq + 1}"):
        download_mission(url, timing=replace(FAST, upload_attempts=2))
    assert len(received(mock, "MISSION_REQUEST_LIST")) == 2


@pytest.mark.parametrize("seq", [0, 1])
def test_download_error_ack(make_mock, mission_a, seq):
    _mock, url = make_mock(mission=mission_a, faults=Faults(mode=f"read_request{seq}_error_ack"))
    with pytest.raises(MissionResultError) as ei:
        download_mission(url, timing=FAST)
    assert ei.value.result == 1 and ei.value.step == f"download: item {seq}"


def test_failed_backup_download_touches_nothing(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(mode="read_request1_error_ack"))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.step == "backup: item 1"
    assert ei.value.untouched and not ei.value.restored and "not changed" in str(ei.value)
    assert received(mock, "MISSION_COUNT") == [] and mock.mission == mission_a


# ----------------------------------------------------------------- MAVSDK checks
@pytest.mark.parametrize("code", [c for c in range(1, 16) if c not in (4, 13)])
def test_every_nack_code(make_mock, mission_a, mission_b, code):
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=code, nack_at="count"))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.result == code
    assert RESULTS[code][0] in str(ei.value) and RESULTS[code][1] in str(ei.value)
    _assert_untouched(ei.value, mock, mission_a)


def test_no_space_at_count_is_retried_once_after_a_wait(make_mock, mission_a, mission_b):
    """ArduPlane refused the first upload after boot with NO_SPACE once; the retry succeeded."""
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=4, nack_at="count", transfers=1))
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and mock.mission[1:] == mission_b[1:]
    assert any("lack of space" in h and "transient" in h for h in rep.history)
    assert received(mock, "MISSION_COUNT")[:2] == [None, None]


def test_no_space_twice_says_what_is_known(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=4, nack_at="count", transfers=0))
    with pytest.raises(MissionResultError, match="refused twice") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.result == 4 and "lack of space" in str(ei.value)
    _assert_untouched(ei.value, mock, mission_a)


def test_nack_messages_are_distinct():
    assert len({text for _n, text in RESULTS.values()}) == 16


def test_invalid_sequence_mid_transfer_is_tolerated(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=13, nack_at=5))
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and rep.tolerated_acks and mock.mission[1:] == mission_b[1:]


def test_accepted_instead_of_a_request_is_early_accepted(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=0, nack_at=3))
    with pytest.raises(MissionProtocolError, match="NOT complete") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    _assert_untouched(ei.value, mock, mission_a)


def test_repeat_requests_are_answered(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(downlink=LinkFaults(duplicate=1.0)))
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and rep.repeats >= 20
    assert mock.mission[1:] == mission_b[1:]


def test_too_many_repeats_gives_up(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(ignore_items_from=7))
    timing = replace(FAST, max_repeats=3)
    with pytest.raises(MissionProtocolError, match="requested item 7 4 times") as ei:
        upload_mission(url, as_file(mission_b), timing=timing)
    _assert_untouched(ei.value, mock, mission_a)


@pytest.mark.parametrize("bad,field", [
    ((), None),
    ("gap", "item 1.seq"),
    ("nan", "item 2.lat_deg"),
    ("lat", "item 2.lat_deg"),
    ("current", "item 3.current"),
])
def test_bad_local_list_rejected_before_sending(make_mock, mission_a, bad, field):
    mock, url = make_mock(mission=mission_a)
    items = list(as_file(mission_a).items)  # the mission items proper (numbered without the home row)
    if bad == "gap":
        items = [items[0], *items[2:]]
    elif bad == "nan":
        items[2] = replace(items[2], lat_deg=float("nan"))
    elif bad == "lat":
        items[2] = replace(items[2], lat_deg=91.0)
    elif bad == "current":
        items[2] = replace(items[2], current=1)
        items[3] = replace(items[3], current=1)
    elif bad == ():
        items = []
    with pytest.raises(InputError) as ei:
        upload_mission(url, MissionFile(tuple(items), None, "items", "m"), timing=FAST)
    if field:
        assert ei.value.field == field
    assert [e for e in mock.log if e[1] == "rx"] == []


def test_cancel_restores(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a)

    def progress(phase: str, done: int, total: int) -> None:
        if phase == "upload" and done == 8:
            raise KeyboardInterrupt

    with pytest.raises(Interrupted) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST, progress=progress)
    assert ei.value.exit_code == 130 and ei.value.vehicle == "restored"
    assert mock.readback() == mock.readback(mission_a)


def test_download_without_duplicates(make_mock, mission_a):
    mock, url = make_mock(mission=mission_a, faults=Faults(downlink=LinkFaults(duplicate=1.0)))
    got = download_mission(url, timing=FAST).rows
    assert [it.seq for it in got] == list(range(25))
    assert [it.lat_deg for it in got[1:]] == pytest.approx([it.lat_deg for it in mission_a[1:]],
                                                           abs=1e-7)


# ----------------------------------------------------------------- ArduPilot / PX4 behaviours
def test_upload_abort_after_silence_is_cancelled(make_mock, mission_a, mission_b):
    """ArduPilot's 8 s abort (scaled): re-requests, then OPERATION_CANCELLED."""
    mock, url = make_mock(mission=mission_a, faults=Faults(ignore_items_from=10))
    timing = replace(FAST, max_repeats=1000, retries=50)
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=timing)
    assert ei.value.result == 15 and ei.value.step == "upload: item 10"
    assert "Mission upload timeout" in mock.statustexts
    assert received(mock, "MISSION_ITEM_INT").count(10) >= 3  # it re-requested item 10
    _assert_untouched(ei.value, mock, mission_a)


def test_restore_that_fails_but_leaves_old_mission_is_not_called_mixed(make_mock, mission_a,
                                                                         mission_b):
    """Every upload is refused at item 10; the restore rewrites 0-9, so the old mission is whole."""
    mock, url = make_mock(mission=mission_a, faults=Faults(nack=1, nack_at=10, transfers=0))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.restored and "still holds its previous mission" in str(ei.value)
    assert mock.readback() == mock.readback(mission_a)


def test_silent_vehicle_mid_upload_is_loud_mixed(make_mock, mission_a, mission_b, tmp_path):
    from lrta_mav.commands.upload import backup_saver

    mock, url = make_mock(mission=mission_a, faults=Faults(silent_after=10))
    backup = tmp_path / "before.waypoints"
    with pytest.raises(MixedMissionError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST, save_backup=backup_saver(str(backup)))
    exc = ei.value
    assert exc.exit_code == 7 and "MIXED" in str(exc) and "DO NOT FLY" in str(exc)
    assert isinstance(exc.original, MissionTimeoutError)
    assert str(backup) in str(exc) and backup.read_text().startswith("QGC WPL 110")
    held = mock.mission
    # items written in place, nothing rolled back (as recorded from ArduPlane)
    assert held[5] == mission_b[5] and held[15] == mission_a[15] and held[5] != mission_a[5]


def test_silent_vehicle_no_heartbeat(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(silent_after=0))
    with pytest.raises(LinkError, match="no autopilot HEARTBEAT") as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.exit_code == 4 and received(mock, "MISSION_COUNT") == []


def test_capacity_no_space(make_mock, mission_a, mission_b):
    mock, url = make_mock(mission=mission_a, faults=Faults(capacity=25))
    more = tuple(mission_b) + tuple(replace(mission_b[2], seq=25 + i) for i in range(3))
    with pytest.raises(MissionResultError) as ei:
        upload_mission(url, as_file(more), timing=FAST)
    assert ei.value.result == 4 and "NO_SPACE" in str(ei.value)
    _assert_untouched(ei.value, mock, mission_a)


def test_px4_strict_component_and_no_home(make_mock, mission_a, mission_b):
    mock, url = make_mock(personality="px4", component_id=1, mission=())
    rep = upload_mission(url, as_file(mission_b), timing=FAST)  # .waypoints convention: item 0 is home
    assert rep.autopilot == "PX4" and rep.target_component == 1 and rep.verified
    assert mock.mission == tuple(it.with_seq(i) for i, it in enumerate(mission_b[1:]))
    # PX4 reads positions back in the _INT frames: the only normalisation its profile expects here
    # (RTL with a position is outside lrta-mav's PX4 model: compared as sent, and equal)
    assert rep.normalised and all("frame 3 -> 6" in n or "compared as sent" in n for n in rep.normalised)


def test_px4_drops_wrong_target_component(make_mock):
    """Without the component id from the HEARTBEAT nothing would be answered."""
    from lrta_mav.uplink.link import open_connection

    mock, url = make_mock(personality="px4", component_id=1, mission=())
    conn = open_connection(url)
    try:
        conn.mav.heartbeat_send(6, 8, 0, 0, 0)
        conn.recv_match(type="HEARTBEAT", blocking=True, timeout=2)
        conn.mav.mission_request_list_send(1, 99, mission_type=0)
        assert conn.recv_match(type="MISSION_COUNT", blocking=True, timeout=0.3) is None
        conn.mav.mission_request_list_send(1, 1, mission_type=0)
        assert conn.recv_match(type="MISSION_COUNT", blocking=True, timeout=2) is not None
    finally:
        conn.close()


def test_ardupilot_without_home_item_keeps_first_real_item(make_mock, mission_a):
    mock, url = make_mock(mission=mission_a)
    user = tuple(it.with_seq(i) for i, it in enumerate(mission_a[1:]))  # no home placeholder
    rep = upload_mission(url, MissionFile(user, None, "items", "user"), timing=FAST)
    assert rep.verified and len(mock.mission) == 25
    assert mock.mission[1] == mission_a[1]  # the take-off survived, home went in front


def test_readback_difference_beyond_tolerated_fails_and_restores(make_mock, mission_a, mission_b):
    """A PX4 that returned RTL with frame 0 is not what PX4's profile models: an error, restored."""
    from lrta_mav.autopilots import Stored

    def odd_store(w, t):  # type: ignore[no-untyped-def]
        return Stored(replace(w, frame=0)) if w.command == 20 else PX4.profile.store(w, t)

    odd_px4 = replace(PX4, profile=replace(PX4.profile, store=odd_store))
    start = tuple(it.with_seq(i) for i, it in enumerate(mission_a[1:24]))  # no RTL: restorable
    mock, url = make_mock(personality=odd_px4, mission=start)
    with pytest.raises(VerificationError) as ei:
        upload_mission(url, as_file(mission_b), timing=FAST)
    assert ei.value.exit_code == 6 and any("frame" in d for d in ei.value.diffs)
    assert ei.value.restored and mock.readback() == mock.readback(start)


def test_tcp_transport(make_mock, mission_a, mission_b):
    mock, url = make_mock(transport="tcp", mission=mission_a)
    rep = upload_mission(url, as_file(mission_b), timing=FAST)
    assert rep.verified and mock.mission[1:] == mission_b[1:]


def test_bad_url_is_bad_input_before_any_socket(tmp_path):
    f = tmp_path / "x.waypoints"
    f.write_text("QGC WPL 110\n")
    with pytest.raises(InputError, match="not a connection URL.*accepted forms") as ei:
        download_mission(str(f), timing=FAST)
    assert ei.value.exit_code == 2


def test_item_int_rounds_not_truncates():
    from lrta_mav.wire import deg_to_e7, encode_item

    assert deg_to_e7(-102.024217) == -1020242170
    assert int(-102.024217 * 1e7) == -1020242169  # what truncation would send
    f = encode_item(MissionItem(seq=0, command=16, lat_deg=-35.3632610, lon_deg=149.16523)).fields()
    assert f["x"] == -353632610 and f["y"] == 1491652300 and f["mission_type"] == 0


def test_links_speak_mavlink2_so_mission_type_is_on_the_wire(make_mock):
    """``mission_type`` is a MAVLink 2 extension: a MAVLink 1 frame would silently drop it."""
    from lrta_mav.uplink.link import open_connection

    _mock, url = make_mock()
    conn = open_connection(url)
    try:
        frame = conn.mav.mission_count_encode(1, 1, 3, mission_type=0).pack(conn.mav)
        assert frame[0] == 0xFD  # MAVLink 2 magic
        assert conn.WIRE_PROTOCOL_VERSION == "2.0"
    finally:
        conn.close()


def test_progress_printer_bar_on_tty_lines_otherwise():
    import io

    from lrta_mav.commands.linkopts import ProgressPrinter

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty, plain = Tty(), io.StringIO()
    for stream in (tty, plain):
        pp = ProgressPrinter(stream)
        for i in range(1, 5):
            pp("upload", i, 4)
    assert "\r  upload [" in tty.getvalue() and "4/4" in tty.getvalue()
    assert plain.getvalue() == "upload: 4 items\n"


def test_uploader_listening_on_udpin(mission_a, mission_b):
    """The other UDP direction: the vehicle sends to us (like SITL --out), we listen."""
    import socket

    from lrta_mav.mock import MockAutopilot
    from tests.helpers.uplink import MOCK_SCALE

    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    with MockAutopilot(f"udpout:127.0.0.1:{port}", mission=mission_a, time_scale=MOCK_SCALE) as mock:
        rep = upload_mission(f"udpin:127.0.0.1:{port}", as_file(mission_b), timing=FAST)
        assert rep.verified and mock.mission[1:] == mission_b[1:]


def test_vehicle_statustext_is_reported(make_mock, mission_a, mission_b):
    lines: list[str] = []
    _mock, url = make_mock(mission=mission_a, faults=Faults(ignore_items_from=4))
    with pytest.raises(MissionResultError):
        upload_mission(url, as_file(mission_b), timing=replace(FAST, retries=50, max_repeats=100),
                       log=lines.append)
    assert "vehicle says: Mission upload timeout" in lines


def test_unwritable_backup_stops_before_upload(make_mock, mission_a, mission_b, tmp_path):
    from lrta_mav.commands.upload import backup_saver

    blocker = tmp_path / "file"
    blocker.write_text("x")
    mock, url = make_mock(mission=mission_a)
    with pytest.raises(InputError, match="cannot write the backup file"):
        upload_mission(url, as_file(mission_b), timing=FAST, save_backup=backup_saver(str(blocker / "b.waypoints")))
    assert received(mock, "MISSION_COUNT") == [] and mock.mission == mission_a
