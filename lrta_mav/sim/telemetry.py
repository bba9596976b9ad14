"""MAVLink telemetry from the flight model: message encoding and the ``.tlog`` writer.

The same :class:`TelemetryEncoder` feeds the ``.tlog`` writer and the mock autopilot's live
stream, so both carry identical messages: ``HEARTBEAT`` (fixed wing, ArduPilot, AUTO) at 1 Hz,
``GLOBAL_POSITION_INT``, ``ATTITUDE``, ``MISSION_CURRENT``, ``VFR_HUD`` and
``NAV_CONTROLLER_OUTPUT`` at the telemetry rate, ``GPS_RAW_INT`` at 5 Hz, and
``MISSION_ITEM_REACHED`` / ``STATUSTEXT`` as they happen. Frames are MAVLink 2, system 1,
component 1 (the ArduPilot defaults).
"""

from __future__ import annotations

import math
import os
import struct
from collections.abc import Iterator
from typing import Any

import numpy as np

from lrta_mav.fsutil import write_atomic
from lrta_mav.geo import LocalFrame
from lrta_mav.items import Home
from lrta_mav.sim.autopilot import Event, State
from lrta_mav.sim.run import FlightLog

#: ArduPlane custom mode number of AUTO.
PLANE_MODE_AUTO = 10


def _mavlink_module() -> Any:
    from pymavlink.dialects.v20 import ardupilotmega

    return ardupilotmega


class TelemetryEncoder:
    """Builds the vehicle's MAVLink messages from model states and events.

    Parameters
    ----------
    home : Home
        Launch point; altitudes are reported above mean sea level as ``home.alt_amsl_m + alt``.
    system_id, component_id : int
        Source ids written into every frame.
    """

    def __init__(self, home: Home, system_id: int = 1, component_id: int = 1) -> None:
        self.home = home
        self.frame = LocalFrame(home.lat_deg, home.lon_deg)
        self.mavlink = _mavlink_module()
        self.mav = self.mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._last_hb: float | None = None
        self._last_gps: float | None = None

    def pack(self, msg: Any) -> bytes:
        """One MAVLink 2 frame for ``msg`` (advances the link sequence number)."""
        buf = bytes(msg.pack(self.mav))
        self.mav.seq = (self.mav.seq + 1) % 256
        return buf

    def heartbeat(self) -> Any:
        m = self.mavlink
        return self.mav.heartbeat_encode(m.MAV_TYPE_FIXED_WING, m.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                         m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | m.MAV_MODE_FLAG_SAFETY_ARMED
                                         | m.MAV_MODE_FLAG_AUTO_ENABLED | m.MAV_MODE_FLAG_GUIDED_ENABLED
                                         | m.MAV_MODE_FLAG_STABILIZE_ENABLED,
                                         PLANE_MODE_AUTO, m.MAV_STATE_ACTIVE)

    def state_messages(self, s: State, lat_deg: float | None = None, lon_deg: float | None = None,
                       heartbeat: bool = True) -> list[Any]:
        """Messages describing state ``s`` (position from ``lat/lon`` when given, else converted).

        A ``HEARTBEAT`` is included once per second (unless ``heartbeat`` is False: the mock
        autopilot sends its own) and ``GPS_RAW_INT`` five times per second.
        """
        if lat_deg is None or lon_deg is None:
            la, lo = self.frame.to_geodetic(s.east_m, s.north_m)
            lat_deg, lon_deg = float(la), float(lo)
        mav = self.mav
        out: list[Any] = []
        if heartbeat and (self._last_hb is None or s.t_s - self._last_hb >= 1.0 - 1e-6):
            out.append(self.heartbeat())
            self._last_hb = s.t_s
        tb = int(round(s.t_s * 1000.0))
        lat_i, lon_i = int(round(lat_deg * 1e7)), int(round(lon_deg * 1e7))
        amsl = self.home.alt_amsl_m + s.alt_m
        hdg = math.degrees(s.yaw_rad) % 360.0
        cog = math.degrees(math.atan2(s.ve_m_s, s.vn_m_s)) % 360.0
        gs = math.hypot(s.vn_m_s, s.ve_m_s)
        out.append(mav.global_position_int_encode(
            tb, lat_i, lon_i, int(round(amsl * 1000)), int(round(s.alt_m * 1000)),
            int(round(s.vn_m_s * 100)), int(round(s.ve_m_s * 100)), int(round(s.vz_m_s * 100)),
            int(round(hdg * 100)) % 36000))
        yaw = math.remainder(s.yaw_rad, 2 * math.pi)
        out.append(mav.attitude_encode(tb, s.roll_rad, s.pitch_rad, yaw, s.roll_rate_rad_s, 0.0,
                                       s.yaw_rate_rad_s))
        out.append(mav.mission_current_encode(s.current_seq))
        out.append(mav.vfr_hud_encode(s.airspeed_m_s, gs, int(round(hdg)) % 360, 50, amsl, -s.vz_m_s))
        out.append(mav.nav_controller_output_encode(
            math.degrees(s.roll_rad), math.degrees(s.pitch_rad), int(round(cog)),
            int(round(s.target_bearing_deg)), min(int(round(s.wp_dist_m)), 65535), 0.0, 0.0,
            s.crosstrack_m))
        if self._last_gps is None or s.t_s - self._last_gps >= 0.2 - 1e-6:
            self._last_gps = s.t_s
            out.append(mav.gps_raw_int_encode(
                int(round(s.t_s * 1e6)), 3, lat_i, lon_i, int(round(amsl * 1000)), 120, 200,
                int(round(gs * 100)), int(round(cog * 100)) % 36000, 12))
        return out

    def event_messages(self, ev: Event) -> list[Any]:
        """``MISSION_ITEM_REACHED`` / ``MISSION_CURRENT`` / ``STATUSTEXT`` for one event."""
        mav = self.mav
        if ev.kind == "reached":
            return [mav.mission_item_reached_encode(ev.seq)]
        if ev.kind == "current":
            return [mav.mission_current_encode(ev.seq)]
        if ev.kind == "text" and ev.text:
            return [mav.statustext_encode(6, ev.text.encode("ascii", "replace")[:50])]
        return []


def iter_records(log: FlightLog) -> Iterator[tuple[float, Any]]:
    """``(t_s, message)`` for the whole flight in log order.

    An event is stamped with the time at the start of the step that produced it, so a sample at
    the same time was taken before it: events go before the first sample strictly later.
    """
    enc = TelemetryEncoder(log.home)
    e = np.array([s.east_m for s in log.samples])
    n = np.array([s.north_m for s in log.samples])
    lat, lon = enc.frame.to_geodetic(e, n)
    events = list(log.events)
    j = 0
    for i, s in enumerate(log.samples):
        while j < len(events) and events[j].t_s < s.t_s - 1e-9:
            for m in enc.event_messages(events[j]):
                yield events[j].t_s, m
            j += 1
        for m in enc.state_messages(s, float(lat[i]), float(lon[i])):
            yield s.t_s, m
    for ev in events[j:]:
        for m in enc.event_messages(ev):
            yield ev.t_s, m


def tlog_bytes(log: FlightLog) -> bytes:
    """The flight as ``.tlog`` bytes: per record a big-endian uint64 of µs since the epoch + one frame."""
    enc = TelemetryEncoder(log.home)
    t0_us = int(round(log.config.start_epoch_s * 1e6))
    parts = []
    for t, msg in iter_records(log):
        parts.append(struct.pack(">Q", t0_us + int(round(t * 1e6))))
        parts.append(enc.pack(msg))
    return b"".join(parts)


def write_tlog(path: str | os.PathLike[str], log: FlightLog) -> int:
    """Write the flight to ``path`` as a ``.tlog`` (atomically); return the number of bytes."""
    data = tlog_bytes(log)
    write_atomic(path, data)
    return len(data)
