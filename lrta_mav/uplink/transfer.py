"""The mission protocol, ground-station side: upload, download and clear over a session.

These functions do one transfer each and nothing else (no backup, no read-back check; see
:mod:`lrta_mav.uplink.api` for that). Rules (MAVLink mission-protocol page, QGroundControl,
MAVSDK, ArduPilot):

* ``mission_type`` = 0 on every message; target = the autopilot's system AND component id.
* Upload: ``MISSION_COUNT`` is re-sent on each timeout until the first request arrives
  (``retries`` times, then :class:`MissionTimeoutError`). Both ``MISSION_REQUEST`` (id 40, what
  ArduPilot sends) and ``MISSION_REQUEST_INT`` are answered with ``MISSION_ITEM_INT``; a repeated
  request is answered again (up to ``max_repeats`` times per item); a request outside
  ``0..count-1`` is a :class:`MissionProtocolError`. Between items the vehicle drives the
  retries (it re-requests); we give up after ``retries`` silent timeouts. While waiting for the
  final ACK the last item is re-sent on each timeout. ``MISSION_ACK(ACCEPTED)`` before every
  item was requested is a protocol error, not success. ``MISSION_ACK(INVALID_SEQUENCE)`` before
  the end is tolerated (ArduPilot sends it on a noisy link and carries on). Any other error ACK
  ends the upload with :class:`MissionResultError`.
* Download: ``MISSION_REQUEST_LIST`` (re-sent on timeout) -> ``MISSION_COUNT``; then one
  ``MISSION_REQUEST_INT`` per item, re-sent on timeout; items with another seq are ignored (no
  duplicates); finally our ``MISSION_ACK(ACCEPTED)``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from lrta_mav.items import MissionItem
from lrta_mav.uplink.convert import MAV_MISSION_TYPE_MISSION, item_fields, item_from_msg
from lrta_mav.uplink.errors import MissionProtocolError, MissionResultError, MissionTimeoutError
from lrta_mav.uplink.link import VehicleSession
from lrta_mav.uplink.results import (
    MAV_MISSION_ACCEPTED,
    MAV_MISSION_INVALID_SEQUENCE,
    MAV_MISSION_OPERATION_CANCELLED,
    result_name,
)

#: progress(phase, done, total)
Progress = Callable[[str, int, int], None]


@dataclass
class TransferStats:
    """What one transfer took.

    Attributes
    ----------
    messages_sent : int
        Mission messages we sent (retries included).
    retries : int
        Timeouts that led to a re-send.
    repeats : int
        Requests the vehicle repeated (answered again).
    tolerated_acks : list of str
        Non-final ACKs that were tolerated (INVALID_SEQUENCE mid-transfer).
    """

    messages_sent: int = 0
    retries: int = 0
    repeats: int = 0
    tolerated_acks: list[str] = field(default_factory=list)


def _targets(s: VehicleSession) -> tuple[int, int]:
    return s.target_system, s.target_component


def _send_item(s: VehicleSession, item: MissionItem, stats: TransferStats) -> None:
    f = item_fields(item)
    ts, tc = _targets(s)
    msg = s.conn.mav.mission_item_int_encode(
        ts, tc, f["seq"], f["frame"], f["command"], f["current"], f["autocontinue"],
        f["param1"], f["param2"], f["param3"], f["param4"], f["x"], f["y"], f["z"],
        mission_type=MAV_MISSION_TYPE_MISSION)
    s.send(msg)
    stats.messages_sent += 1


def _send_ack(s: VehicleSession, code: int, stats: TransferStats) -> None:
    ts, tc = _targets(s)
    s.send(s.conn.mav.mission_ack_encode(ts, tc, code, mission_type=MAV_MISSION_TYPE_MISSION))
    stats.messages_sent += 1


def upload_items(s: VehicleSession, items: Sequence[MissionItem], *,
                 progress: Progress | None = None) -> TransferStats:
    """Upload ``items`` exactly as given (an empty list sends ``MISSION_COUNT`` 0, which clears).

    Returns
    -------
    TransferStats
        Counts of what the transfer took.

    Raises
    ------
    MissionResultError, MissionTimeoutError, MissionProtocolError
        With ``step`` naming where it failed.
    """
    t = s.timing
    n = len(items)
    stats = TransferStats()
    ts, tc = _targets(s)

    def send_count() -> None:
        s.send(s.conn.mav.mission_count_encode(ts, tc, n, mission_type=MAV_MISSION_TYPE_MISSION))
        stats.messages_sent += 1

    s.drain()  # a late ACK of an earlier transfer must not pass for this one's
    send_count()
    count_sends = 1
    requested: set[int] = set()
    times_requested: dict[int, int] = {}
    last_sent: int | None = None
    silent = 0
    invalid_seq_acks = 0
    while True:
        msg = s.recv(t.response_s)
        if msg is None:
            silent += 1
            if not requested and n > 0:
                if count_sends > t.retries:
                    raise MissionTimeoutError(
                        f"no MISSION_REQUEST after sending MISSION_COUNT({n}) {count_sends} times",
                        step="upload: MISSION_COUNT")
                s.note(f"upload: no request yet, re-sending MISSION_COUNT({n})")
                send_count()
                count_sends += 1
                stats.retries += 1
            elif n == 0:
                if count_sends > t.retries:
                    raise MissionTimeoutError(
                        f"no MISSION_ACK after sending MISSION_COUNT(0) {count_sends} times",
                        step="upload: MISSION_COUNT")
                send_count()
                count_sends += 1
                stats.retries += 1
            else:
                waiting_final = len(requested) == n
                if silent > t.retries:
                    if waiting_final:
                        raise MissionTimeoutError(
                            f"no final MISSION_ACK after all {n} items were sent "
                            f"({silent} timeouts)", step="upload: final MISSION_ACK")
                    raise MissionTimeoutError(
                        f"vehicle stopped requesting items after item {last_sent} "
                        f"({len(requested)} of {n} requested, {silent} timeouts)",
                        step=f"upload: item {len(requested)}")
                stats.retries += 1
                if waiting_final:
                    s.note("upload: no final ACK yet, re-sending the last item")
                    _send_item(s, items[n - 1], stats)
            continue
        mtype = msg.get_type()
        if mtype in ("MISSION_REQUEST", "MISSION_REQUEST_INT"):
            seq = int(msg.seq)
            if not 0 <= seq < n:
                _send_ack(s, MAV_MISSION_OPERATION_CANCELLED, stats)
                raise MissionProtocolError(
                    f"vehicle requested item {seq}, outside the {n} items of this upload "
                    f"(0..{n - 1})", step=f"upload: item {seq}")
            silent = 0
            if seq in requested:
                stats.repeats += 1
                times_requested[seq] += 1
                if times_requested[seq] > t.max_repeats:
                    _send_ack(s, MAV_MISSION_OPERATION_CANCELLED, stats)
                    raise MissionProtocolError(
                        f"vehicle requested item {seq} {times_requested[seq]} times; giving up",
                        step=f"upload: item {seq}")
            else:
                requested.add(seq)
                times_requested[seq] = 1
                invalid_seq_acks = 0  # progress: only unbroken runs of INVALID_SEQUENCE count
            _send_item(s, items[seq], stats)
            last_sent = seq
            if progress:
                progress("upload", len(requested), n)
        elif mtype == "MISSION_ACK":
            code = int(msg.type)
            if code == MAV_MISSION_ACCEPTED:
                if len(requested) < n:
                    missing = sorted(set(range(n)) - requested)
                    raise MissionProtocolError(
                        f"vehicle sent MISSION_ACK ACCEPTED before requesting every item "
                        f"({len(missing)} of {n} never requested, first {missing[0]}); "
                        "the upload is NOT complete", step="upload: final MISSION_ACK")
                return stats
            if code == MAV_MISSION_INVALID_SEQUENCE and n > 0:
                invalid_seq_acks += 1
                stats.tolerated_acks.append(f"INVALID_SEQUENCE after item {last_sent}")
                s.note(f"upload: tolerated MISSION_ACK INVALID_SEQUENCE after item {last_sent}")
                if invalid_seq_acks > t.max_repeats:
                    raise MissionResultError(code, step=f"upload: item {last_sent}",
                                             detail="repeated too often")
                continue
            step = ("upload: MISSION_COUNT" if not requested else
                    "upload: final MISSION_ACK" if len(requested) == n else
                    f"upload: item {last_sent}")
            raise MissionResultError(code, step=step)
        # MISSION_COUNT / MISSION_ITEM* from the vehicle: not part of an upload, ignore.


def _wait_count(s: VehicleSession, stats: TransferStats) -> int:
    ts, tc = _targets(s)
    tries = 0
    while True:
        s.send(s.conn.mav.mission_request_list_encode(ts, tc, mission_type=MAV_MISSION_TYPE_MISSION))
        stats.messages_sent += 1
        tries += 1
        deadline_hits = 0
        while True:
            msg = s.recv(s.timing.response_s)
            if msg is None:
                deadline_hits += 1
                break
            mtype = msg.get_type()
            if mtype == "MISSION_COUNT":
                return int(msg.count)
            if mtype == "MISSION_ACK" and int(msg.type) != MAV_MISSION_ACCEPTED:
                raise MissionResultError(int(msg.type), step="download: MISSION_REQUEST_LIST")
        if tries > s.timing.retries:
            raise MissionTimeoutError(f"no MISSION_COUNT after {tries} MISSION_REQUEST_LIST",
                                      step="download: MISSION_REQUEST_LIST")
        stats.retries += 1
        s.note("download: no MISSION_COUNT yet, re-sending MISSION_REQUEST_LIST")


def download_items(s: VehicleSession, *, progress: Progress | None = None,
                   stats: TransferStats | None = None) -> tuple[MissionItem, ...]:
    """Download the vehicle's mission (``mission_type`` 0) as stored.

    Raises
    ------
    MissionResultError, MissionTimeoutError, MissionProtocolError
        With ``step`` naming where it failed.
    """
    stats = stats if stats is not None else TransferStats()
    ts, tc = _targets(s)
    s.drain()
    n = _wait_count(s, stats)
    got: list[MissionItem] = []
    for seq in range(n):
        tries = 0
        wrong: int | None = None
        item: MissionItem | None = None
        while item is None:
            s.send(s.conn.mav.mission_request_int_encode(ts, tc, seq,
                                                          mission_type=MAV_MISSION_TYPE_MISSION))
            stats.messages_sent += 1
            tries += 1
            while True:
                msg = s.recv(s.timing.response_s)
                if msg is None:
                    break
                mtype = msg.get_type()
                if mtype in ("MISSION_ITEM_INT", "MISSION_ITEM"):
                    if int(msg.seq) == seq:
                        item = item_from_msg(msg)
                        break
                    wrong = int(msg.seq)  # stale duplicate or a wrong answer: ignore
                elif mtype == "MISSION_ACK" and int(msg.type) != MAV_MISSION_ACCEPTED:
                    raise MissionResultError(int(msg.type), step=f"download: item {seq}")
            if item is None:
                if tries > s.timing.retries:
                    if wrong is not None:
                        raise MissionProtocolError(
                            f"vehicle answered the request for item {seq} with item {wrong} "
                            f"({tries} tries)", step=f"download: item {seq}")
                    raise MissionTimeoutError(f"no item {seq} after {tries} requests",
                                              step=f"download: item {seq}")
                stats.retries += 1
        got.append(item)
        if progress:
            progress("download", seq + 1, n)
    _send_ack(s, MAV_MISSION_ACCEPTED, stats)
    return tuple(got)


def clear_items(s: VehicleSession) -> TransferStats:
    """Clear the vehicle's mission with ``MISSION_CLEAR_ALL`` (re-sent on timeout)."""
    stats = TransferStats()
    ts, tc = _targets(s)
    for attempt in range(s.timing.retries + 1):
        s.send(s.conn.mav.mission_clear_all_encode(ts, tc, mission_type=MAV_MISSION_TYPE_MISSION))
        stats.messages_sent += 1
        while True:
            msg = s.recv(s.timing.response_s)
            if msg is None:
                break
            if msg.get_type() == "MISSION_ACK":
                code = int(msg.type)
                if code == MAV_MISSION_ACCEPTED:
                    return stats
                raise MissionResultError(code, step="clear: MISSION_CLEAR_ALL")
        if attempt < s.timing.retries:
            stats.retries += 1
    raise MissionTimeoutError(f"no MISSION_ACK after {s.timing.retries + 1} MISSION_CLEAR_ALL",
                              step="clear: MISSION_CLEAR_ALL")


def describe_ack(msg: Any) -> str:
    """``MISSION_ACK`` as text (for logs)."""
    return f"MISSION_ACK {result_name(int(msg.type))}"
