"""A simulated flight as a replay :class:`~lrta_mav.telemetry.tlog.Track`, without a file.

The result is what :func:`lrta_mav.telemetry.tlog.read_tlog` returns for the ``.tlog`` that
:func:`lrta_mav.sim.telemetry.write_tlog` writes (same ordering of events and samples, position
rounded to 1e-7 deg only in the file), so analyses can skip the disk in benchmarks.
"""

from __future__ import annotations

import numpy as np

from lrta_mav.geo import LocalFrame
from lrta_mav.sim.run import FlightLog
from lrta_mav.telemetry.tlog import Track


def track_from_flight(log: FlightLog, source: str = "<simulated>") -> Track:
    """Convert a :class:`FlightLog` into a :class:`Track`."""
    frame = LocalFrame(log.home.lat_deg, log.home.lon_deg)
    s = log.samples
    e = np.array([x.east_m for x in s])
    n = np.array([x.north_m for x in s])
    lat, lon = frame.to_geodetic(e, n)
    t = np.array([x.t_s for x in s])
    # file order: each sample gets an even index, events the odd index before the next sample
    idx = np.arange(len(s), dtype=np.int64) * 2
    cur: list[tuple[int, float, int]] = []
    reached: list[tuple[int, float, int]] = []
    texts: list[tuple[int, float, str]] = []
    for ev in log.events:
        k = int(np.searchsorted(t, ev.t_s + 1e-9, side="left")) * 2 - 1
        if ev.kind == "reached":
            reached.append((k, ev.t_s, ev.seq))
        elif ev.kind == "current":
            if not cur or cur[-1][2] != ev.seq:
                cur.append((k, ev.t_s, ev.seq))
        elif ev.kind == "text":
            texts.append((k, ev.t_s, ev.text))
    alt = np.array([x.alt_m for x in s])
    return Track(source=source, t_s=t, boot_s=t.copy(), idx=idx, lat_deg=lat, lon_deg=lon,
                 alt_amsl_m=alt + log.home.alt_amsl_m, rel_alt_m=alt,
                 vn_m_s=np.array([x.vn_m_s for x in s]), ve_m_s=np.array([x.ve_m_s for x in s]),
                 att_idx=idx.copy(), att_roll_rad=np.array([x.roll_rad for x in s]),
                 att_yaw_rad=np.array([x.yaw_rad for x in s]),
                 hdg_deg=np.degrees(np.array([x.yaw_rad for x in s])) % 360.0,
                 mission_current=cur, reached=reached, texts=texts,
                 counts={"GLOBAL_POSITION_INT": len(s), "ATTITUDE": len(s),
                         "MISSION_ITEM_REACHED": len(reached)},
                 start_epoch_s=log.config.start_epoch_s)
