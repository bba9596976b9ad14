"""Opening the link and talking to one autopilot over it.

:func:`open_connection` turns a pymavlink URL (``udpin:HOST:PORT``, ``udpout:HOST:PORT``,
``tcp:HOST:PORT``, a serial device with a baud rate) into a MAVLink 2 connection.
:class:`VehicleSession` waits for the autopilot's HEARTBEAT, remembers its system AND component
id (pymavlink's ``wait_heartbeat`` sets only the system id, and PX4 drops messages addressed to
another component), tells ArduPilot (``autopilot`` 3) from PX4 (12), keeps our own HEARTBEAT
going, and filters what it receives down to that autopilot's messages.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import Any

from lrta_mav.uplink.errors import LinkError
from lrta_mav.uplink.timing import Timing

MAV_AUTOPILOT_ARDUPILOTMEGA = 3
MAV_AUTOPILOT_INVALID = 8
MAV_AUTOPILOT_PX4 = 12
MAV_TYPE_GCS = 6
GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID = 190  # MAV_COMP_ID_MISSIONPLANNER

#: Messages of the mission protocol the session hands to the transfer code.
MISSION_MESSAGES = frozenset({
    "MISSION_REQUEST", "MISSION_REQUEST_INT", "MISSION_ITEM", "MISSION_ITEM_INT", "MISSION_COUNT",
    "MISSION_ACK",
})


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


def open_connection(url: str, *, baud: int = 57600, source_system: int = GCS_SYSTEM_ID,
                    source_component: int = GCS_COMPONENT_ID) -> Any:
    """Open a pymavlink connection (MAVLink 2) to ``url``.

    Parameters
    ----------
    url : str
        Anything ``mavutil.mavlink_connection`` takes: ``udpin:0.0.0.0:14550``,
        ``udpout:127.0.0.1:14550``, ``tcp:127.0.0.1:5760``, ``/dev/ttyUSB0``, ``COM3``.
    baud : int
        Serial baud rate [bit/s] (ignored for network links).

    Raises
    ------
    LinkError
        If the connection cannot be opened (no such device, connection refused, bad URL).
    """
    _check_url(url)
    mavutil = mavutil_v2()
    try:
        conn = mavutil.mavlink_connection(url, baud=baud, source_system=source_system,
                                          source_component=source_component, autoreconnect=False,
                                          retries=1)
    except TypeError:  # older pymavlink without autoreconnect/retries keywords
        try:
            conn = mavutil.mavlink_connection(url, baud=baud, source_system=source_system,
                                              source_component=source_component)
        except Exception as exc:  # noqa: BLE001 - pymavlink raises many kinds
            raise LinkError(f"cannot open {url!r}: {exc}", step="connect") from None
    except Exception as exc:  # noqa: BLE001
        raise LinkError(f"cannot open {url!r}: {exc}", step="connect") from None
    if not hasattr(conn, "mav") or not hasattr(conn, "recv_match"):
        raise LinkError(f"{url!r} is not a live MAVLink link", step="connect")
    return conn


_RECV_TYPES = sorted(MISSION_MESSAGES | {"STATUSTEXT"})

_NET_PREFIXES = ("udpin:", "udpout:", "udp:", "udpbcast:", "tcp:", "tcpin:")


def _check_url(url: str) -> None:
    """Refuse anything that is neither a network URL nor a serial device.

    ``mavutil`` would otherwise open an ordinary file as a telemetry log.
    """
    if url.startswith(_NET_PREFIXES):
        return
    if url.upper().startswith("COM") or url.startswith("/dev/"):
        return
    import stat

    try:
        if stat.S_ISCHR(os.stat(url).st_mode):
            return
    except OSError:
        pass
    raise LinkError(f"{url!r} is not a connection URL (use udpin:HOST:PORT, udpout:HOST:PORT, "
                    "tcp:HOST:PORT or a serial device such as /dev/ttyUSB0 with --baud)",
                    step="connect")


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
    """

    def __init__(self, conn: Any, timing: Timing | None = None, *,
                 clock: Callable[[], float] = time.monotonic,
                 log: Callable[[str], None] | None = None) -> None:
        self.conn = conn
        self.timing = timing or Timing()
        self.clock = clock
        self.log = log or (lambda _line: None)
        self.target_system = 0
        self.target_component = 0
        self.autopilot = MAV_AUTOPILOT_INVALID
        self._next_hb = 0.0
        self.events: list[str] = []

    # -- identity -----------------------------------------------------------------------------
    @property
    def is_ardupilot(self) -> bool:
        """True when the HEARTBEAT said ``MAV_AUTOPILOT_ARDUPILOTMEGA`` (home at seq 0)."""
        return self.autopilot == MAV_AUTOPILOT_ARDUPILOTMEGA

    @property
    def autopilot_name(self) -> str:
        """``"ArduPilot"``, ``"PX4"`` or ``"autopilot <n>"``."""
        return {MAV_AUTOPILOT_ARDUPILOTMEGA: "ArduPilot", MAV_AUTOPILOT_PX4: "PX4"}.get(
            self.autopilot, f"autopilot {self.autopilot}")

    def note(self, line: str) -> None:
        """Record and log one event line."""
        self.events.append(line)
        self.log(line)

    # -- I/O ----------------------------------------------------------------------------------
    def send(self, msg: Any) -> None:
        """Send one encoded message."""
        self.conn.mav.send(msg)

    def _heartbeat_due(self) -> None:
        now = self.clock()
        if now >= self._next_hb:
            self._next_hb = now + self.timing.gcs_heartbeat_s
            mav = self.conn.mav
            self.send(mav.heartbeat_encode(MAV_TYPE_GCS, MAV_AUTOPILOT_INVALID, 0, 0, 0))

    def wait_heartbeat(self) -> None:
        """Wait for an autopilot HEARTBEAT and address its system and component id.

        Raises
        ------
        LinkError
            If none arrives within ``timing.heartbeat_s``.
        """
        deadline = self.clock() + self.timing.heartbeat_s
        while True:
            self._heartbeat_due()
            left = deadline - self.clock()
            if left <= 0:
                raise LinkError(f"no autopilot HEARTBEAT within {self.timing.heartbeat_s:g} s "
                                "(check the connection URL, baud rate and that the vehicle is on)",
                                step="wait for HEARTBEAT")
            msg = self.conn.recv_match(type="HEARTBEAT", blocking=True,
                                       timeout=min(left, self.timing.gcs_heartbeat_s))
            if msg is None:
                continue
            if msg.type == MAV_TYPE_GCS or msg.autopilot == MAV_AUTOPILOT_INVALID:
                continue
            self.target_system = msg.get_srcSystem()
            self.target_component = msg.get_srcComponent()
            self.autopilot = int(msg.autopilot)
            self.note(f"autopilot {self.autopilot_name} at system {self.target_system} "
                      f"component {self.target_component}")
            return

    def drain(self, limit: int = 1000) -> int:
        """Drop messages already received (stale answers of an earlier transfer); returns how many."""
        n = 0
        while n < limit:
            msg = self.conn.recv_match(blocking=False)
            if msg is None:
                break
            n += 1
            if msg.get_type() == "STATUSTEXT" and msg.get_srcSystem() == self.target_system:
                self._statustext(msg)
        return n

    def _statustext(self, msg: Any) -> None:
        text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode(errors="replace")
        self.note(f"vehicle says: {text.rstrip(chr(0))}")

    def recv(self, timeout: float) -> Any | None:
        """The next mission-protocol message from our autopilot, or None after ``timeout`` [s].

        Messages from other systems/components, to other targets, or of another
        ``mission_type`` are dropped. Our HEARTBEAT keeps going meanwhile.
        """
        deadline = self.clock() + timeout
        while True:
            self._heartbeat_due()
            left = deadline - self.clock()
            if left <= 0:
                return None
            msg = self.conn.recv_match(type=_RECV_TYPES, blocking=True,
                                       timeout=min(left, self.timing.gcs_heartbeat_s))
            if msg is None:
                continue
            if msg.get_srcSystem() != self.target_system:
                continue
            if msg.get_type() == "STATUSTEXT":
                self._statustext(msg)
                continue
            if self.target_component and msg.get_srcComponent() != self.target_component:
                continue
            tsys = getattr(msg, "target_system", 0)
            if tsys not in (0, self.conn.mav.srcSystem):
                continue
            if getattr(msg, "mission_type", 0) != 0:
                continue
            return msg
