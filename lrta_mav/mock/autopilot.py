"""A vehicle-side MAVLink mission protocol implementation, for tests and demos.

:class:`MockAutopilot` listens on a real UDP or TCP socket, a serial device or a file descriptor
(see :mod:`lrta_mav.mock.transport`), sends HEARTBEAT, and implements mission upload, download
and clear, and the parameter protocol, with the behaviour of ArduPilot, PX4 or a generic vehicle
(:data:`ARDUPILOT`, :data:`PX4`, :data:`GENERIC`), plus the faults of :mod:`lrta_mav.mock.faults`.

Each personality is an autopilot profile of :mod:`lrta_mav.autopilots` (the same one the ground
station uses) plus timings: what the vehicle reads back is the profile's storage model applied to
what it received, so the mock and the uploader agree only where the real autopilots were modelled.

ArduPilot personality (as recorded from ArduPlane 4.6, ``sitl_fixtures/protocol/``, and as
ArduPilot's MissionItemProtocol does it): requests items with ``MISSION_REQUEST`` (id 40); keeps
home at seq 0 and returns the real home there; reads back in AP_Mission's stored form (frame 0 and
no position for commands without one, integer parameters, centimetre altitudes); acks a wrong seq
with ``INVALID_SEQUENCE`` and carries on; re-requests every 1 s and aborts an upload 8 s after the
last item with ``OPERATION_CANCELLED``; a new ``MISSION_COUNT`` from the same ground station
restarts an upload, ``MISSION_REQUEST_LIST`` during one is ``DENIED``; writes items in place as they
arrive (so a failed upload leaves a mixed mission); rejects unknown commands (``UNSUPPORTED``) and
frames it cannot store for a command with a position (``UNSUPPORTED_FRAME``). PX4 personality:
``MISSION_REQUEST_INT``, no home item, drops messages whose ``target_component`` is not its own,
190 or 0, re-requests every 0.25 s, gives up silently after 5 s, honours a ground station's
cancel, and commits a mission only when complete. Generic personality (modelled on MAVSDK's
``MissionRawServer``): no home item, stores exactly what it receives, requests each item 5 times
0.5 s apart and then gives up silently keeping the items received so far, ignores a new
``MISSION_COUNT`` while receiving.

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

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.autopilots import ARDUPILOT as AP_PROFILE
from lrta_mav.autopilots import ARDUPILOT_FRAMES, ARDUPILOT_LOCATION_COMMANDS, Profile
from lrta_mav.autopilots import GENERIC as GENERIC_PROFILE
from lrta_mav.autopilots import PX4 as PX4_PROFILE
from lrta_mav.items import MissionItem
from lrta_mav.mock.faults import Faults, LinkFaults
from lrta_mav.mock.transport import Transport, open_transport
from lrta_mav.wire import decode_item, wire_of

ACCEPTED = mavlink.MAV_MISSION_ACCEPTED
ERROR = mavlink.MAV_MISSION_ERROR
UNSUPPORTED_FRAME = mavlink.MAV_MISSION_UNSUPPORTED_FRAME
UNSUPPORTED = mavlink.MAV_MISSION_UNSUPPORTED
NO_SPACE = mavlink.MAV_MISSION_NO_SPACE
INVALID_SEQUENCE = mavlink.MAV_MISSION_INVALID_SEQUENCE
DENIED = mavlink.MAV_MISSION_DENIED
OPERATION_CANCELLED = mavlink.MAV_MISSION_OPERATION_CANCELLED

#: Frames PX4 accepts (global, relative, their _INT twins, and MAV_FRAME_MISSION).
PX4_FRAMES = frozenset({mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT, mavlink.MAV_FRAME_GLOBAL_INT,
                        mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, mavlink.MAV_FRAME_MISSION})


@dataclass(frozen=True)
class Personality:
    """How the mock behaves: an autopilot profile (:mod:`lrta_mav.autopilots`) plus its timings.

    Attributes
    ----------
    profile : Profile
        What the vehicle stores and reads back, home at seq 0 or not, request message, writes in
        place or commits complete missions, restarts an upload on a new MISSION_COUNT.
    rerequest_s : float
        Re-request an item after this long without it [s].
    upload_timeout_s : float
        Abort an upload this long after the last item [s].
    max_requests : int or None
        Give up an item after this many requests (MAVSDK: 5), silently; None = only the timeout.
    strict_component : bool
        Drop messages whose ``target_component`` is not ours, 190 or 0.
    ack_invalid_sequence : bool
        Answer an item with the wrong seq with ``MISSION_ACK(INVALID_SEQUENCE)`` (else ignore it).
    cancel_ack_on_timeout : bool
        Send ``MISSION_ACK(OPERATION_CANCELLED)`` when the upload times out.
    honours_gcs_cancel : bool
        A ``MISSION_ACK(OPERATION_CANCELLED)`` from the ground station ends an open upload.
    busy_download_denied : bool
        ``MISSION_REQUEST_LIST`` / ``MISSION_REQUEST`` during an upload get ``DENIED`` (ArduPilot).
    heartbeat_s : float
        HEARTBEAT period [s].
    mav_type : int
        ``HEARTBEAT.type`` (fixed wing).
    """

    profile: Profile
    rerequest_s: float
    upload_timeout_s: float
    max_requests: int | None
    strict_component: bool
    ack_invalid_sequence: bool
    cancel_ack_on_timeout: bool
    honours_gcs_cancel: bool
    busy_download_denied: bool
    heartbeat_s: float = 1.0
    mav_type: int = mavlink.MAV_TYPE_FIXED_WING

    @property
    def name(self) -> str:
        return self.profile.name

    @property
    def autopilot(self) -> int:
        return self.profile.mav_autopilot

    @property
    def request_msg(self) -> str:
        return self.profile.request_message

    @property
    def home_at_zero(self) -> bool:
        return self.profile.home_at_seq0

    @property
    def write_in_place(self) -> bool:
        return self.profile.writes_in_place

    def scaled(self, factor: float) -> Personality:
        """The same behaviour with every time multiplied by ``factor`` (for fast tests)."""
        return replace(self, rerequest_s=self.rerequest_s * factor,
                       upload_timeout_s=self.upload_timeout_s * factor,
                       heartbeat_s=self.heartbeat_s * factor)


#: ArduPlane 4.6 as recorded (sitl_fixtures/protocol/) and as AP_Mission / MissionItemProtocol do it.
ARDUPILOT = Personality(AP_PROFILE, rerequest_s=1.02, upload_timeout_s=8.0, max_requests=None, strict_component=False,
                        ack_invalid_sequence=True, cancel_ack_on_timeout=True, honours_gcs_cancel=False,
                        busy_download_denied=True)
#: PX4 (mavlink_mission.cpp): 250 ms re-request, silent give-up after 5 s, complete missions only.
PX4 = Personality(PX4_PROFILE, rerequest_s=0.25, upload_timeout_s=5.0, max_requests=None, strict_component=True,
                  ack_invalid_sequence=False, cancel_ack_on_timeout=False, honours_gcs_cancel=True,
                  busy_download_denied=False)
#: A generic vehicle modelled on MAVSDK's MissionRawServer: 0.5 s x 5 requests, then gives up silently.
GENERIC = Personality(GENERIC_PROFILE, rerequest_s=0.5, upload_timeout_s=1e9, max_requests=5, strict_component=False,
                      ack_invalid_sequence=False, cancel_ack_on_timeout=False, honours_gcs_cancel=True,
                      busy_download_denied=False)
PERSONALITIES = {"ardupilot": ARDUPILOT, "px4": PX4, "generic": GENERIC}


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
    requests: int = 0  # requests for next_seq so far


class MockAutopilot:
    """Vehicle side of the mission protocol on a real transport (see the module docstring).

    Parameters
    ----------
    listen : str
        Transport URL (``udpin:127.0.0.1:0``, ``tcpin:127.0.0.1:5760``, ``udpout:HOST:PORT``,
        ``fd:N``, a serial device).
    personality : str or Personality
        ``"ardupilot"`` (default), ``"px4"`` or ``"generic"``.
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
    params : dict, optional
        Parameter values to start with (over the profile's firmware defaults).
    """

    def __init__(self, listen: str, *, personality: str | Personality = "ardupilot",
                 faults: Faults | None = None, system_id: int = 1, component_id: int = 1,
                 home: tuple[float, float, float] = (-35.3632610, 149.1652299, 584.09),
                 mission: Sequence[MissionItem] = (), time_scale: float = 1.0, baud: int = 57600,
                 clock: Callable[[], float] = time.monotonic, params: dict[str, float] | None = None) -> None:
        p = PERSONALITIES[personality] if isinstance(personality, str) else personality
        self.personality = p.scaled(time_scale) if time_scale != 1.0 else p
        self.faults = faults or Faults()
        self.system_id = system_id
        self.component_id = component_id
        self.home = home
        self.clock = clock
        self.transport: Transport = open_transport(listen, baud)
        self.address = self.transport.address
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self._parser = self._new_parser()
        self._known_cmds = frozenset(mavlink.enums["MAV_CMD"].keys())
        self.heartbeat_fields: dict[str, int] = {"base_mode": 0, "custom_mode": 0,
                                                 "system_status": mavlink.MAV_STATE_STANDBY}
        #: The vehicle's parameters (name -> value), served with the MAVLink parameter protocol.
        self.params: dict[str, float] = dict(self.personality.profile.default_params)
        if params:
            self.params.update(params)
        #: PARAM_SET requests received, as (name, value) -- for tests.
        self.param_sets: list[tuple[str, float]] = []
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

    def _new_parser(self) -> Any:
        parser = mavlink.MAVLink(None, srcSystem=self.system_id, srcComponent=self.component_id)
        parser.robust_parsing = True
        return parser

    def serve_forever(self) -> None:
        """Run the protocol loop until :meth:`stop` (blocking).

        Every chunk available is read at once; a UDP datagram is parsed on its own (a fresh
        parser), so a corrupted datagram from one sender never delays another sender's messages.
        """
        datagrams = self.transport.datagrams
        while not self._stop.is_set():
            now = self.clock()
            wait = min(0.02, max(self._next_timer() - now, 0.0))
            chunks = self.transport.read_chunks(wait)
            for _peer, data in chunks:
                parser = self._new_parser() if datagrams else self._parser
                try:
                    msgs = parser.parse_buffer(data) or []
                except Exception:  # noqa: BLE001 - a malformed frame must never stop the vehicle
                    msgs = []
                    if not datagrams:
                        self._parser = self._new_parser()
                for msg in msgs:
                    if msg.get_type() == "BAD_DATA":
                        continue
                    with self._lock:
                        self._through_faults("in", msg, self.faults.uplink, self._rng_up)
            now = self.clock()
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
                    self._end_upload(up, "timeout")
                    if p.cancel_ack_on_timeout:
                        self._ack(up.gcs, OPERATION_CANCELLED)
                    self._statustext("Mission upload timeout", 4)
                elif not up.stalled and now - up.last_request >= p.rerequest_s:
                    if p.max_requests is not None and up.requests >= p.max_requests:
                        self._end_upload(up, "timeout")  # MAVSDK: gives up silently
                    else:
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
        self.send(self.mav.heartbeat_encode(self.personality.mav_type, self.personality.autopilot,
                                            f["base_mode"], f["custom_mode"], f["system_status"]))

    def _ack(self, gcs: tuple[int, int], code: int) -> None:
        self.send(self.mav.mission_ack_encode(gcs[0], gcs[1], code, mission_type=0))

    def _statustext(self, text: str, severity: int = 6) -> None:
        self.statustexts.append(text)
        self.send(self.mav.statustext_encode(severity, text.encode()[:50]))

    def _request(self, up: _Upload, seq: int, now: float) -> None:
        up.last_request = now
        up.requests = up.requests + 1 if seq == up.next_seq else 1
        if self.personality.request_msg == "MISSION_REQUEST":
            self.send(self.mav.mission_request_encode(up.gcs[0], up.gcs[1], seq, mission_type=0))
        else:
            self.send(self.mav.mission_request_int_encode(up.gcs[0], up.gcs[1], seq, mission_type=0))

    def _send_item(self, gcs: tuple[int, int], it: MissionItem) -> None:
        f = wire_of(it).fields()
        self.send(self.mav.mission_item_int_encode(
            gcs[0], gcs[1], f["seq"], f["frame"], f["command"], f["current"], f["autocontinue"],
            f["param1"], f["param2"], f["param3"], f["param4"], f["x"], f["y"], f["z"], mission_type=0))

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
            return tcomp in (0, self.component_id, mavlink.MAV_COMP_ID_MISSIONPLANNER)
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
            up = self._upload
            if (up is not None and up.gcs == gcs and int(msg.type) == OPERATION_CANCELLED
                    and self.personality.honours_gcs_cancel):
                self._end_upload(up, "cancelled")
        elif name == "MISSION_CLEAR_ALL":
            if self._upload is not None and self.personality.busy_download_denied:
                self._ack(gcs, ERROR)  # ArduPilot: no clearing while receiving
                return
            self._upload = None
            self._mission = []
            self._ack(gcs, ACCEPTED)
        elif name == "PARAM_REQUEST_READ":
            self._on_param_read(gcs, msg)
        elif name == "PARAM_REQUEST_LIST":
            for i, key in enumerate(sorted(self.params)):
                self._param_value(key, i)
        elif name == "PARAM_SET":
            self._on_param_set(gcs, msg)
        else:
            self._call_handlers(msg)

    # ------------------------------------------------------------------ parameter protocol
    def _param_name(self, raw: Any) -> str:
        text = raw if isinstance(raw, str) else bytes(raw).decode(errors="replace")
        return text.rstrip("\x00")

    def _param_value(self, name: str, index: int | None = None) -> None:
        keys = sorted(self.params)
        idx = keys.index(name) if index is None else index
        self.send(self.mav.param_value_encode(name.encode()[:16], float(self.params[name]),
                                              mavlink.MAV_PARAM_TYPE_REAL32, len(keys), idx))

    def _on_param_read(self, gcs: tuple[int, int], msg: Any) -> None:
        keys = sorted(self.params)
        idx = int(msg.param_index)
        if idx >= 0:
            if idx < len(keys):
                self._param_value(keys[idx], idx)
            return
        name = self._param_name(msg.param_id)
        if name in self.params:
            self._param_value(name)

    def _on_param_set(self, gcs: tuple[int, int], msg: Any) -> None:
        name = self._param_name(msg.param_id)
        if name not in self.params:
            return  # ArduPilot ignores unknown parameters (no PARAM_VALUE)
        value = float(msg.param_value)
        self.params[name] = value
        self.param_sets.append((name, value))
        self._param_value(name)

    def _end_upload(self, up: _Upload, why: str) -> None:
        """An upload stops before it is complete (timeout, cancel): keep what the profile keeps."""
        self._upload = None
        if not self.personality.write_in_place:
            return  # commits complete missions only: the old one stays
        if self.personality.max_requests is not None:
            # MAVSDK's server: the items received so far become the mission
            self._mission = self._mission[: up.next_seq]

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
        busy = self._upload
        if busy is not None and not self.personality.profile.restarts_on_count and busy.gcs == gcs \
                and self.personality.max_requests is not None:
            return  # MAVSDK's server: busy receiving, a new count is ignored
        if busy is not None and busy.gcs != gcs:
            self._ack(gcs, DENIED)  # someone else is uploading
            return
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
        item = decode_item(msg).item()
        refused = self._refuse(item)
        if refused is not None:
            self._end_upload(up, "refused")
            self._ack(gcs, refused)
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

    def _refuse(self, item: MissionItem) -> int | None:
        """The MAV_MISSION_RESULT this vehicle refuses ``item`` with, or None."""
        name = self.personality.name
        if item.command not in self._known_cmds:
            return UNSUPPORTED
        if name == "ardupilot" and item.command in ARDUPILOT_LOCATION_COMMANDS and item.frame not in ARDUPILOT_FRAMES:
            return UNSUPPORTED_FRAME
        if name == "px4" and item.frame not in PX4_FRAMES:
            return UNSUPPORTED_FRAME
        return None

    def _download_window_s(self) -> float:
        return 8.0 * self.personality.rerequest_s

    def _on_request_list(self, gcs: tuple[int, int], now: float) -> None:
        if self._upload is not None and self.personality.busy_download_denied:
            self._ack(gcs, DENIED)  # ArduPilot: someone is uploading
            return
        if now > self._dl_active_until:
            self._read_transfers += 1
            self._dl_fault = self._fault_on(self._read_transfers)
        self._dl_active_until = now + self._download_window_s()
        if self._dl_fault and self.faults.mode == "read_request_list_no_response":
            return
        self.send(self.mav.mission_count_encode(gcs[0], gcs[1], len(self._mission), mission_type=0))

    def _readback(self, seq: int, src: Sequence[MissionItem] | None = None) -> MissionItem:
        """Item ``seq`` as this vehicle returns it: through its profile's storage model."""
        it = (self._mission if src is None else src)[seq]
        return self.personality.profile.readback([it.with_seq(seq)], home=self.home,
                                                 mav_type=self.personality.mav_type)[0]

    def _on_request(self, gcs: tuple[int, int], seq: int, now: float) -> None:
        if self._upload is not None:
            if self.personality.busy_download_denied:
                self._ack(gcs, DENIED)
            return
        mode = self.faults.mode if self._dl_fault and now <= self._dl_active_until else None
        self._dl_active_until = max(self._dl_active_until, now + self._download_window_s())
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

