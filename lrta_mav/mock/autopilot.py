"""A vehicle-side MAVLink mission protocol implementation, for tests and demos.

:class:`MockAutopilot` listens on a real UDP or TCP socket, a serial device or a file descriptor
(see :mod:`lrta_mav.mock.transport`), sends HEARTBEAT, and implements mission upload, download
and clear with the behaviour of ArduPilot or PX4 (:data:`ARDUPILOT`, :data:`PX4`), plus the
faults of :mod:`lrta_mav.mock.faults`.

ArduPilot personality (as recorded from ArduPlane 4.6, ``sitl_fixtures/protocol/``): requests
items with ``MISSION_REQUEST`` (id 40); keeps home at seq 0 and returns the real home there on
read-back with ``current`` cleared; returns RTL with frame 0; acks a wrong seq with
``INVALID_SEQUENCE`` and carries on; re-requests every 1 s and aborts an upload 8 s after the
last item with ``OPERATION_CANCELLED``; writes items in place as they arrive (so a failed upload
leaves a mixed mission); rejects unknown frames (``UNSUPPORTED_FRAME``) and commands
(``UNSUPPORTED``). PX4 personality: ``MISSION_REQUEST_INT``, no home item, drops messages whose
``target_component`` is not its own, 190 or 0, re-requests every 0.25 s, gives up silently
after 5 s, and commits a mission only when complete.

Extension point (for a flight model, e.g. ``lrta_mav/mock/flight.py``)
--------------------------------------------------------------------
* :attr:`MockAutopilot.mission` -- the stored mission, a tuple of :class:`MissionItem` (a
  snapshot taken under the lock; ArduPilot's item 0 is home). :attr:`home` and
  :meth:`set_mission` are there too.
* :meth:`MockAutopilot.send` -- thread-safe: queue any pymavlink message (build it with
  ``mock.mav.<name>_encode(...)``) to the ground station; it goes through the downlink faults.
* :meth:`MockAutopilot.add_tick` -- ``callback(mock, now)`` called from the mock's thread every
  ``period_s`` seconds (``now`` = the mock's monotonic clock [s]); stream telemetry from there.
* :meth:`MockAutopilot.add_handler` -- ``callback(mock, msg)`` for every received message that
  the mission protocol does not consume (COMMAND_LONG, SET_MODE, ...).
* :attr:`MockAutopilot.heartbeat_fields` -- dict of the HEARTBEAT fields (``base_mode``,
  ``custom_mode``, ``system_status``) a flight model may change.
* A callback that raises does not stop the mock: the exception is printed and kept in
  :attr:`MockAutopilot.errors` (tests should assert it is empty).

Use from tests::

    with MockAutopilot("udpin:127.0.0.1:0") as mock:       # started in a thread
        url = f"udpout:127.0.0.1:{mock.address[1]}"
        ...
"""

from __future__ import annotations

import heapq
import itertools
import random
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

from lrta_mav.items import MAV_CMD_NAV_RETURN_TO_LAUNCH, MissionItem
from lrta_mav.mock.faults import Faults, LinkFaults
from lrta_mav.mock.transport import Transport, open_transport

MAV_TYPE_FIXED_WING = 1
MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_AUTOPILOT_PX4 = 12
MAV_COMP_ID_MISSIONPLANNER = 190
MAV_STATE_STANDBY = 3

ACCEPTED, ERROR, UNSUPPORTED_FRAME, UNSUPPORTED, NO_SPACE = 0, 1, 2, 3, 4
INVALID_SEQUENCE, OPERATION_CANCELLED = 13, 15

#: Frames ArduPilot accepts for mission items.
ARDUPILOT_FRAMES = frozenset({0, 2, 3, 5, 6, 10, 11})


@dataclass(frozen=True)
class Personality:
    """How the mock behaves; see the module docstring.

    Attributes
    ----------
    name : str
        ``"ardupilot"`` or ``"px4"``.
    autopilot : int
        ``HEARTBEAT.autopilot`` (3 ArduPilot, 12 PX4).
    request_msg : str
        ``"MISSION_REQUEST"`` or ``"MISSION_REQUEST_INT"``.
    home_at_zero : bool
        Item 0 is home; read back as the real home with ``current`` 0.
    rtl_frame_zero : bool
        RTL items are read back with frame 0.
    strict_component : bool
        Drop messages whose ``target_component`` is not ours, 190 or 0.
    write_in_place : bool
        Store items as they arrive (True) or only when the upload completes (False).
    ack_invalid_sequence : bool
        Answer an item with the wrong seq with ``MISSION_ACK(INVALID_SEQUENCE)`` (else ignore it).
    cancel_ack_on_timeout : bool
        Send ``MISSION_ACK(OPERATION_CANCELLED)`` when the upload times out.
    rerequest_s : float
        Re-request an item after this long without it [s].
    upload_timeout_s : float
        Abort an upload this long after the last item [s].
    heartbeat_s : float
        HEARTBEAT period [s].
    """

    name: str
    autopilot: int
    request_msg: str
    home_at_zero: bool
    rtl_frame_zero: bool
    strict_component: bool
    write_in_place: bool
    ack_invalid_sequence: bool
    cancel_ack_on_timeout: bool
    rerequest_s: float
    upload_timeout_s: float
    heartbeat_s: float = 1.0

    def scaled(self, factor: float) -> Personality:
        """The same behaviour with every time multiplied by ``factor`` (for fast tests)."""
        return replace(self, rerequest_s=self.rerequest_s * factor,
                       upload_timeout_s=self.upload_timeout_s * factor,
                       heartbeat_s=self.heartbeat_s * factor)


ARDUPILOT = Personality("ardupilot", MAV_AUTOPILOT_ARDUPILOTMEGA, "MISSION_REQUEST", True, True,
                        False, True, True, True, rerequest_s=1.02, upload_timeout_s=8.0)
PX4 = Personality("px4", MAV_AUTOPILOT_PX4, "MISSION_REQUEST_INT", False, False, True, False,
                  False, False, rerequest_s=0.25, upload_timeout_s=5.0)
PERSONALITIES = {"ardupilot": ARDUPILOT, "px4": PX4}


def _dialect() -> Any:
    from pymavlink.dialects.v20 import ardupilotmega

    return ardupilotmega


@dataclass
class _Upload:
    gcs: tuple[int, int]
    count: int
    next_seq: int
    started: float
    last_item: float
    last_request: float
    staged: list[MissionItem]
    fault: bool
    stalled: bool = False  # a "no response" fault: no re-requests


class MockAutopilot:
    """Vehicle side of the mission protocol on a real transport (see the module docstring).

    Parameters
    ----------
    listen : str
        Transport URL (``udpin:127.0.0.1:0``, ``tcpin:127.0.0.1:5760``, ``udpout:HOST:PORT``,
        ``fd:N``, a serial device).
    personality : str or Personality
        ``"ardupilot"`` (default) or ``"px4"``.
    faults : Faults, optional
        What to break.
    system_id, component_id : int
        Our MAVLink ids.
    home : tuple of float
        Home (lat [deg], lon [deg], alt AMSL [m]) reported on ArduPilot read-back.
    mission : sequence of MissionItem
        Mission stored at start.
    time_scale : float
        Multiply all vehicle timings (re-request, upload abort, HEARTBEAT) by this.
    baud : int
        Serial baud rate [bit/s].
    clock : callable
        Monotonic clock [s].
    """

    def __init__(self, listen: str, *, personality: str | Personality = "ardupilot",
                 faults: Faults | None = None, system_id: int = 1, component_id: int = 1,
                 home: tuple[float, float, float] = (-35.3632610, 149.1652299, 584.09),
                 mission: Sequence[MissionItem] = (), time_scale: float = 1.0, baud: int = 57600,
                 clock: Callable[[], float] = time.monotonic) -> None:
        p = PERSONALITIES[personality] if isinstance(personality, str) else personality
        self.personality = p.scaled(time_scale) if time_scale != 1.0 else p
        self.faults = faults or Faults()
        self.system_id = system_id
        self.component_id = component_id
        self.home = home
        self.clock = clock
        self.transport: Transport = open_transport(listen, baud)
        self.address = self.transport.address
        m = _dialect()
        self.mav = m.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self._parser = m.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._parser.robust_parsing = True
        self._known_cmds = frozenset(m.enums["MAV_CMD"].keys())
        self.heartbeat_fields: dict[str, int] = {"base_mode": 0, "custom_mode": 0,
                                                 "system_status": MAV_STATE_STANDBY}
        self._lock = threading.RLock()
        self._mission: list[MissionItem] = list(mission)
        self._rng_up = random.Random(self.faults.seed * 2 + 1)
        self._rng_down = random.Random(self.faults.seed * 2 + 2)
        self._queue: list[tuple[float, int, str, Any]] = []
        self._qseq = itertools.count()
        self._held: dict[str, tuple[float, Any] | None] = {"in": None, "out": None}
        self._ticks: list[list[Any]] = []
        self._handlers: list[Callable[[MockAutopilot, Any], None]] = []
        self._upload: _Upload | None = None
        self._last_complete: tuple[tuple[int, int], int] | None = None
        self._last_hb = -1e9
        #: Exceptions raised by tick callbacks and handlers (the mock keeps running).
        self.errors: list[BaseException] = []
        self._next_hb = 0.0
        self._items_received = 0
        self._silent = self.faults.silent_after == 0
        self._write_transfers = 0
        self._read_transfers = 0
        self._count_ignored_at: float | None = None
        self._dl_active_until = -1.0
        self._dl_fault = False
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        #: Every mission message received / sent, as (time, "rx"|"tx", type, seq-or-None) -- for tests.
        self.log: list[tuple[float, str, str, int | None]] = []
        self.statustexts: list[str] = []

    # ------------------------------------------------------------------ extension point
    @property
    def mission(self) -> tuple[MissionItem, ...]:
        """The stored mission (snapshot; ArduPilot's item 0 as uploaded, not the real home)."""
        with self._lock:
            return tuple(self._mission)

    def readback(self, items: Sequence[MissionItem] | None = None) -> tuple[MissionItem, ...]:
        """``items`` (default: the stored mission) as a ground station would download them."""
        with self._lock:
            src = list(self._mission if items is None else items)
            return tuple(self._readback(i, src) for i in range(len(src)))

    def set_mission(self, items: Sequence[MissionItem]) -> None:
        """Replace the stored mission."""
        with self._lock:
            self._mission = list(items)

    def send(self, msg: Any) -> None:
        """Queue ``msg`` (a pymavlink message) to the ground station; thread-safe."""
        with self._lock:
            if self._silent:
                return
            data = msg.pack(self.mav)
            name = msg.get_type()
            if name.startswith("MISSION"):
                self.log.append((self.clock(), "tx", name, getattr(msg, "seq", None)))
            self._through_faults("out", data, self.faults.downlink, self._rng_down)

    def add_tick(self, callback: Callable[[MockAutopilot, float], None], period_s: float) -> None:
        """Call ``callback(mock, now)`` from the mock's thread every ``period_s`` [s]."""
        with self._lock:
            self._ticks.append([period_s, self.clock(), callback])

    def add_handler(self, callback: Callable[[MockAutopilot, Any], None]) -> None:
        """Call ``callback(mock, msg)`` for each received message the mission protocol ignores."""
        with self._lock:
            self._handlers.append(callback)

    # ------------------------------------------------------------------ running
    def start(self) -> MockAutopilot:
        """Run the mock in a daemon thread; returns self."""
        self._thread = threading.Thread(target=self.serve_forever, name="mock-autopilot",
                                        daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop the thread and close the transport."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        self.transport.close()

    def __enter__(self) -> MockAutopilot:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def serve_forever(self) -> None:
        """Run the protocol loop until :meth:`stop` (blocking)."""
        while not self._stop.is_set():
            now = self.clock()
            wait = min(0.02, max(self._next_timer() - now, 0.0))
            data = self.transport.read(wait)
            now = self.clock()
            if data:
                for msg in self._parser.parse_buffer(data) or []:
                    if msg.get_type() == "BAD_DATA":
                        continue
                    with self._lock:
                        self._through_faults("in", msg, self.faults.uplink, self._rng_up)
            self._run_due(now)
            self._timers(now)

    def _next_timer(self) -> float:
        """When the loop must next wake up (queued message, re-request, abort, HEARTBEAT, tick)."""
        with self._lock:
            times = [self._next_hb]
            if self._queue:
                times.append(self._queue[0][0])
            for held in self._held.values():
                if held is not None:
                    times.append(held[0])
            up = self._upload
            p = self.personality
            if up is not None:
                times.append(up.last_item + p.upload_timeout_s)
                if not up.stalled:
                    times.append(up.last_request + p.rerequest_s)
            times.extend(t[1] for t in self._ticks)
            return min(times)

    # ------------------------------------------------------------------ fault plumbing
    def _through_faults(self, kind: str, payload: Any, lf: LinkFaults, rng: random.Random) -> None:
        now = self.clock()
        if not lf.active:
            self._deliver(kind, payload)
            return
        if rng.random() < lf.loss:
            return
        copies = 2 if rng.random() < lf.duplicate else 1
        if lf.reorder and self._held[kind] is None and rng.random() < lf.reorder:
            self._held[kind] = (now + max(lf.delay_s, 0.05), payload)
            return
        for _ in range(copies):
            due = now + (rng.uniform(0.0, lf.delay_s) if lf.delay_s else 0.0)
            heapq.heappush(self._queue, (due, next(self._qseq), kind, payload))
        held = self._held[kind]
        if held is not None:
            self._held[kind] = None
            heapq.heappush(self._queue, (now, next(self._qseq), kind, held[1]))

    def _run_due(self, now: float) -> None:
        while True:
            with self._lock:
                for kind in ("in", "out"):
                    held = self._held[kind]
                    if held is not None and held[0] <= now:
                        self._held[kind] = None
                        heapq.heappush(self._queue, (now, next(self._qseq), kind, held[1]))
                if not self._queue or self._queue[0][0] > now:
                    return
                _due, _n, kind, payload = heapq.heappop(self._queue)
                self._deliver(kind, payload)

    def _deliver(self, kind: str, payload: Any) -> None:
        if kind == "out":
            if not self._silent:
                self.transport.write(payload)
        else:
            self._handle(payload)

    # ------------------------------------------------------------------ timers
    def _timers(self, now: float) -> None:
        with self._lock:
            if not self._silent and now >= self._next_hb:
                self._next_hb = now + self.personality.heartbeat_s
                self._heartbeat()
            up = self._upload
            p = self.personality
            if up is not None and not self._silent:
                if now - up.last_item >= p.upload_timeout_s:
                    self._upload = None
                    if p.cancel_ack_on_timeout:
                        self._ack(up.gcs, OPERATION_CANCELLED)
                    self._statustext("Mission upload timeout", 4)
                elif not up.stalled and now - up.last_request >= p.rerequest_s:
                    self._request(up, up.next_seq, now)
            ticks = list(self._ticks)
        for t in ticks:
            if now >= t[1]:
                t[1] = now + t[0]
                try:
                    t[2](self, now)
                except Exception as exc:  # noqa: BLE001 - a broken callback must not kill the link
                    self._callback_failed(exc)

    # ------------------------------------------------------------------ encoders
    def _heartbeat(self) -> None:
        self._last_hb = self.clock()
        f = self.heartbeat_fields
        self.send(self.mav.heartbeat_encode(MAV_TYPE_FIXED_WING, self.personality.autopilot,
                                            f["base_mode"], f["custom_mode"], f["system_status"]))

    def _ack(self, gcs: tuple[int, int], code: int) -> None:
        self.send(self.mav.mission_ack_encode(gcs[0], gcs[1], code, mission_type=0))

    def _statustext(self, text: str, severity: int = 6) -> None:
        self.statustexts.append(text)
        self.send(self.mav.statustext_encode(severity, text.encode()[:50]))

    def _request(self, up: _Upload, seq: int, now: float) -> None:
        up.last_request = now
        if self.personality.request_msg == "MISSION_REQUEST":
            self.send(self.mav.mission_request_encode(up.gcs[0], up.gcs[1], seq, mission_type=0))
        else:
            self.send(self.mav.mission_request_int_encode(up.gcs[0], up.gcs[1], seq, mission_type=0))

    def _send_item(self, gcs: tuple[int, int], it: MissionItem) -> None:
        self.send(self.mav.mission_item_int_encode(
            gcs[0], gcs[1], it.seq, it.frame, it.command, it.current, it.autocontinue,
            it.param1, it.param2, it.param3, it.param4, int(round(it.lat_deg * 1e7)),
            int(round(it.lon_deg * 1e7)), it.alt_m, mission_type=0))

    # ------------------------------------------------------------------ protocol
    def _fault_on(self, counter: int) -> bool:
        return self.faults.transfers == 0 or counter <= self.faults.transfers

    def _for_us(self, msg: Any) -> bool:
        tsys = getattr(msg, "target_system", None)
        if tsys is None:
            return True
        if tsys not in (0, self.system_id):
            return False
        tcomp = getattr(msg, "target_component", 0)
        if self.personality.strict_component:
            return tcomp in (0, self.component_id, MAV_COMP_ID_MISSIONPLANNER)
        return True

    def _handle(self, msg: Any) -> None:
        if self._silent:
            return
        name = msg.get_type()
        gcs = (msg.get_srcSystem(), msg.get_srcComponent())
        if gcs[0] == self.system_id:
            return  # our own echo (a terminal in cooked mode) or a sibling component
        if name == "HEARTBEAT":
            # answer a ground station at once (a new one need not wait a whole period)
            if self.clock() - self._last_hb >= 0.25 * self.personality.heartbeat_s:
                self._heartbeat()
            self._call_handlers(msg)
            return
        if not self._for_us(msg):
            return
        if name.startswith("MISSION"):
            self.log.append((self.clock(), "rx", name, getattr(msg, "seq", None)))
            if getattr(msg, "mission_type", 0) != 0:
                self._ack(gcs, UNSUPPORTED)
                return
        now = self.clock()
        if name == "MISSION_COUNT":
            self._on_count(gcs, int(msg.count), now)
        elif name in ("MISSION_ITEM_INT", "MISSION_ITEM"):
            self._on_item(gcs, msg, now)
        elif name == "MISSION_REQUEST_LIST":
            self._on_request_list(gcs, now)
        elif name in ("MISSION_REQUEST_INT", "MISSION_REQUEST"):
            self._on_request(gcs, int(msg.seq), now)
        elif name == "MISSION_ACK":
            self._dl_active_until = -1.0
        elif name == "MISSION_CLEAR_ALL":
            self._upload = None
            self._mission = []
            self._ack(gcs, ACCEPTED)
        else:
            self._call_handlers(msg)

    def _call_handlers(self, msg: Any) -> None:
        for h in list(self._handlers):
            try:
                h(self, msg)
            except Exception as exc:  # noqa: BLE001 - a broken handler must not kill the link
                self._callback_failed(exc)

    def _callback_failed(self, exc: BaseException) -> None:
        import traceback

        self.errors.append(exc)
        traceback.print_exception(exc, file=sys.stderr)

    def _on_count(self, gcs: tuple[int, int], n: int, now: float) -> None:
        f = self.faults
        p = self.personality
        retry_of_ignored = (self._count_ignored_at is not None
                            and now - self._count_ignored_at < p.upload_timeout_s)
        if not retry_of_ignored:
            self._write_transfers += 1
        fault = self._fault_on(self._write_transfers)
        mode = f.mode if fault else None
        if mode == "write_count_no_response":
            self._count_ignored_at = now
            return
        if mode == "write_count_first_response" and not retry_of_ignored:
            self._count_ignored_at = now
            return
        self._count_ignored_at = None
        self._last_complete = None
        if fault and f.nack is not None and f.nack_at == "count":
            self._ack(gcs, f.nack)
            return
        if f.capacity is not None and n > f.capacity:
            self._ack(gcs, NO_SPACE)
            return
        if n == 0:
            self._upload = None
            self._mission = []
            self._ack(gcs, ACCEPTED)
            self._statustext("Flight plan received")
            return
        staged = list(self._mission) if p.write_in_place else []
        self._upload = _Upload(gcs=gcs, count=n, next_seq=0, started=now, last_item=now,
                               last_request=now, staged=staged, fault=fault)
        self._next_request(self._upload, now)

    def _next_request(self, up: _Upload, now: float) -> None:
        """Ask for ``up.next_seq`` (or misbehave as the faults say)."""
        f = self.faults
        seq = up.next_seq
        mode = f.mode if up.fault else None
        if seq == 1 and mode == "write_final_ack_missing_requests" and up.count > 1:
            self._upload = None
            self._ack(up.gcs, ACCEPTED)
            return
        if (seq == 0 and mode == "write_request0_error_ack") or (
                seq == 1 and mode == "write_request1_error_ack"):
            self._upload = None
            self._ack(up.gcs, ERROR)
            return
        if seq == 1 and mode == "write_request1_no_response":
            up.stalled = True
            up.last_request = now
            return
        if (seq == 0 and mode == "write_request0_incorrect_sequence") or (
                seq == 1 and mode == "write_request1_incorrect_sequence"):
            self._request(up, up.count, now)
            up.stalled = True
            return
        if up.fault and f.nack is not None and f.nack_at == seq:
            self._ack(up.gcs, f.nack)
            if f.nack == INVALID_SEQUENCE and self.personality.ack_invalid_sequence:
                up.last_request = now  # carry on: re-request after rerequest_s, as recorded
                up.fault = False
            else:
                self._upload = None
            return
        self._request(up, seq, now)

    def _on_item(self, gcs: tuple[int, int], msg: Any, now: float) -> None:
        up = self._upload
        seq = int(msg.seq)
        if up is None or gcs != up.gcs:
            done = self._last_complete
            if done is not None and done[0] == gcs and seq == done[1] - 1:
                self._ack(gcs, ACCEPTED)  # our final ACK was lost: say it again
            return
        self._items_received += 1
        if self.faults.silent_after is not None and self._items_received >= self.faults.silent_after:
            self._silent = True
            return
        p = self.personality
        if (up.fault and self.faults.ignore_items_from is not None
                and seq >= self.faults.ignore_items_from):
            return
        if seq != up.next_seq:
            if p.ack_invalid_sequence:
                self._ack(gcs, INVALID_SEQUENCE)
            return
        if msg.get_type() == "MISSION_ITEM_INT":
            lat, lon = msg.x / 1e7, msg.y / 1e7
        else:
            lat, lon = float(msg.x), float(msg.y)
        item = MissionItem(seq=seq, command=int(msg.command), frame=int(msg.frame),
                           param1=float(msg.param1), param2=float(msg.param2),
                           param3=float(msg.param3), param4=float(msg.param4), lat_deg=lat,
                           lon_deg=lon, alt_m=float(msg.z), current=int(msg.current),
                           autocontinue=int(msg.autocontinue))
        if item.frame not in ARDUPILOT_FRAMES:
            self._upload = None
            self._ack(gcs, UNSUPPORTED_FRAME)
            return
        if item.command not in self._known_cmds:
            self._upload = None
            self._ack(gcs, UNSUPPORTED)
            return
        target = self._mission if p.write_in_place else up.staged
        if seq < len(target):
            target[seq] = item
        else:
            target.append(item)
        up.next_seq += 1
        up.last_item = now
        if up.next_seq < up.count:
            self._next_request(up, now)
            return
        # complete
        self._upload = None
        self._mission = (self._mission if p.write_in_place else up.staged)[: up.count]
        f = self.faults
        mode = f.mode if up.fault else None
        if mode == "write_final_ack_no_response":
            return
        if mode == "write_final_ack_error_ack":
            self._ack(gcs, ERROR)
            return
        if up.fault and f.nack is not None and f.nack_at == "final":
            self._ack(gcs, f.nack)
            return
        self._last_complete = (gcs, up.count)
        self._ack(gcs, ACCEPTED)
        self._statustext("Flight plan received")

    def _on_request_list(self, gcs: tuple[int, int], now: float) -> None:
        if now > self._dl_active_until:
            self._read_transfers += 1
            self._dl_fault = self._fault_on(self._read_transfers)
        self._dl_active_until = now + self.personality.upload_timeout_s
        if self._dl_fault and self.faults.mode == "read_request_list_no_response":
            return
        self.send(self.mav.mission_count_encode(gcs[0], gcs[1], len(self._mission), mission_type=0))

    def _readback(self, seq: int, src: Sequence[MissionItem] | None = None) -> MissionItem:
        it = (self._mission if src is None else src)[seq]
        p = self.personality
        if p.home_at_zero and seq == 0:
            lat, lon, alt = self.home
            return replace(it, lat_deg=lat, lon_deg=lon, alt_m=alt, current=0)
        if p.rtl_frame_zero and it.command == MAV_CMD_NAV_RETURN_TO_LAUNCH:
            it = replace(it, frame=0)
        return replace(it, current=0) if p.home_at_zero else it

    def _on_request(self, gcs: tuple[int, int], seq: int, now: float) -> None:
        if self._upload is not None:
            return
        mode = self.faults.mode if self._dl_fault and now <= self._dl_active_until else None
        self._dl_active_until = max(self._dl_active_until, now + self.personality.upload_timeout_s)
        if seq >= len(self._mission):
            self._ack(gcs, INVALID_SEQUENCE)
            return
        which = {0: "0", 1: "1"}.get(seq)
        if which is not None and mode == f"read_request{which}_no_response":
            return
        if which is not None and mode == f"read_request{which}_error_ack":
            self._ack(gcs, ERROR)
            return
        if which is not None and mode == f"read_request{which}_incorrect_sequence":
            wrong = (seq + 1) % len(self._mission)
            self._send_item(gcs, replace(self._readback(wrong), seq=wrong))
            return
        self._send_item(gcs, self._readback(seq))

