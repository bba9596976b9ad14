"""A flown track checked against its plan: targets seen, cross-track error, waypoints, length.

- **Targets**: at every position sample the footprint is placed at the vehicle position with the
  vehicle heading (``ATTITUDE.yaw``) and tested with the planner's own
  :func:`lrta_mav.planner.tree.sensed_bits`; a target is *seen* when it is inside at one sample
  at least. Its *margin* is the mission layer's (:func:`lrta_mav.mission.coverage.target_coverage`):
  how much the footprint could shrink on every side and still see it (negative: by how much it
  was missed). Telemetry at 10 Hz and 23 m/s samples the track every ~2.3 m.
- **Cross-track**: distance of every sample in the path window (from reaching the first path
  waypoint to reaching the last one; by proximity when the log has no MISSION_ITEM_REACHED) to
  the planned path polyline; RMS, 95th percentile and maximum.
- **Waypoints**: each planned waypoint's ``MISSION_ITEM_REACHED`` (time), *skipped* when a later
  one was reached but not it, *not reached* when the log ends before it.
- **Length**: flown length over the path window against the planned path length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lrta_mav.mission.coverage import target_coverage
from lrta_mav.planner.tree import SENSE_EPS, sensed_bits
from lrta_mav.replay.plan import ReplayPlan
from lrta_mav.replay.telemetry import Track

_PATH_ROLES = ("start", "arc", "leg_end", "sense", "waypoint")
#: A waypoint reported reached this far from the vehicle [m] suggests a log of another mission
#: (ArduPlane accepted waypoints up to 87 m away in the recorded cut arcs, sitl_recordings/README.md).
MISMATCH_M = 250.0


@dataclass(frozen=True)
class TargetResult:
    """One target: seen or not, when [s from the first sample], for how long [s], margin [m]."""

    name: str
    seen: bool
    first_seen_s: float | None
    time_inside_s: float
    margin_m: float | None
    closest_m: float

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "seen": self.seen,
                "first_seen_s": None if self.first_seen_s is None else round(self.first_seen_s, 2),
                "time_inside_s": round(self.time_inside_s, 2),
                "margin_m": None if self.margin_m is None else round(self.margin_m, 2),
                "closest_m": round(self.closest_m, 2)}


@dataclass(frozen=True)
class WaypointResult:
    """One planned waypoint: ``status`` is ``reached``, ``skipped`` or ``not reached``.

    ``reached_dist_m`` is the vehicle's distance from the waypoint when the autopilot reported it
    reached [m] (ArduPlane accepts early: turn anticipation, finish line).
    """

    seq: int | None
    role: str
    status: str
    reached_s: float | None
    closest_m: float
    reached_dist_m: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"seq": self.seq, "role": self.role, "status": self.status,
                "reached_s": None if self.reached_s is None else round(self.reached_s, 2),
                "reached_dist_m": None if self.reached_dist_m is None else round(self.reached_dist_m, 2),
                "closest_m": round(self.closest_m, 2)}


@dataclass(frozen=True)
class ReplayReport:
    """Everything ``lrta-mav replay`` reports (lengths [m], times [s])."""

    plan_name: str
    plan_kind: str
    log: str
    n_samples: int
    duration_s: float
    targets: tuple[TargetResult, ...]
    waypoints: tuple[WaypointResult, ...]
    window_samples: int
    xtrack_rms_m: float
    xtrack_p95_m: float
    xtrack_max_m: float
    flown_length_m: float
    planned_length_m: float
    max_roll_deg: float
    mission_current_backwards: int
    warnings: tuple[str, ...] = field(default=())

    @property
    def targets_seen(self) -> int:
        return sum(1 for t in self.targets if t.seen)

    def to_dict(self) -> dict[str, Any]:
        def r(v: float) -> float | None:
            return None if not math.isfinite(v) else round(v, 2)
        return {
            "plan": {"name": self.plan_name, "kind": self.plan_kind},
            "log": self.log, "samples": self.n_samples, "duration_s": r(self.duration_s),
            "targets_seen": self.targets_seen, "targets_total": len(self.targets),
            "targets": [t.to_dict() for t in self.targets],
            "cross_track_m": {"rms": r(self.xtrack_rms_m), "p95": r(self.xtrack_p95_m),
                              "max": r(self.xtrack_max_m), "samples": self.window_samples},
            "length_m": {"flown": r(self.flown_length_m), "planned": r(self.planned_length_m)},
            "waypoints": [w.to_dict() for w in self.waypoints],
            "waypoints_reached": sum(1 for w in self.waypoints if w.status == "reached"),
            "waypoints_skipped": sum(1 for w in self.waypoints if w.status == "skipped"),
            "waypoints_not_reached": sum(1 for w in self.waypoints if w.status == "not reached"),
            "max_roll_deg": r(self.max_roll_deg),
            "mission_current_backwards": self.mission_current_backwards,
            "warnings": list(self.warnings),
        }


def distance_to_polyline(px: np.ndarray, py: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Shortest distance of each point ``(px, py)`` to the polyline ``line`` (n, 2) [m]."""
    best = np.full(px.shape, np.inf)
    for (x0, y0), (x1, y1) in zip(line[:-1], line[1:], strict=True):
        dx, dy = x1 - x0, y1 - y0
        ll = dx * dx + dy * dy
        if ll <= 0.0:
            d = np.hypot(px - x0, py - y0)
        else:
            f = np.clip(((px - x0) * dx + (py - y0) * dy) / ll, 0.0, 1.0)
            d = np.hypot(px - (x0 + f * dx), py - (y0 + f * dy))
        np.minimum(best, d, out=best)
    return best


def _window(track: Track, plan: ReplayPlan, x: np.ndarray, y: np.ndarray,
            warnings: list[str]) -> tuple[int, int]:
    """Sample range [i0, i1) over which the planned path is flown."""
    when = track.reached_index()
    path_wps = [w for w in plan.waypoints if w.role in _PATH_ROLES and w.seq is not None]
    if path_wps:
        k0 = when.get(path_wps[0].seq)  # type: ignore[arg-type]
        k1 = when.get(path_wps[-1].seq)  # type: ignore[arg-type]
        if k0 is not None:
            i0 = track.sample_at(k0)
            i1 = track.sample_at(k1) if k1 is not None else track.n_samples
            if i1 > i0:
                return i0, i1
    # no usable MISSION_ITEM_REACHED: closest approach to the path's start and end
    start, end = plan.path_xy_m[0], plan.path_xy_m[-1]
    d0 = np.hypot(x - start[0], y - start[1])
    i0 = int(np.argmin(d0))
    d1 = np.hypot(x[i0:] - end[0], y[i0:] - end[1])
    i1 = i0 + int(np.argmin(d1)) + 1
    warnings.append("path window found by closest approach to the path's start and end (no "
                    "MISSION_ITEM_REACHED for its waypoints)")
    return i0, i1


def replay(track: Track, plan: ReplayPlan) -> ReplayReport:
    """Check ``track`` against ``plan`` (see the module docstring).

    Parameters
    ----------
    track : Track
        Telemetry (from :func:`lrta_mav.replay.telemetry.read_tlog`).
    plan : ReplayPlan
        The plan (from :func:`lrta_mav.replay.plan.load_plan`).

    Returns
    -------
    ReplayReport
    """
    warnings = list(track.warnings)
    ex, ny = plan.frame.to_local(track.lat_deg, track.lon_deg)
    x, y = np.asarray(ex, dtype=np.float64), np.asarray(ny, dtype=np.float64)
    psi = track.heading_rad()
    t_rel = track.boot_s - track.boot_s[0]
    if np.any(np.diff(t_rel) < 0) or np.any(np.diff(t_rel) > 5.0):
        t_rel = np.concatenate([[0.0], np.cumsum(np.clip(np.diff(track.t_s), 0.0, 5.0))])
    dt = np.diff(t_rel, append=t_rel[-1])
    if track.n_samples > 1:
        dt[-1] = float(np.median(np.diff(t_rel)))
    # targets
    results: list[TargetResult] = []
    if plan.targets and plan.footprint_length_m and plan.footprint_width_m:
        tx = np.array([t.x_m for t in plan.targets])
        ty = np.array([t.y_m for t in plan.targets])
        hl, hw = plan.footprint_length_m / 2.0, plan.footprint_width_m / 2.0
        eps = SENSE_EPS * plan.turn_radius_m
        inside = np.zeros((len(plan.targets), track.n_samples), dtype=bool)
        reach = math.hypot(hl, hw)
        for i in range(track.n_samples):
            if np.min(np.hypot(tx - x[i], ty - y[i])) > reach:
                continue
            b = sensed_bits(float(x[i]), float(y[i]), float(psi[i]), tx, ty, hl, hw, eps)
            for j in range(len(plan.targets)):
                inside[j, i] = bool((b >> j) & 1)
        poses = np.column_stack([x, y, psi])
        for j, tgt in enumerate(plan.targets):
            cov = target_coverage(poses, t_rel, (tgt.x_m, tgt.y_m), plan.footprint_length_m,
                                  plan.footprint_width_m, plan.turn_radius_m)
            seen = bool(inside[j].any())
            first = float(t_rel[int(np.argmax(inside[j]))]) if seen else None
            results.append(TargetResult(tgt.name, seen, first, float(np.sum(dt[inside[j]])),
                                        float(cov.margin_m),
                                        float(np.min(np.hypot(x - tgt.x_m, y - tgt.y_m)))))
    # waypoints
    when = {seq: (k, t) for k, t, seq in reversed(track.reached)}
    reached_seqs = [s for _k, _t, s in track.reached]
    last_reached = max(reached_seqs) if reached_seqs else -1
    if not track.counts.get("MISSION_ITEM_REACHED"):
        last_reached = -1
    wres: list[WaypointResult] = []
    for w in plan.waypoints:
        closest = float(np.min(np.hypot(x - w.x_m, y - w.y_m)))
        if w.seq is not None and w.seq in when:
            i = min(track.sample_at(when[w.seq][0]), track.n_samples - 1)
            wres.append(WaypointResult(w.seq, w.role, "reached", float(t_rel[i]), closest,
                                       float(math.hypot(x[i] - w.x_m, y[i] - w.y_m))))
        elif w.seq is not None and w.seq < last_reached:
            wres.append(WaypointResult(w.seq, w.role, "skipped", None, closest))
        else:
            wres.append(WaypointResult(w.seq, w.role, "not reached", None, closest))
    far = [w for w in wres if w.reached_dist_m is not None and w.reached_dist_m > MISMATCH_M]
    if far:
        warnings.append(f"{len(far)} waypoint(s) reported reached more than {MISMATCH_M:g} m away from the "
                        f"planned position (seq {', '.join(str(w.seq) for w in far[:5])}"
                        f"{', ...' if len(far) > 5 else ''}): is this log a flight of this plan?")
    # cross-track and length over the path window
    i0, i1 = _window(track, plan, x, y, warnings)
    d = distance_to_polyline(x[i0:i1], y[i0:i1], plan.path_xy_m)
    if d.size:
        rms, p95, mx = float(np.sqrt(np.mean(d * d))), float(np.percentile(d, 95)), float(np.max(d))
    else:
        rms = p95 = mx = math.nan
    seg = np.hypot(np.diff(x[i0:i1]), np.diff(y[i0:i1]))
    flown = float(np.sum(seg))
    back = 0
    for (_k0, _t0, s0), (_k1, _t1, s1) in zip(track.mission_current[:-1], track.mission_current[1:],
                                              strict=True):
        if s1 < s0:
            back += 1
    if back:
        warnings.append(f"MISSION_CURRENT went backwards {back} time(s)")
    roll = float(np.degrees(np.max(np.abs(track.att_roll_rad)))) if track.att_roll_rad.size else math.nan
    return ReplayReport(plan.name, plan.kind, track.source, track.n_samples, float(t_rel[-1] - t_rel[0]),
                        tuple(results), tuple(wres), int(d.size), rms, p95, mx, flown,
                        plan.planned_length_m, roll, back, tuple(warnings))
