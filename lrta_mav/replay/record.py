"""Record a live MAVLink stream into a ``.tlog`` (the ground station's side of a flight).

Each received message is stored as a tlog record: 8-byte big-endian µs since the epoch (local
clock at reception) + the raw frame, exactly as pymavlink's own log writer does. The file is
written once, atomically, when the recording stops.

While it listens, the recorder sends a ground-station HEARTBEAT once a second, as the uploader
(:mod:`lrta_mav.uplink.link`) does. A peer that sends UDP to the ground stations it has heard from
may drop one that stays silent: the mock (:mod:`lrta_mav.mock.transport`, ``PEER_TTL_S``) does after
10 s, and a recorder that only listened lost the telemetry of any flight longer than that.
"""

from __future__ import annotations

import os
import struct
import time
from collections.abc import Callable
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.errors import LrtaMavError
from lrta_mav.fsutil import write_atomic
from lrta_mav.uplink.timing import Timing


def record_tlog(conn: Any, out: str | os.PathLike[str], *, until: Callable[[Any], bool],
                timeout_s: float, clock: Callable[[], float] = time.monotonic,
                heartbeat_s: float | None = Timing.gcs_heartbeat_s) -> int:
    """Receive from an open ``mavutil`` connection into ``out`` until ``until(msg)`` is true.

    Parameters
    ----------
    conn : pymavlink connection
        Open connection (it is not closed here).
    out : path-like
        The ``.tlog`` to write.
    until : callable
        Called with every message; the recording stops after the first one it accepts.
    timeout_s : float
        Give up after this long [s] (the file is still written, and an error raised).
    clock : callable
        Monotonic clock [s] (injected by tests).
    heartbeat_s : float or None
        Period [s] of our own ground-station HEARTBEAT (``MAV_TYPE_GCS``), the first one at once;
        ``None`` listens without sending anything.

    Returns
    -------
    int
        Number of messages recorded.

    Raises
    ------
    LrtaMavError
        ``until`` never accepted a message within ``timeout_s`` (the partial log is written).
    """
    parts: list[bytes] = []
    t_end = clock() + timeout_s
    n = 0
    stopped = False
    next_hb = clock()
    while clock() < t_end:
        if heartbeat_s is not None and clock() >= next_hb:
            conn.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            next_hb = clock() + heartbeat_s
        msg = conn.recv_match(blocking=True, timeout=0.2)
        if msg is None or msg.get_type() == "BAD_DATA":
            continue
        parts.append(struct.pack(">Q", int(time.time() * 1e6)) + bytes(msg.get_msgbuf()))
        n += 1
        if until(msg):
            stopped = True
            break
    write_atomic(out, b"".join(parts))
    if not stopped:
        raise LrtaMavError(f"recording stopped after {timeout_s:g} s without the end condition "
                           f"({n} messages written to {out})")
    return n
