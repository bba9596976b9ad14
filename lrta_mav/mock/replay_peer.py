"""Play the vehicle side of a recorded session against a ground station, and check it.

A recording (``sitl_fixtures/protocol/*.tlog``: 8-byte big-endian microseconds + one raw
MAVLink 2 frame, both directions; our GCS was system 255) is split into vehicle events, which
the peer sends byte for byte (recorded sequence numbers and CRCs, telemetry included), and
ground-station mission messages, which the peer waits for and compares field by field with
what the ground station under test sends (item contents, targets, ``mission_type``, order).

Timing is tolerant: vehicle events keep their recorded order; the gap before each is the
recorded gap divided by ``speed`` and capped at ``max_gap_s``; a ground-station message may come
at any time within ``expect_timeout_s``. Exact repeats of an already matched message (retries)
are accepted.

Two rules adapt a recording to a ground station that behaves correctly:

* where the recorded ground station answered a request for item k with another item on purpose
  (``err_wrong_seq``), the correct item k is expected instead (its contents are taken from the
  recording's later answer for k);
* ``deaf_after=n`` models the recorded link going quiet (``err_abandon``): after the first n
  ground-station mission messages, anything until the next recorded ground-station message is
  discarded as if lost.
"""

from __future__ import annotations

import struct
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lrta_mav.items import MissionItem
from lrta_mav.mock.transport import Transport, open_transport

GCS_SYSTEM = 255
MISSION_TYPES = frozenset({"MISSION_COUNT", "MISSION_ITEM_INT", "MISSION_ITEM", "MISSION_REQUEST",
                           "MISSION_REQUEST_INT", "MISSION_REQUEST_LIST", "MISSION_ACK",
                           "MISSION_CLEAR_ALL"})


@dataclass
class Event:
    """One recorded message.

    Attributes
    ----------
    t : float
        Seconds since the start of the recording.
    from_gcs : bool
        Sent by the recording's ground station (system 255).
    msg : pymavlink message
        The decoded message.
    raw : bytes
        The frame as recorded.
    expect : dict, optional
        For ground-station events: the fields to expect (differs from ``msg`` only where a rule
        of the module docstring applies).
    note : str
        Why ``expect`` differs, if it does.
    """

    t: float
    from_gcs: bool
    msg: Any
    raw: bytes
    expect: dict[str, Any] | None = None
    note: str = ""


def _fields(msg: Any) -> dict[str, Any]:
    d = dict(msg.to_dict())
    d.pop("mavpackettype", None)
    return d


@dataclass
class Recording:
    """A parsed protocol recording."""

    path: str
    events: list[Event]

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        """Read a ``.tlog`` and apply the wrong-seq rule of the module docstring."""
        from pymavlink.dialects.v20 import ardupilotmega as m

        data = Path(path).read_bytes()
        parser = m.MAVLink(None)
        parser.robust_parsing = True
        events: list[Event] = []
        t0: float | None = None
        pos = 0
        while pos + 8 <= len(data):
            (us,) = struct.unpack(">Q", data[pos:pos + 8])
            pos += 8
            start = pos
            msgs: list[Any] = []
            while pos < len(data) and not msgs:
                msgs = parser.parse_buffer(data[pos:pos + 1]) or []
                pos += 1
            if not msgs or msgs[0].get_type() == "BAD_DATA":
                continue
            msg = msgs[0]
            t = us / 1e6
            t0 = t if t0 is None else t0
            ev = Event(t=t - t0, from_gcs=msg.get_srcSystem() == GCS_SYSTEM, msg=msg,
                       raw=bytes(data[start:pos]))
            if ev.from_gcs:
                ev.expect = _fields(msg)
            events.append(ev)
        rec = cls(str(path), events)
        rec._fix_wrong_answers()
        return rec

    def _fix_wrong_answers(self) -> None:
        last_req: int | None = None
        for i, ev in enumerate(self.events):
            name = ev.msg.get_type()
            if not ev.from_gcs and name in ("MISSION_REQUEST", "MISSION_REQUEST_INT"):
                last_req = int(ev.msg.seq)
            elif ev.from_gcs and name == "MISSION_ITEM_INT" and last_req is not None:
                if int(ev.msg.seq) != last_req:
                    later = next((e for e in self.events[i + 1:] if e.from_gcs
                                  and e.msg.get_type() == "MISSION_ITEM_INT"
                                  and int(e.msg.seq) == last_req), None)
                    if later is not None:
                        ev.expect = _fields(later.msg)
                        ev.note = (f"recorded GCS answered the request for item {last_req} with "
                                   f"item {ev.msg.seq} on purpose; the correct item is expected")

    def gcs_items(self) -> tuple[MissionItem, ...]:
        """The items the recording's ground station uploaded (last answer per seq, in seq order)."""
        by_seq: dict[int, Any] = {}
        for ev in self.events:
            if ev.from_gcs and ev.msg.get_type() == "MISSION_ITEM_INT":
                by_seq[int(ev.msg.seq)] = ev.msg
        from lrta_mav.wire import item_from_msg

        return tuple(item_from_msg(by_seq[s]) for s in sorted(by_seq))

    def vehicle_items(self) -> tuple[MissionItem, ...]:
        """The items the vehicle sent in a download (last answer per seq)."""
        by_seq: dict[int, Any] = {}
        for ev in self.events:
            if not ev.from_gcs and ev.msg.get_type() == "MISSION_ITEM_INT":
                by_seq[int(ev.msg.seq)] = ev.msg
        from lrta_mav.wire import item_from_msg

        return tuple(item_from_msg(by_seq[s]) for s in sorted(by_seq))

    def heartbeat(self) -> bytes | None:
        """Raw bytes of the vehicle's first recorded HEARTBEAT."""
        return next((e.raw for e in self.events
                     if not e.from_gcs and e.msg.get_type() == "HEARTBEAT"), None)


@dataclass
class Segment:
    """One recording to play, with its ``deaf_after`` (see the module docstring)."""

    recording: Recording
    deaf_after: int | None = None


@dataclass
class ReplayResult:
    """What the replay saw.

    Attributes
    ----------
    matched : int
        Ground-station messages that matched the recording.
    mismatches : list of str
        Every difference (empty = the ground station did what the recording expects).
    finished : bool
        Every segment was played to its end.
    notes : list of str
        Rules that were applied.
    """

    matched: int = 0
    mismatches: list[str] = field(default_factory=list)
    finished: bool = False
    notes: list[str] = field(default_factory=list)


def _describe(name: str, f: dict[str, Any]) -> str:
    keys = [k for k in ("seq", "count", "type", "command", "frame", "x", "y", "z") if k in f]
    return name + "(" + ", ".join(f"{k}={f[k]}" for k in keys) + ")"


class ReplayPeer:
    """Vehicle side of one or more recordings on a transport, run in a thread.

    Parameters
    ----------
    segments : sequence of Segment or Recording
        Played one after the other (e.g. backup download, upload, read-back).
    listen : str
        Transport URL (see :mod:`lrta_mav.mock.transport`), e.g. ``udpin:127.0.0.1:0``.
    speed : float
        Recorded gaps are divided by this.
    max_gap_s : float
        Cap on any gap [s].
    expect_timeout_s : float
        How long to wait for each expected ground-station message [s].
    heartbeat_s : float
        Period of the recorded vehicle HEARTBEAT the peer repeats [s].
    """

    def __init__(self, segments: Sequence[Segment | Recording], listen: str = "udpin:127.0.0.1:0",
                 *, speed: float = 20.0, max_gap_s: float = 0.25, expect_timeout_s: float = 3.0,
                 heartbeat_s: float = 0.2) -> None:
        from pymavlink.dialects.v20 import ardupilotmega as m

        self.segments = [s if isinstance(s, Segment) else Segment(s) for s in segments]
        self.transport: Transport = open_transport(listen)
        self.address = self.transport.address
        self.speed = speed
        self.max_gap_s = max_gap_s
        self.expect_timeout_s = expect_timeout_s
        self.heartbeat_s = heartbeat_s
        self._parser = m.MAVLink(None)
        self._parser.robust_parsing = True
        self._inbox: list[Any] = []
        self._hb = next((hb for s in self.segments if (hb := s.recording.heartbeat())), None)
        self._next_hb = 0.0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.result = ReplayResult()

    # -- thread --------------------------------------------------------------------------------
    def start(self) -> ReplayPeer:
        """Play in a daemon thread."""
        self._thread = threading.Thread(target=self.play, name="replay-peer", daemon=True)
        self._thread.start()
        return self

    def wait(self, timeout: float = 10.0) -> ReplayResult:
        """Wait for the replay to end; returns :attr:`result`."""
        if self._thread is not None:
            self._thread.join(timeout)
        return self.result

    def stop(self) -> None:
        """Stop and close the transport."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(5.0)
        self.transport.close()

    def __enter__(self) -> ReplayPeer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- I/O -----------------------------------------------------------------------------------
    def _poll(self, timeout: float) -> None:
        now = time.monotonic()
        if self._hb and now >= self._next_hb:
            self._next_hb = now + self.heartbeat_s
            self.transport.write(self._hb)
        data = self.transport.read(max(0.0, min(timeout, self._next_hb - now)))
        for msg in self._parser.parse_buffer(data) or []:
            if msg.get_type() in MISSION_TYPES:
                self._inbox.append(msg)

    def _sleep(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while not self._stop.is_set():
            left = end - time.monotonic()
            if left <= 0:
                return
            self._poll(left)

    def _expect(self, ev: Event, seen: list[tuple[str, dict[str, Any]]], deaf: bool) -> bool:
        assert ev.expect is not None
        name = ev.msg.get_type()
        want = ev.expect
        deadline = time.monotonic() + self.expect_timeout_s
        while not self._stop.is_set():
            while self._inbox:
                m = self._inbox.pop(0)
                got = (m.get_type(), _fields(m))
                if got == (name, want):
                    seen.append(got)
                    self.result.matched += 1
                    if ev.note:
                        self.result.notes.append(ev.note)
                    return True
                if got in seen or deaf:
                    continue  # a retry of something already matched, or lost on a dead link
                self.result.mismatches.append(
                    f"t={ev.t:.3f}: expected {_describe(name, want)}, got {_describe(*got)}"
                    + ("" if got[0] != name else
                       " [" + ", ".join(f"{k}: {want.get(k)!r} != {v!r}" for k, v in got[1].items()
                                        if want.get(k) != v) + "]"))
            left = deadline - time.monotonic()
            if left <= 0:
                self.result.mismatches.append(
                    f"t={ev.t:.3f}: ground station never sent {_describe(name, want)}")
                return False
            self._poll(min(left, 0.02))
        return False

    def play(self) -> None:
        """Play every segment (blocking)."""
        # announce ourselves until the ground station speaks, like a vehicle does
        while not self._stop.is_set() and not self._hb_heard():
            self._poll(0.02)
        for seg in self.segments:
            prev_t = 0.0
            gcs_seen = 0
            seen: list[tuple[str, dict[str, Any]]] = []
            for ev in seg.recording.events:
                if self._stop.is_set():
                    return
                if ev.from_gcs:
                    if ev.msg.get_type() not in MISSION_TYPES:
                        continue
                    deaf = seg.deaf_after is not None and gcs_seen >= seg.deaf_after
                    if not self._expect(ev, seen, deaf):
                        return
                    gcs_seen += 1
                else:
                    self._sleep(min(max(ev.t - prev_t, 0.0) / self.speed, self.max_gap_s))
                    self.transport.write(ev.raw)
                prev_t = ev.t
        self.result.finished = True

    def _hb_heard(self) -> bool:
        # the transport learns the peer's address from its first datagram
        return getattr(self.transport, "peer", True) is not None
