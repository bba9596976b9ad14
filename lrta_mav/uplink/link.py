"""Opening the link and talking to one autopilot over it.

:func:`open_connection` turns a checked URL (:mod:`lrta_mav.uplink.urls`) into a MAVLink 2 pymavlink
connection. :class:`VehicleSession` waits for vehicle HEARTBEATs, chooses the vehicle (the one
asked for, or the only one on the link -- several answering without a choice is refused, listing
them), remembers its system AND component id (pymavlink's ``wait_heartbeat`` sets only the system
id, and PX4 drops messages addressed to another component), picks its autopilot profile
(:mod:`lrta_mav.autopilots`), keeps our own HEARTBEAT going, measures the round-trip time, checks
the cancel token between messages, and filters what it receives down to that vehicle's messages.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.autopilots import GENERIC, Profile, autopilot_label, for_heartbeat, is_vehicle_heartbeat
from lrta_mav.errors import EXIT_INPUT
from lrta_mav.uplink.cancel import CancelToken
from lrta_mav.uplink.errors import Interrupted, LinkError, MissionError
from lrta_mav.uplink.timing import RttEstimator, Timing
from lrta_mav.uplink.urls import LinkUrl, parse_url

GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID: int = mavlink.MAV_COMP_ID_MISSIONPLANNER

#: Messages of the mission protocol the session hands to the transfer code.
MISSION_MESSAGES = frozenset({
    "MISSION_REQUEST", "MISSION_REQUEST_INT", "MISSION_ITEM", "MISSION_ITEM_INT", "MISSION_COUNT",
    "MISSION_ACK",
})
#: Longest single wait inside :meth:`VehicleSession.recv` [s] (how quickly a cancel is seen).
POLL_S = 0.05


def mavutil_v2() -> Any:
    """pymavlink's ``mavutil`` with the MAVLink 2 ``ardupilotmega`` dialect loaded.

    ``mission_type`` is a MAVLink 2 extension field: with MAVLink 1 it would silently not be sent.
    pymavlink picks the wire version from the ``MAVLINK20`` environment variable (and sets it
    itself once it sees a MAVLink 2 packet), so this sets it before loading the dialect.
    """
    os.environ["MAVLINK20"] = "1"
    from pymavlink import mavutil

    if getattr(mavutil.mavlink, "WIRE_PROTOCOL_VERSION", "1.0") != "2.0":
        mavutil.set_dialect("ardupilotmega")
    return mavutil


def open_connection(url: str | LinkUrl, *, baud: int = 57600, source_system: int = GCS_SYSTEM_ID,
                    source_component: int = GCS_COMPONENT_ID) -> Any:
    """Open a pymavlink connection (MAVLink 2) to ``url``.

    Parameters
    ----------
    url : str or LinkUrl
        A connection URL in any accepted spelling (:mod:`lrta_mav.uplink.urls`).
    baud : int
        Serial baud rate [bit/s] when the URL does not give one (ignored for network links).

    Raises
    ------
    InputError
        A malformed URL (exit 2, with the accepted forms).
    LinkError
        If the connection cannot be opened (no such device, connection refused, ...).
    """
    link = url if isinstance(url, LinkUrl) else parse_url(url, baud=baud)
    mavutil = mavutil_v2()
    kw: dict[str, Any] = {"baud": link.baud, "source_system": source_system, "source_component": source_component}
    try:
        try:
            conn = mavutil.mavlink_connection(link.device, autoreconnect=False, retries=1, **kw)
        except TypeError:  # older pymavlink without autoreconnect/retries keywords
            conn = mavutil.mavlink_connection(link.device, **kw)
    except Exception as exc:  # noqa: BLE001 - pymavlink raises many kinds
        raise LinkError(f"cannot open {link.given!r}: {exc}", step="connect") from None
    if not hasattr(conn, "mav") or not hasattr(conn, "recv_match"):
        raise LinkError(f"{link.given!r} is not a live MAVLink link", step="connect")
    return conn


@dataclass(frozen=True)
class VehicleSeen:
    """One vehicle HEARTBEAT source on the link."""

    system: int
    component: int
    autopilot: int
    mav_type: int

    def describe(self) -> str:
        return (f"system {self.system} component {self.component} ({autopilot_label(self.autopilot)}, "
                f"{_type_name(self.mav_type)})")


def _type_name(mav_type: int) -> str:
    entry = mavlink.enums["MAV_TYPE"].get(int(mav_type))
    return entry.name.removeprefix("MAV_TYPE_").lower().replace("_", " ") if entry else f"type {mav_type}"


class TargetChoiceError(MissionError):
    """Several vehicles answer on the link and none (or an absent one) was chosen."""

    exit_code = EXIT_INPUT

    def __init__(self, message: str, seen: Iterable[VehicleSeen]) -> None:
        self.seen = tuple(seen)
        super().__init__(message, step="choose vehicle")


class VehicleSession:
    """One autopilot on one open pymavlink connection.

    Parameters
    ----------
    conn : object
        An open ``mavutil`` connection (``.mav`` encoder, ``.recv_match``).
    timing : Timing
        Timeouts and retries.
    clock : callable, optional
        Monotonic clock [s]; injectable for tests.
    log : callable, optional
        Called with one line of text for notable events (retries, tolerated ACKs).
    cancel : CancelToken, optional
        Checked between messages: a new cancel request raises :class:`Interrupted`.
    """

    def __init__(self, conn: Any, timing: Timing | None = None, *,
                 clock: Callable[[], float] = time.monotonic,
                 log: Callable[[str], None] | None = None, cancel: CancelToken | None = None) -> None:
        self.conn = conn
        self.timing = timing or Timing()
        self.clock = clock
        self.log = log or (lambda _line: None)
        self.cancel = cancel or CancelToken()
        self._cancels_seen = self.cancel.count
        self.target_system = 0
        self.target_component = 0
        self.autopilot = mavlink.MAV_AUTOPILOT_INVALID
        self.mav_type = mavlink.MAV_TYPE_GENERIC
        self.profile: Profile = GENERIC
        self.rtt = RttEstimator(self.timing)
        self._next_hb = 0.0
        self.events: list[str] = []
        self.seen: dict[tuple[int, int], VehicleSeen] = {}
        #: (lat_deg, lon_deg, alt_amsl_m) from the vehicle's HOME_POSITION, if it sent one.
        self.home_position: tuple[float, float, float] | None = None
        self._rerequests: list[float] = []
        #: item count of an upload of this session that did not finish (cancelled, failed), if any:
        #: the vehicle may still ask for its items while a new upload starts
        self.unfinished_upload: int | None = None

    @property
    def vehicle_rerequest_s(self) -> float | None:
        """The vehicle's own re-request interval in uploads, as observed (median of the last 8) [s]."""
        if not self._rerequests:
            return None
        xs = sorted(self._rerequests[-8:])
        return xs[len(xs) // 2]

    def observe_rerequest(self, interval_s: float) -> None:
        """Record the time between two requests of the vehicle for the same upload item [s]."""
        if interval_s > 0.02:  # a duplicate delivered at once is not the vehicle's timer
            self._rerequests.append(interval_s)

    # -- identity -----------------------------------------------------------------------------
    @property
    def is_ardupilot(self) -> bool:
        """True when the vehicle keeps home at seq 0 (ArduPilot)."""
        return self.profile.home_at_seq0

    @property
    def autopilot_name(self) -> str:
        """``ArduPilot``, ``PX4`` or ``autopilot <n> (generic)``."""
        return autopilot_label(self.autopilot)

    def note(self, line: str) -> None:
        """Record and log one event line."""
        self.events.append(line)
        self.log(line)

    # -- cancellation ---------------------------------------------------------------------------
    def check_cancel(self) -> None:
        """Raise :class:`Interrupted` once per new cancel request."""
        if self.cancel.count > self._cancels_seen:
            self._cancels_seen = self.cancel.count
            raise Interrupted(f"{self.cancel.reason} by the user", step="interrupted")  # callers name the phase

    # -- I/O ----------------------------------------------------------------------------------
    def send(self, msg: Any) -> None:
        """Send one encoded message."""
        self.conn.mav.send(msg)

    def heartbeat_due(self) -> None:
        """Send our HEARTBEAT when its period has passed."""
        now = self.clock()
        if now >= self._next_hb:
            self._next_hb = now + self.timing.gcs_heartbeat_s
            self.send(self.conn.mav.heartbeat_encode(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0))

    def wait_heartbeat(self, target_system: int | None = None, target_component: int | None = None) -> None:
        """Wait for vehicle HEARTBEATs and choose the vehicle to talk to.

        With no ``target_system`` the link must carry exactly one vehicle system (its autopilot
        component 1 is preferred when it has several); otherwise :class:`TargetChoiceError` lists
        every vehicle heard. After the first vehicle HEARTBEAT the session listens another
        ``timing.discovery_s`` for others (not when both ids were given).

        Raises
        ------
        LinkError
            No vehicle HEARTBEAT within ``timing.heartbeat_s``.
        TargetChoiceError
            Several vehicles and no choice, or the chosen one is not there while others are.
        """
        t = self.timing
        deadline = self.clock() + t.heartbeat_s
        first_at: float | None = None
        while True:
            self.heartbeat_due()
            self.check_cancel()
            now = self.clock()
            if first_at is not None and now - first_at >= t.discovery_s:
                break
            left = deadline - now
            if left <= 0:
                break
            msg = self.conn.recv_match(type="HEARTBEAT", blocking=True, timeout=min(left, POLL_S * 4))
            if msg is None or not is_vehicle_heartbeat(int(msg.type), int(msg.autopilot)):
                continue
            v = VehicleSeen(msg.get_srcSystem(), msg.get_srcComponent(), int(msg.autopilot), int(msg.type))
            self.seen[(v.system, v.component)] = v
            wanted = ((target_system is None or v.system == target_system)
                      and (target_component is None or v.component == target_component))
            if wanted and first_at is None:
                first_at = self.clock()
            if wanted and target_system is not None and target_component is not None:
                break
        self._choose(target_system, target_component)

    def _choose(self, target_system: int | None, target_component: int | None) -> None:
        seen = sorted(self.seen.values(), key=lambda v: (v.system, v.component))
        listing = "; ".join(v.describe() for v in seen)
        cands = [v for v in seen if (target_system is None or v.system == target_system)
                 and (target_component is None or v.component == target_component)]
        if not cands:
            if seen:
                raise TargetChoiceError(f"no vehicle with system {target_system}"
                                        + (f" component {target_component}" if target_component is not None else "")
                                        + f" answered; heard: {listing}", seen)
            raise LinkError(f"no autopilot HEARTBEAT within {self.timing.heartbeat_s:g} s (check the connection URL, "
                            "baud rate and that the vehicle is on)", step="wait for HEARTBEAT")
        systems = sorted({v.system for v in cands})
        if len(systems) > 1:
            raise TargetChoiceError(f"{len(systems)} vehicles answer on this link and none was chosen: {listing}; "
                                    "choose one by its system id", seen)
        if len(cands) > 1:
            ap = [v for v in cands if v.component == mavlink.MAV_COMP_ID_AUTOPILOT1]
            if len(ap) != 1:
                raise TargetChoiceError(f"system {systems[0]} answers from {len(cands)} components: {listing}; "
                                        "choose one by its component id", seen)
            cands = ap
        v = cands[0]
        self.target_system, self.target_component = v.system, v.component
        self.autopilot, self.mav_type = v.autopilot, v.mav_type
        self.profile = for_heartbeat(v.autopilot)
        self.note(f"vehicle {v.describe()}; profile {self.profile.name}")

    def drain(self, limit: int = 1000) -> int:
        """Drop messages already received (stale answers of an earlier transfer); returns how many."""
        n = 0
        while n < limit:
            msg = self.conn.recv_match(blocking=False)
            if msg is None:
                break
            n += 1
            self._side_message(msg)
        return n

    def _side_message(self, msg: Any) -> bool:
        """Handle STATUSTEXT / HOME_POSITION of our vehicle; True when consumed."""
        mtype = msg.get_type()
        if msg.get_srcSystem() != self.target_system:
            return mtype in ("STATUSTEXT", "HOME_POSITION")
        if mtype == "STATUSTEXT":
            text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode(errors="replace")
            self.note(f"vehicle says: {text.rstrip(chr(0))}")
            return True
        if mtype == "HOME_POSITION":
            self.home_position = (msg.latitude / 1e7, msg.longitude / 1e7, msg.altitude / 1000.0)
            return True
        return False

    def recv(self, timeout: float, types: Iterable[str] = MISSION_MESSAGES, *,
             check_cancel: bool = True) -> Any | None:
        """The next message of ``types`` from our vehicle, or None after ``timeout`` [s].

        Messages from other systems/components, to other targets, or of another ``mission_type``
        are dropped. Our HEARTBEAT keeps going meanwhile; a new cancel request raises
        :class:`Interrupted` (unless ``check_cancel`` is False: then it waits for the next check).
        """
        wanted = sorted(set(types) | {"STATUSTEXT", "HOME_POSITION"})
        deadline = self.clock() + timeout
        while True:
            self.heartbeat_due()
            if check_cancel:
                self.check_cancel()
            left = deadline - self.clock()
            if left <= 0:
                return None
            msg = self.conn.recv_match(type=wanted, blocking=True, timeout=min(left, POLL_S))
            if msg is None:
                continue
            if self._side_message(msg):
                continue
            if msg.get_srcSystem() != self.target_system:
                continue
            if self.target_component and msg.get_srcComponent() != self.target_component:
                continue
            tsys = getattr(msg, "target_system", 0)
            if tsys not in (0, self.conn.mav.srcSystem):
                continue
            if getattr(msg, "mission_type", 0) != 0:
                continue
            return msg

    def pause(self, seconds: float, *, check_cancel: bool = True) -> None:
        """Wait ``seconds`` [s], keeping our HEARTBEAT and reading (and dropping) what arrives."""
        end = self.clock() + seconds
        while self.clock() < end:
            self.recv(min(end - self.clock(), POLL_S), types=(), check_cancel=check_cancel)


__all__ = ["GCS_COMPONENT_ID", "GCS_SYSTEM_ID", "MISSION_MESSAGES", "TargetChoiceError", "VehicleSeen",
           "VehicleSession", "mavutil_v2", "open_connection"]
