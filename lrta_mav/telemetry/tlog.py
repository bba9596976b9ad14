"""Telemetry logs (``.tlog``) read into plain arrays, tolerant of damaged files.

A tlog is a sequence of records: an 8-byte big-endian count of microseconds since the Unix
epoch, then one raw MAVLink v1/v2 frame (MAVLINK.md). pymavlink parses it
(``mavutil.mavlogfile(path, robust_parsing=True)``, the streaming reader); this module keeps what replay needs
from the *vehicle* (the system that sends the position messages):

- position and ground velocity from ``GLOBAL_POSITION_INT`` (``GPS_RAW_INT`` when the log has no
  ``GLOBAL_POSITION_INT``), attitude from ``ATTITUDE``,
- ``MISSION_CURRENT`` and ``MISSION_ITEM_REACHED``, ``STATUSTEXT``,
- ``VFR_HUD`` airspeed and ArduPilot's ``WIND`` estimate where the autopilot sends them.

Every message keeps its position in the file (``*_idx``), so windows such as "from the
MISSION_ITEM_REACHED of item 3 to that of item 9" are cut by file order, which stays right when
the clock of the log jumps. Damage is reported in :attr:`Track.warnings` (garbage bytes, a cut
last record, time jumps, missing message types); only a file that cannot be opened or holds no
position at all is an error.
"""

from __future__ import annotations

import math
import os
import struct
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lrta_mav.errors import InputError

#: A gap in the log clock larger than this [s] is reported as a time jump.
TIME_JUMP_S = 5.0


@dataclass
class Track:
    """What a telemetry log says the vehicle did.

    Attributes
    ----------
    source : str
        The file read.
    t_s : numpy.ndarray
        Log time of each position sample [s since the first record of the file].
    boot_s : numpy.ndarray
        Autopilot time of each position sample (``time_boot_ms`` / 1000) [s].
    idx : numpy.ndarray of int
        Position of each sample in the file (message count).
    lat_deg, lon_deg : numpy.ndarray
        Position [deg].
    alt_amsl_m, rel_alt_m : numpy.ndarray
        Altitude above mean sea level / above home [m].
    vn_m_s, ve_m_s : numpy.ndarray
        Ground velocity North / East [m/s].
    att_idx, att_roll_rad, att_yaw_rad : numpy.ndarray
        File position, roll and yaw [rad] of each ``ATTITUDE``.
    att_boot_s : numpy.ndarray
        ``ATTITUDE.time_boot_ms`` / 1000 [s] (empty when unknown).
    hdg_deg : numpy.ndarray
        ``GLOBAL_POSITION_INT.hdg`` of each position sample [deg] (NaN when unknown).
    mission_current : list of (idx, t_s, seq)
        Every ``MISSION_CURRENT`` whose seq differs from the previous one.
    reached : list of (idx, t_s, seq)
        Every ``MISSION_ITEM_REACHED``.
    texts : list of (idx, t_s, text)
        ``STATUSTEXT`` from the vehicle.
    wind : list of (idx, t_s, from_deg, speed_m_s)
        ArduPilot's ``WIND`` estimates (direction the wind blows from [deg], speed [m/s]).
    airspeed : list of (idx, airspeed_m_s)
        ``VFR_HUD.airspeed`` [m/s].
    position_source : str
        ``GLOBAL_POSITION_INT`` or ``GPS_RAW_INT``.
    counts : dict
        Number of messages of each type from the vehicle.
    warnings : list of str
        What was wrong with the file (empty for a clean log).
    start_epoch_s : float
        Unix time of the first record [s].
    """

    source: str
    t_s: np.ndarray
    boot_s: np.ndarray
    idx: np.ndarray
    lat_deg: np.ndarray
    lon_deg: np.ndarray
    alt_amsl_m: np.ndarray
    rel_alt_m: np.ndarray
    vn_m_s: np.ndarray
    ve_m_s: np.ndarray
    att_idx: np.ndarray
    att_roll_rad: np.ndarray
    att_yaw_rad: np.ndarray
    hdg_deg: np.ndarray
    att_boot_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    mission_current: list[tuple[int, float, int]] = field(default_factory=list)
    reached: list[tuple[int, float, int]] = field(default_factory=list)
    texts: list[tuple[int, float, str]] = field(default_factory=list)
    wind: list[tuple[int, float, float, float]] = field(default_factory=list)
    airspeed: list[tuple[int, float]] = field(default_factory=list)
    position_source: str = "GLOBAL_POSITION_INT"
    counts: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    start_epoch_s: float = 0.0

    @property
    def n_samples(self) -> int:
        return int(self.t_s.shape[0])

    def reached_index(self) -> dict[int, int]:
        """``seq -> file position`` of the first ``MISSION_ITEM_REACHED`` of each item."""
        out: dict[int, int] = {}
        for k, _t, seq in self.reached:
            out.setdefault(seq, k)
        return out

    def sample_at(self, file_idx: int) -> int:
        """Index of the first position sample at or after file position ``file_idx``."""
        return int(np.searchsorted(self.idx, file_idx, side="left"))

    def heading_rad(self) -> np.ndarray:
        """Vehicle heading at each position sample [rad, clockwise from North].

        ``ATTITUDE.yaw`` interpolated to the sample's autopilot time when both clocks are sane
        (the ATTITUDE just before a position message in the file can be a whole telemetry period
        older: 1.6 deg of heading at 40 deg of bank), else the latest ``ATTITUDE.yaw`` before the
        sample in the file, else ``GLOBAL_POSITION_INT.hdg``, else the course over ground.
        """
        cog = np.arctan2(self.ve_m_s, self.vn_m_s)
        tb = self.att_boot_s
        if tb.size == self.att_idx.size and tb.size >= 2 and np.all(np.diff(tb) >= 0) \
                and np.all(np.diff(self.boot_s) >= 0) and self.n_samples \
                and tb[0] <= self.boot_s[0] + 1.0 and tb[-1] >= self.boot_s[-1] - 1.0:
            yaw_u = np.unwrap(self.att_yaw_rad)
            return np.asarray(np.interp(self.boot_s, tb, yaw_u), dtype=np.float64)
        if self.att_idx.size:
            j = np.searchsorted(self.att_idx, self.idx, side="right") - 1
            yaw = self.att_yaw_rad[np.clip(j, 0, None)]
            return np.where(j >= 0, yaw, cog)
        hdg = np.radians(self.hdg_deg)
        return np.where(np.isfinite(hdg), hdg, cog)

    def duration_s(self) -> float:
        """Time covered by the position samples [s] (autopilot clock when it is sane)."""
        if self.n_samples < 2:
            return 0.0
        d = np.diff(self.boot_s)
        if np.all(d >= 0) and np.all(d < TIME_JUMP_S):
            return float(self.boot_s[-1] - self.boot_s[0])
        dt = np.diff(self.t_s)
        good = (dt >= 0) & (dt < TIME_JUMP_S)
        return float(np.sum(dt[good]))


#: Plausible tlog timestamps [µs since the epoch]: 2001-09 to 2096; used to re-synchronise.
_TS_MIN_US, _TS_MAX_US = 1_000_000_000_000_000, 4_000_000_000_000_000


@dataclass
class SplitLog:
    """A tlog cut into records: ``messages`` = (timestamp [s since the epoch], pymavlink message)."""

    messages: list[tuple[float, Any]]
    bad_bytes: int = 0
    bad_chunks: int = 0
    truncated_bytes: int = 0


def split_records(raw: bytes, any_timestamp: bool = False) -> SplitLog:
    """Decode tlog bytes record by record, re-synchronising after damage.

    A record is accepted when its timestamp is plausible (any value with ``any_timestamp``) and
    its frame (MAVLink 1 or 2, signed or not) decodes with a valid CRC as a message of the
    ``ardupilotmega`` dialect; otherwise the reader moves on by one byte (counted as garbage).
    A last record cut short right after a good one is reported as truncated, not as garbage.
    """
    from pymavlink.dialects.v20 import ardupilotmega as dialect

    mav = dialect.MAVLink(None)
    mav.robust_parsing = True
    out = SplitLog([])
    i, n = 0, len(raw)
    in_bad = False
    while i < n:
        flen = 0
        if n - i >= 10:
            magic = raw[i + 8]
            if magic == 0xFD and n - i >= 11:
                flen = 12 + raw[i + 9] + (13 if raw[i + 10] & 1 else 0)
            elif magic == 0xFE:
                flen = 8 + raw[i + 9]
        if flen and i + 8 + flen > n and not in_bad:
            out.truncated_bytes = n - i
            break
        if flen and n - i < 8 + flen:
            flen = 0
        msg = None
        if flen:
            (ts,) = struct.unpack_from(">Q", raw, i)
            if any_timestamp or _TS_MIN_US <= ts <= _TS_MAX_US:
                try:
                    msg = mav.decode(bytearray(raw[i + 8:i + 8 + flen]))
                except Exception:  # pymavlink raises MAVError, struct.error, ... on bad frames
                    msg = None
                if msg is not None and msg.get_type().startswith("UNKNOWN"):
                    msg = None
        if msg is not None:
            out.messages.append((ts / 1e6, msg))
            i += 8 + flen
            in_bad = False
            continue
        if not in_bad and n - i < 18:
            out.truncated_bytes = n - i
            break
        out.bad_bytes += 1
        if not in_bad:
            out.bad_chunks += 1
            in_bad = True
        i += 1
    return out


def _vehicle_system(counts: Counter[tuple[int, str]]) -> int | None:
    best: tuple[int, int] | None = None
    for (sysid, mtype), n in counts.items():
        if mtype in ("GLOBAL_POSITION_INT", "GPS_RAW_INT") and (best is None or n > best[1]):
            best = (sysid, n)
    return best[0] if best else None


#: Largest log read [bytes] (a day of 10 Hz telemetry is about 200 MB).
MAX_LOG_BYTES = 2_000_000_000


def _read_log_bytes(path: str | os.PathLike[str]) -> bytes:
    """The bytes of a log file (:func:`lrta_mav.fsutil.read_bytes`: a regular file within
    ``MAX_LOG_BYTES``, or an :class:`InputError` saying what the path is instead)."""
    from lrta_mav.fsutil import read_bytes

    raw = read_bytes(path, max_bytes=MAX_LOG_BYTES)
    if not raw:
        raise InputError("the log is empty", source=str(path))
    return raw


def read_tlog(path: str | os.PathLike[str]) -> Track:
    """Read the vehicle's telemetry from a ``.tlog``.

    Parameters
    ----------
    path : path-like
        The log file.

    Returns
    -------
    Track
        With :attr:`Track.warnings` listing any damage found.

    Raises
    ------
    InputError
        The file cannot be read, is empty, or holds no position message at all.
    """
    src = str(path)
    raw = _read_log_bytes(path)
    split = split_records(raw)
    clock_warning = None
    if not split.messages or split.bad_bytes > len(raw) // 2:
        # timestamps all 0, all 0xFF, or from another clock: the frames may still be good
        loose = split_records(raw, any_timestamp=True)
        if len(loose.messages) > len(split.messages):
            split = loose
            clock_warning = ("the log's record timestamps are not plausible times (e.g. all 0 or all "
                             "0xFF): records were read by their MAVLink frames, and times come from the "
                             "autopilot clock (time_boot_ms)")
    msgs: list[tuple[int, float, Any]] = []
    per_sys: Counter[tuple[int, str]] = Counter()
    for k, (t, m) in enumerate(split.messages, start=1):
        per_sys[(m.get_srcSystem(), m.get_type())] += 1
        msgs.append((k, t, m))
    warnings: list[str] = [clock_warning] if clock_warning else []
    if split.bad_chunks:
        warnings.append(f"{split.bad_chunks} unreadable chunk(s) ({split.bad_bytes} bytes) skipped: garbage "
                        "or corrupted records")
    if split.truncated_bytes:
        warnings.append(f"the log ends in a truncated record ({split.truncated_bytes} bytes of an "
                        "incomplete last record)")
    sysid = _vehicle_system(per_sys)
    if sysid is None:
        types = sorted({t for (_s, t) in per_sys})
        raise InputError("the log holds no GLOBAL_POSITION_INT or GPS_RAW_INT message, so there is no "
                         f"track to replay (message types found: {', '.join(types) or 'none'})",
                         source=src)
    vmsgs = [(k, t, m) for (k, t, m) in msgs if m.get_srcSystem() == sysid]  # type: ignore[attr-defined]
    counts = Counter(m.get_type() for (_k, _t, m) in vmsgs)  # type: ignore[attr-defined]
    t0 = next((t for (_k, t, _m) in msgs if math.isfinite(t)), 0.0)
    use = "GLOBAL_POSITION_INT" if counts.get("GLOBAL_POSITION_INT") else "GPS_RAW_INT"
    rows: list[tuple[float, ...]] = []
    att_idx: list[int] = []
    att_boot: list[float] = []
    att_roll: list[float] = []
    att_yaw: list[float] = []
    cur: list[tuple[int, float, int]] = []
    reached: list[tuple[int, float, int]] = []
    texts: list[tuple[int, float, str]] = []
    wind: list[tuple[int, float, float, float]] = []
    airspeed: list[tuple[int, float]] = []
    last_cur: int | None = None
    for k, t, m in vmsgs:
        mt = m.get_type()  # type: ignore[attr-defined]
        tr = t - t0
        if mt == use == "GLOBAL_POSITION_INT":
            lat, lon = m.lat * 1e-7, m.lon * 1e-7  # type: ignore[attr-defined]
            if lat == 0.0 and lon == 0.0:
                continue  # no position fix yet
            rows.append((tr, m.time_boot_ms / 1000.0, k, lat, lon, m.alt / 1000.0,  # type: ignore[attr-defined]
                         m.relative_alt / 1000.0, m.vx / 100.0, m.vy / 100.0,  # type: ignore[attr-defined]
                         m.hdg / 100.0 if m.hdg != 65535 else math.nan))  # type: ignore[attr-defined]
        elif mt == use == "GPS_RAW_INT":
            lat, lon = m.lat * 1e-7, m.lon * 1e-7  # type: ignore[attr-defined]
            if m.fix_type < 2 or (lat == 0.0 and lon == 0.0):  # type: ignore[attr-defined]
                continue
            v = m.vel / 100.0 if m.vel != 65535 else 0.0  # type: ignore[attr-defined]
            cog = math.radians(m.cog / 100.0) if m.cog != 65535 else 0.0  # type: ignore[attr-defined]
            rows.append((tr, m.time_usec / 1e6, k, lat, lon, m.alt / 1000.0, math.nan,  # type: ignore[attr-defined]
                         v * math.cos(cog), v * math.sin(cog), math.nan))
        elif mt == "ATTITUDE":
            att_idx.append(k)
            att_boot.append(m.time_boot_ms / 1000.0)  # type: ignore[attr-defined]
            att_roll.append(float(m.roll))  # type: ignore[attr-defined]
            att_yaw.append(float(m.yaw))  # type: ignore[attr-defined]
        elif mt == "MISSION_CURRENT":
            if m.seq != last_cur:  # type: ignore[attr-defined]
                cur.append((k, tr, int(m.seq)))  # type: ignore[attr-defined]
                last_cur = int(m.seq)  # type: ignore[attr-defined]
        elif mt == "MISSION_ITEM_REACHED":
            reached.append((k, tr, int(m.seq)))  # type: ignore[attr-defined]
        elif mt == "STATUSTEXT":
            texts.append((k, tr, str(m.text)))  # type: ignore[attr-defined]
        elif mt == "WIND":
            if math.isfinite(m.direction) and math.isfinite(m.speed):  # type: ignore[attr-defined]
                wind.append((k, tr, float(m.direction) % 360.0, float(m.speed)))  # type: ignore[attr-defined]
        elif mt == "VFR_HUD":
            if math.isfinite(m.airspeed):  # type: ignore[attr-defined]
                airspeed.append((k, float(m.airspeed)))  # type: ignore[attr-defined]
    if not rows:
        raise InputError(f"the log's {use} messages carry no position fix", source=src)
    a = np.array(rows, dtype=np.float64)
    if use == "GPS_RAW_INT":
        warnings.append("no GLOBAL_POSITION_INT in the log: track taken from GPS_RAW_INT (raw GPS, "
                        "altitude above mean sea level only)")
        a[:, 6] = a[:, 5] - a[0, 5]
    for name in ("ATTITUDE", "MISSION_CURRENT", "MISSION_ITEM_REACHED"):
        if not counts.get(name):
            warnings.append(f"no {name} messages in the log: results that need them are missing")
    dt = np.diff(a[:, 0])
    if np.any(dt < -1e-3):
        warnings.append(f"log time goes backwards {int(np.sum(dt < -1e-3))} time(s); file order is used")
    if np.any(dt > TIME_JUMP_S):
        warnings.append(f"log time jumps forward by more than {TIME_JUMP_S:g} s {int(np.sum(dt > TIME_JUMP_S))} "
                        f"time(s) (largest {float(np.max(dt)):.1f} s)")
    db = np.diff(a[:, 1])
    if np.any(db < -1e-3):
        warnings.append("the autopilot clock (time_boot_ms) goes backwards: a reboot or a spliced log")
    return Track(source=src, t_s=a[:, 0], boot_s=a[:, 1], idx=a[:, 2].astype(np.int64),
                 lat_deg=a[:, 3], lon_deg=a[:, 4], alt_amsl_m=a[:, 5], rel_alt_m=a[:, 6],
                 vn_m_s=a[:, 7], ve_m_s=a[:, 8], att_idx=np.array(att_idx, dtype=np.int64),
                 att_boot_s=np.array(att_boot, dtype=np.float64),
                 att_roll_rad=np.array(att_roll, dtype=np.float64),
                 att_yaw_rad=np.array(att_yaw, dtype=np.float64), hdg_deg=a[:, 9], mission_current=cur, reached=reached,
                 texts=texts, wind=wind, airspeed=airspeed, position_source=use, counts=dict(counts), warnings=warnings,
                 start_epoch_s=t0)
