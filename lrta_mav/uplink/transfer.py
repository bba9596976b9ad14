"""The mission protocol, ground-station side: upload, download, clear and cancel over a session.

These functions do one transfer each and nothing else (no backup, no read-back check; see
:mod:`lrta_mav.uplink.api` for that). Rules (MAVLink mission-protocol page, QGroundControl,
MAVSDK, ArduPilot, PX4):

* ``mission_type`` = 0 on every message; target = the vehicle's system AND component id.
* Every wait uses the session's adaptive timeout (:mod:`lrta_mav.uplink.timing`); a step gives up
  only after ``retries`` timeouts in a row AND ``patience_s`` without progress.
* Upload: the items arrive already encoded and range-checked (:func:`lrta_mav.wire.encode_items`),
  so nothing can fail half-way through for a value that does not fit. ``MISSION_COUNT`` is re-sent
  on each timeout until the first request arrives. Both ``MISSION_REQUEST`` (id 40, what ArduPilot
  sends) and ``MISSION_REQUEST_INT`` are answered with ``MISSION_ITEM_INT``; a repeated request is
  answered again (up to ``max_repeats`` times per item); a request outside ``0..count-1`` is a
  :class:`MissionProtocolError`. Between items the vehicle drives the retries; to a vehicle that
  checks the seq of every item (ArduPilot, PX4) the last item is also sent again after a timeout
  (``item_resends`` times), never to one that does not (MAVSDK's server would store it twice).
  A vehicle that stops requesting (it gave up) or cancels gets the upload again from
  ``MISSION_COUNT`` (``upload_attempts`` in all). ``MISSION_ACK(ACCEPTED)`` before every item was
  requested is a protocol error, not success. ``MISSION_ACK(INVALID_SEQUENCE)`` before the end is
  tolerated (ArduPilot sends it on a duplicated item and carries on). Nothing is sent after the last
  item: if its final ACK is lost, :class:`FinalAckMissing` says so and the read-back decides.
* Download: ``MISSION_REQUEST_LIST`` (re-sent on timeout) -> ``MISSION_COUNT``; then one
  ``MISSION_REQUEST_INT`` per item, re-sent on timeout; items with another seq are ignored (no
  duplicates); finally our ``MISSION_ACK(ACCEPTED)``.
* Cancel: ``MISSION_ACK(OPERATION_CANCELLED)`` to the vehicle, then wait until it is quiet.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from lrta_mav.items import MissionItem
from lrta_mav.uplink.errors import (
    MissionError,
    MissionProtocolError,
    MissionResultError,
    MissionTimeoutError,
)
from lrta_mav.uplink.link import VehicleSession
from lrta_mav.uplink.results import (
    MAV_MISSION_ACCEPTED,
    MAV_MISSION_DENIED,
    MAV_MISSION_INVALID_SEQUENCE,
    MAV_MISSION_OPERATION_CANCELLED,
    result_name,
)
from lrta_mav.wire import MISSION_TYPE, WireItem, decode_item

#: progress(phase, done, total)
Progress = Callable[[str, int, int], None]


@dataclass
class TransferStats:
    """What one transfer took, and how far it got.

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
    attempts : int
        Upload attempts started (1 unless the vehicle gave up and the upload was restarted).
    items_requested : int
        Distinct items the vehicle requested in the last attempt.
    items_sent : int
        Items sent at least once in the last attempt (the vehicle may hold up to this many new items).
    final_ack : bool
        The vehicle's final ``MISSION_ACK(ACCEPTED)`` arrived.
    """

    messages_sent: int = 0
    retries: int = 0
    repeats: int = 0
    tolerated_acks: list[str] = field(default_factory=list)
    attempts: int = 0
    items_requested: int = 0
    items_sent: int = 0
    final_ack: bool = False


class FinalAckMissing(MissionTimeoutError):
    """Every item was requested and sent but the final ``MISSION_ACK`` never came (it may be lost)."""


class _VehicleGaveUp(Exception):
    """Internal: the vehicle stopped this upload attempt (silence or OPERATION_CANCELLED)."""

    def __init__(self, error: MissionError) -> None:
        self.error = error


def _targets(s: VehicleSession) -> tuple[int, int]:
    return s.target_system, s.target_component


def send_item(s: VehicleSession, w: WireItem, stats: TransferStats) -> None:
    """Send one ``MISSION_ITEM_INT``."""
    ts, tc = _targets(s)
    f = w.fields()
    s.send(s.conn.mav.mission_item_int_encode(
        ts, tc, f["seq"], f["frame"], f["command"], f["current"], f["autocontinue"], f["param1"], f["param2"],
        f["param3"], f["param4"], f["x"], f["y"], f["z"], mission_type=MISSION_TYPE))
    stats.messages_sent += 1


def send_ack(s: VehicleSession, code: int, stats: TransferStats | None = None) -> None:
    """Send a ``MISSION_ACK`` with ``code`` to the vehicle."""
    ts, tc = _targets(s)
    s.send(s.conn.mav.mission_ack_encode(ts, tc, code, mission_type=MISSION_TYPE))
    if stats is not None:
        stats.messages_sent += 1


def _give_up(s: VehicleSession, silent: int, since_progress_s: float) -> bool:
    return silent > s.timing.retries and since_progress_s >= s.timing.patience_s


def _final_ack_wait_s(s: VehicleSession) -> float:
    """How long to wait for the final ACK after the last item [s]: if the item was lost, the vehicle
    asks for it again after its own re-request interval (ArduPilot 1 s, MAVSDK 0.5 s), so wait for two
    of them (observed; ``patience_s`` before one was seen), never longer than ``patience_s``."""
    floor = s.timing.final_ack_timeouts * s.rtt.timeout_s
    if s.vehicle_rerequest_s is None:
        return max(floor, s.timing.patience_s)
    return max(floor, min(s.timing.patience_s, 2.5 * s.vehicle_rerequest_s))


def _vehicle_gave_up(s: VehicleSession, silent: int, since_heard_s: float) -> bool:
    """The vehicle stopped an upload: ``retries`` timeouts in a row and a silence of ``patience_s``, or of
    4 of its own re-request intervals once one was observed (MAVSDK 0.5 s, ArduPilot 1 s), if shorter."""
    if silent <= s.timing.retries:
        return False
    limit = s.timing.patience_s
    if s.vehicle_rerequest_s is not None:
        limit = min(limit, max(4.0 * s.vehicle_rerequest_s, 4.0 * s.rtt.timeout_s))
    return since_heard_s >= limit


def upload_items(s: VehicleSession, items: Sequence[WireItem], *, progress: Progress | None = None,
                 stats: TransferStats | None = None) -> TransferStats:
    """Upload ``items`` exactly as given (an empty list sends ``MISSION_COUNT`` 0, which clears).

    Returns
    -------
    TransferStats
        Counts of what the transfer took (``final_ack`` True).

    Raises
    ------
    MissionResultError, MissionTimeoutError, MissionProtocolError, FinalAckMissing
        With ``step`` naming where it failed; ``stats`` (when given) says how far it got.
    """
    stats = stats if stats is not None else TransferStats()
    attempts = max(1, s.timing.upload_attempts)
    previous = s.unfinished_upload
    s.unfinished_upload = len(items)
    while True:
        stats.attempts += 1
        try:
            _upload_once(s, items, progress, stats, previous)
            s.unfinished_upload = None
            return stats
        except FinalAckMissing:
            s.unfinished_upload = None  # every item was requested: the vehicle asks for none of them again
            raise
        except _VehicleGaveUp as gave_up:
            if stats.attempts >= attempts:
                raise gave_up.error from None
            s.note(f"upload: attempt {stats.attempts} of {attempts} stopped ({gave_up.error.message}); "
                   f"the vehicle may hold items 0..{stats.items_sent - 1} of the new mission; starting again "
                   "from MISSION_COUNT")


def _upload_once(s: VehicleSession, items: Sequence[WireItem], progress: Progress | None,
                 stats: TransferStats, previous: int | None = None) -> None:
    t = s.timing
    n = len(items)
    ts, tc = _targets(s)
    resend_ok = s.profile.checks_item_seq

    def send_count() -> float:
        s.send(s.conn.mav.mission_count_encode(ts, tc, n, mission_type=MISSION_TYPE))
        stats.messages_sent += 1
        return s.clock()

    s.drain()  # a late ACK of an earlier transfer must not pass for this one's
    sent_at: float | None = send_count()  # None after a re-send (Karn: no RTT sample then)
    count_sends = 1
    requested: set[int] = set()
    times_requested: dict[int, int] = {}
    requested_at: dict[int, float] = {}
    last_heard = s.clock()
    last_sent: int | None = None
    resends = 0
    silent = 0
    last_progress = s.clock()
    invalid_seq_acks = 0
    stale = 0
    stats.items_requested = stats.items_sent = 0
    deadline = s.clock() + s.rtt.timeout_s
    while True:
        msg = _recv_until(s, deadline)
        now = s.clock()
        if msg is None:
            deadline = now + s.rtt.timeout_s
            silent += 1
            if not requested:
                if _give_up(s, silent, now - last_progress):
                    what = "MISSION_ACK" if n == 0 else "MISSION_REQUEST"
                    raise MissionTimeoutError(f"no {what} after sending MISSION_COUNT({n}) {count_sends} times",
                                              step="upload: MISSION_COUNT")
                s.note(f"upload: no answer yet, re-sending MISSION_COUNT({n})")
                sent_at = None
                send_count()
                count_sends += 1
                stats.retries += 1
            elif len(requested) == n and last_sent == n - 1:
                if silent >= t.final_ack_timeouts and now - last_heard >= _final_ack_wait_s(s):
                    raise FinalAckMissing(f"no final MISSION_ACK after all {n} items were sent "
                                          f"({now - last_heard:.1f} s without an answer)",
                                          step="upload: final MISSION_ACK")
            else:
                if _vehicle_gave_up(s, silent, now - last_heard):
                    raise _VehicleGaveUp(MissionTimeoutError(
                        f"the vehicle stopped requesting items after item {last_sent} ({len(requested)} of {n} "
                        f"requested, {silent} timeouts)", step=f"upload: item {len(requested)}"))
                if resend_ok and last_sent is not None and resends < t.item_resends:
                    resends += 1
                    sent_at = None
                    send_item(s, items[last_sent], stats)
                    stats.retries += 1
            continue
        mtype = msg.get_type()
        if mtype in ("MISSION_REQUEST", "MISSION_REQUEST_INT"):
            seq = int(msg.seq)
            if not requested and previous is not None and n <= seq < previous:
                # before the vehicle's first request of this upload, a request for an item of our
                # unfinished previous upload (``previous`` items): ArduPilot ignores a cancel and asks
                # on until our MISSION_COUNT reaches it, and one already on its way arrives after the
                # count. Not answered.
                stale += 1
                if stale == 1:
                    s.note(f"upload: ignored a request for item {seq} from the vehicle's previous transfer")
                continue
            if not 0 <= seq < n:
                send_ack(s, MAV_MISSION_OPERATION_CANCELLED, stats)
                raise MissionProtocolError(
                    f"vehicle requested item {seq}, outside the {n} items of this upload (0..{n - 1})",
                    step=f"upload: item {seq}")
            silent = 0
            last_heard = now
            if seq in requested:
                stats.repeats += 1
                times_requested[seq] += 1
                if seq == last_sent and seq in requested_at:
                    s.observe_rerequest(now - requested_at[seq])
                if times_requested[seq] > t.max_repeats:
                    send_ack(s, MAV_MISSION_OPERATION_CANCELLED, stats)
                    raise MissionProtocolError(f"vehicle requested item {seq} {times_requested[seq]} times; giving up",
                                               step=f"upload: item {seq}")
            else:
                if sent_at is not None:
                    s.rtt.sample(now - sent_at)
                requested.add(seq)
                times_requested[seq] = 1
                last_progress = now
                invalid_seq_acks = 0  # progress: only unbroken runs of INVALID_SEQUENCE count
                resends = 0
            send_item(s, items[seq], stats)
            sent_at = s.clock()
            requested_at[seq] = now
            deadline = sent_at + s.rtt.timeout_s
            last_sent = seq
            stats.items_requested = len(requested)
            stats.items_sent = max(stats.items_sent, seq + 1)
            if progress:
                progress("upload", len(requested), n)
        elif mtype == "MISSION_ACK":
            code = int(msg.type)
            if code == MAV_MISSION_ACCEPTED:
                if len(requested) < n:
                    missing = sorted(set(range(n)) - requested)
                    raise MissionProtocolError(
                        f"vehicle sent MISSION_ACK ACCEPTED before requesting every item ({len(missing)} of {n} "
                        f"never requested, first {missing[0]}); the upload is NOT complete",
                        step="upload: final MISSION_ACK")
                if sent_at is not None:
                    s.rtt.sample(now - sent_at)
                stats.final_ack = True
                return
            if code == MAV_MISSION_INVALID_SEQUENCE and n > 0:
                invalid_seq_acks += 1
                stats.tolerated_acks.append(f"INVALID_SEQUENCE after item {last_sent}")
                s.note(f"upload: tolerated MISSION_ACK INVALID_SEQUENCE after item {last_sent}")
                if invalid_seq_acks > t.max_repeats:
                    raise MissionResultError(code, step=f"upload: item {last_sent}", detail="repeated too often")
                continue
            step = ("upload: MISSION_COUNT" if not requested else
                    "upload: final MISSION_ACK" if len(requested) == n else f"upload: item {last_sent}")
            err = MissionResultError(code, step=step)
            if code == MAV_MISSION_OPERATION_CANCELLED and requested:
                raise _VehicleGaveUp(err)
            raise err
        # MISSION_COUNT / MISSION_ITEM* from the vehicle: the tail of an earlier download, ignore.


def _recv_until(s: VehicleSession, deadline: float) -> Any | None:
    """The next mission message before ``deadline`` (a monotonic time), or None once it passed."""
    left = deadline - s.clock()
    return s.recv(left) if left > 0 else None


def _wait_count(s: VehicleSession, stats: TransferStats, phase: str) -> int:
    ts, tc = _targets(s)
    tries = 0
    silent = 0
    denied = 0
    busy_s = s.timing.settle_max_s
    start = s.clock()
    while True:
        s.send(s.conn.mav.mission_request_list_encode(ts, tc, mission_type=MISSION_TYPE))
        sent_at = s.clock()
        stats.messages_sent += 1
        tries += 1
        deadline = sent_at + s.rtt.timeout_s
        was_denied = False
        while True:
            msg = _recv_until(s, deadline)
            if msg is None:
                silent += 1
                break
            mtype = msg.get_type()
            if mtype == "MISSION_COUNT":
                if tries == 1:
                    s.rtt.sample(s.clock() - sent_at)
                return int(msg.count)
            if mtype == "MISSION_ACK" and int(msg.type) == MAV_MISSION_DENIED and s.clock() - start < busy_s:
                # ArduPilot denies a download while an upload is open (ours, if its last item was lost:
                # it gives that up after its upload timeout, 8 s); wait and ask again
                if not denied:
                    s.note(f"{phase}: the vehicle is busy with an upload (MAV_MISSION_DENIED); asking again")
                denied += 1
                s.pause(min(0.5, max(0.0, busy_s - (s.clock() - start))))
                was_denied = True
                break
            if mtype == "MISSION_ACK" and int(msg.type) != MAV_MISSION_ACCEPTED:
                raise MissionResultError(int(msg.type), step=f"{phase}: MISSION_REQUEST_LIST",
                                         detail=f"still after {s.clock() - start:.0f} s" if denied else "")
        if was_denied:
            continue
        if _give_up(s, silent, s.clock() - start):
            raise MissionTimeoutError(f"no MISSION_COUNT after {tries} MISSION_REQUEST_LIST",
                                      step=f"{phase}: MISSION_REQUEST_LIST")
        stats.retries += 1
        s.note(f"{phase}: no MISSION_COUNT yet, re-sending MISSION_REQUEST_LIST")


def download_wire(s: VehicleSession, *, progress: Progress | None = None,
                  stats: TransferStats | None = None, phase: str = "download") -> tuple[WireItem, ...]:
    """Download the vehicle's mission (``mission_type`` 0) as the wire carried it.

    Each request is re-sent when its (adaptive) timeout passes, or at once when the vehicle repeats
    its ``MISSION_COUNT`` (it did not get the request). A vehicle that stops answering (MAVSDK's
    server gives up after 5 x 0.5 s), or keeps answering with another item than the one asked for,
    gets a new ``MISSION_REQUEST_LIST``: the download starts again, ``upload_attempts`` times in all.

    Raises
    ------
    MissionResultError, MissionTimeoutError, MissionProtocolError
        With ``step`` naming where it failed.
    """
    stats = stats if stats is not None else TransferStats()
    attempts = max(1, s.timing.upload_attempts)
    for attempt in range(1, attempts + 1):
        try:
            return _download_once(s, progress, stats, phase)
        except _VehicleGaveUp as gave_up:
            if attempt >= attempts:
                raise gave_up.error from None
            s.note(f"{phase}: attempt {attempt} of {attempts} stopped ({gave_up.error.message}); starting again "
                   "from MISSION_REQUEST_LIST")
    raise AssertionError("unreachable")  # pragma: no cover


def _download_once(s: VehicleSession, progress: Progress | None, stats: TransferStats,
                   phase: str) -> tuple[WireItem, ...]:
    ts, tc = _targets(s)
    s.drain()
    n = _wait_count(s, stats, phase)
    got: list[WireItem] = []
    for seq in range(n):
        tries = 0
        silent = 0
        wrong: int | None = None
        item: WireItem | None = None
        started = s.clock()
        while item is None:
            s.send(s.conn.mav.mission_request_int_encode(ts, tc, seq, mission_type=MISSION_TYPE))
            sent_at = s.clock()
            stats.messages_sent += 1
            tries += 1
            deadline = sent_at + s.rtt.timeout_s
            while True:
                msg = _recv_until(s, deadline)
                if msg is None:
                    silent += 1
                    break
                mtype = msg.get_type()
                if mtype in ("MISSION_ITEM_INT", "MISSION_ITEM"):
                    if int(msg.seq) == seq:
                        if tries == 1:
                            s.rtt.sample(s.clock() - sent_at)
                        item = decode_item(msg)
                        break
                    wrong = int(msg.seq)  # stale duplicate or a wrong answer: ignore
                elif mtype == "MISSION_COUNT" and int(msg.count) == n and seq == 0:
                    break  # the vehicle repeats its count: it never got our request; ask again now
                elif mtype == "MISSION_ACK" and int(msg.type) != MAV_MISSION_ACCEPTED:
                    raise MissionResultError(int(msg.type), step=f"{phase}: item {seq}")
            if item is None:
                if _give_up(s, silent, s.clock() - started):
                    if wrong is not None:  # a server stuck on another item (MAVSDK's, once at 20 % loss):
                        # a new MISSION_REQUEST_LIST starts its transfer afresh
                        raise _VehicleGaveUp(MissionProtocolError(
                            f"vehicle answered the request for item {seq} with item {wrong} ({tries} tries)",
                            step=f"{phase}: item {seq}"))
                    raise _VehicleGaveUp(MissionTimeoutError(f"no item {seq} after {tries} requests",
                                                             step=f"{phase}: item {seq}"))
                stats.retries += 1
        got.append(item)
        if progress:
            progress(phase, seq + 1, n)
    send_ack(s, MAV_MISSION_ACCEPTED, stats)
    return tuple(got)


def download_items(s: VehicleSession, *, progress: Progress | None = None,
                   stats: TransferStats | None = None) -> tuple[MissionItem, ...]:
    """Download the vehicle's mission as :class:`MissionItem` rows (ArduPilot's item 0 is its home)."""
    return tuple(w.item() for w in download_wire(s, progress=progress, stats=stats))


def clear_items(s: VehicleSession) -> TransferStats:
    """Clear the vehicle's mission with ``MISSION_CLEAR_ALL`` (re-sent on timeout)."""
    stats = TransferStats()
    ts, tc = _targets(s)
    silent = 0
    start = s.clock()
    while True:
        s.send(s.conn.mav.mission_clear_all_encode(ts, tc, mission_type=MISSION_TYPE))
        stats.messages_sent += 1
        deadline = s.clock() + s.rtt.timeout_s
        while True:
            msg = _recv_until(s, deadline)
            if msg is None:
                silent += 1
                break
            if msg.get_type() == "MISSION_ACK":
                code = int(msg.type)
                if code == MAV_MISSION_ACCEPTED:
                    return stats
                raise MissionResultError(code, step="clear: MISSION_CLEAR_ALL")
        if _give_up(s, silent, s.clock() - start):
            raise MissionTimeoutError(f"no MISSION_ACK after {stats.messages_sent} MISSION_CLEAR_ALL",
                                      step="clear: MISSION_CLEAR_ALL")
        stats.retries += 1


def cancel_transfer(s: VehicleSession, what: str) -> str:
    """Cancel an open transfer: ``MISSION_ACK(OPERATION_CANCELLED)``, then wait for the vehicle to settle.

    The vehicle counts as settled when it has sent no mission message for ``settle_quiet_s`` (a
    vehicle that restarts an upload on a new ``MISSION_COUNT``, ArduPilot, needs only a short quiet
    spell), or when it acknowledges the cancel, at most ``settle_max_s``. Interruptions are not
    checked while settling.

    Returns
    -------
    str
        One line saying what was done and seen (for the history).
    """
    t = s.timing
    quiet_needed = (2.0 * s.rtt.timeout_s) if s.profile.restarts_on_count else t.settle_quiet_s
    send_ack(s, MAV_MISSION_OPERATION_CANCELLED)
    start = s.clock()
    last_heard = start
    heard = 0
    acked = False
    resent = False
    while True:
        now = s.clock()
        if now - last_heard >= quiet_needed or now - start >= t.settle_max_s:
            break
        msg = s.recv(min(quiet_needed, 0.2), check_cancel=False)
        if msg is None:
            if not resent and s.clock() - start >= s.rtt.timeout_s:
                send_ack(s, MAV_MISSION_OPERATION_CANCELLED)  # the first may be lost
                resent = True
            continue
        heard += 1
        last_heard = s.clock()
        if msg.get_type() == "MISSION_ACK":
            acked = True
    waited = s.clock() - start
    return (f"{what} cancelled (MISSION_ACK OPERATION_CANCELLED sent); the vehicle "
            + ("answered and " if acked else "")
            + (f"sent {heard} more mission messages, then was quiet" if heard else "was quiet")
            + f" ({waited:.1f} s)")


def describe_ack(msg: Any) -> str:
    """``MISSION_ACK`` as text (for logs)."""
    return f"MISSION_ACK {result_name(int(msg.type))}"
