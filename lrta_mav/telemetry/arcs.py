"""Per-arc metrics of a flown track, as the ArduPlane SITL recordings were measured.

Definitions follow the reference recordings' own measurement (their arc tables are kept beside
the flights as ``sitl_fixtures/flights/*.arcs.json``, see sitl_fixtures/README.md): positions are taken in the
local East/North plane about home; the window of an arc runs from the ``MISSION_ITEM_REACHED``
of its entry waypoint to that of its last waypoint; *mean radius* is the mean distance to the
arc centre over the window, *cross-track* is that distance minus the commanded radius; the
*turn* is the unwrapped ground-track heading change between reaching the waypoint before the
arc and the waypoint after it. An arc counts as **cut** when the turn is less than 3/4 of the
commanded arc (less than 270 deg for a circle) and as **looped** when it exceeds the
commanded arc by 180 deg or more.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lrta_mav.geo import LocalFrame
from lrta_mav.telemetry.tlog import Track


@dataclass(frozen=True)
class ArcSpec:
    """One commanded arc of a mission.

    Attributes
    ----------
    centre_lat_deg, centre_lon_deg : float
        Arc centre [deg].
    radius_m : float
        Commanded radius [m].
    entry_seq, last_seq : int
        Mission items that start and end the arc.
    arc_deg : float
        Commanded heading change [deg] (360 for a full circle).
    spacing_deg : float
        Angle between successive arc waypoints [deg].
    """

    centre_lat_deg: float
    centre_lon_deg: float
    radius_m: float
    entry_seq: int
    last_seq: int
    arc_deg: float = 360.0
    spacing_deg: float = 0.0

    @classmethod
    def from_recording(cls, d: Mapping[str, Any]) -> ArcSpec:
        """Build from one entry of ``arcs`` in a recording's ``.json``."""
        lat, lon = d["center_latlon"]
        return cls(float(lat), float(lon), float(d["radius_m"]), int(d["entry_seq"]), int(d["last_seq"]),
                   float(d.get("arc_deg", 360.0)), float(d.get("spacing_deg", 0.0)))


@dataclass(frozen=True)
class ArcMetrics:
    """What a track did on one arc (lengths [m], angles [deg], times [s])."""

    spec: ArcSpec
    reached: bool
    n_samples: int
    window_s: float
    mean_radius_m: float
    xtrack_rms_m: float
    xtrack_max_m: float
    turn_deg: float
    cut: bool
    looped: bool

    def to_dict(self) -> dict[str, Any]:
        return {"entry_seq": self.spec.entry_seq, "last_seq": self.spec.last_seq,
                "radius_m": self.spec.radius_m, "arc_deg": self.spec.arc_deg,
                "spacing_deg": self.spec.spacing_deg, "reached": self.reached,
                "n_samples": self.n_samples, "window_s": round(self.window_s, 2),
                "mean_radius_m": round(self.mean_radius_m, 2), "xtrack_rms_m": round(self.xtrack_rms_m, 2),
                "xtrack_max_m": round(self.xtrack_max_m, 2), "turn_deg": round(self.turn_deg, 1),
                "cut": self.cut, "looped": self.looped}


def arc_metrics(track: Track, frame: LocalFrame, arcs: Sequence[ArcSpec]) -> list[ArcMetrics]:
    """Measure every arc of ``arcs`` on ``track``.

    Parameters
    ----------
    track : Track
        The flown telemetry.
    frame : LocalFrame
        Local plane (about home).
    arcs : sequence of ArcSpec
        The commanded arcs.

    Returns
    -------
    list of ArcMetrics
        One per arc; an arc whose entry or last item was never reported reached gets
        ``reached=False`` and NaN metrics.
    """
    east, north = frame.to_local(track.lat_deg, track.lon_deg)
    hdg = np.unwrap(np.arctan2(track.ve_m_s, track.vn_m_s))
    when = track.reached_index()
    out = []
    for a in arcs:
        ce, cn = frame.to_local(a.centre_lat_deg, a.centre_lon_deg)
        k0, k1 = when.get(a.entry_seq), when.get(a.last_seq)
        if k0 is None or k1 is None:
            out.append(ArcMetrics(a, False, 0, math.nan, math.nan, math.nan, math.nan, math.nan, False, False))
            continue
        i0, i1 = track.sample_at(k0), track.sample_at(k1)
        d = np.hypot(east[i0:i1] - ce, north[i0:i1] - cn)
        if d.size:
            xt = d - a.radius_m
            mean_r, rms, xmax = float(np.mean(d)), float(np.sqrt(np.mean(xt * xt))), float(np.max(np.abs(xt)))
        else:
            mean_r = rms = xmax = math.nan
        window = float(track.boot_s[min(i1, track.n_samples - 1)] - track.boot_s[min(i0, track.n_samples - 1)])
        kb, ka = when.get(a.entry_seq - 1, k0), when.get(a.last_seq + 1)
        j0 = track.sample_at(kb)
        j1 = track.sample_at(ka) if ka is not None else track.n_samples - 1
        j1 = min(j1, track.n_samples - 1)
        turn = float(math.degrees(hdg[j1] - hdg[j0])) if j1 > j0 else 0.0
        arc = abs(a.arc_deg)
        out.append(ArcMetrics(a, True, int(d.size), window, mean_r, rms, xmax, turn,
                              cut=abs(turn) < 0.75 * arc, looped=abs(turn) >= arc + 180.0))
    return out
