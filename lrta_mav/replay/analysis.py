"""A flown track checked against its plan: targets seen, cross-track error, waypoints, length.

- **Targets**: at every position sample the footprint is placed at the vehicle position with the
  vehicle heading (``ATTITUDE.yaw``) and tested with the planner's own
  :func:`lrta_mav.planner.tree.sensed_bits`; a target is *seen* when it is inside at one pose
  of the flown track at least. Its *margin* is the mission layer's
  (:func:`lrta_mav.mission.coverage.target_coverage`): how much the footprint could shrink on
  every side and still see it (negative: by how much it was missed). Telemetry at 10 Hz and
  23 m/s samples the track every ~2.3 m and, in a 45 deg turn, every 2.4 deg of heading, which
  moves a long footprint's far corner by several metres; so the track *between* samples is
  scored too (:func:`between_samples`: poses interpolated at most 0.5 m and 0.25 deg apart, not
  across a telemetry gap), and the margins do not depend on the telemetry's rate or phase. Targets are
  scored inside the **planned window** (the cross-track window below: from crossing the start
  waypoint's line to crossing the last path waypoint's), so take-off, lead-in, exit, RTL or a loiter do
  not count; a sighting outside the window is reported beside it (``seen_outside``, its margin).
  The window is cut at the lines through the start and the last path waypoint (across the
  path), not where the autopilot reported them reached: samples past the end line are *after*
  the window even where ArduPlane reported the last waypoint a sample or two later. Its two ends
  are scored at the lines themselves (:func:`window_edges`: the pose interpolated where the track
  crosses each line), so a target the plan senses right at the path's end is scored neither up
  to one sample (2.3 m) short of the line nor past it, whatever the telemetry's sampling phase.
  Max roll is taken over the same window (the whole flight's beside it).
- **Wind**: estimated from the log (:func:`lrta_mav.telemetry.resample.estimate_wind`).
- **Achieved**: every target seen inside the window and every path waypoint reached.
- **Cross-track**: measured only while the vehicle flies the planned path: from its first waypoint
  (``start``) to its last one (the last sensing node; the lead-in, the exit leg, RTL or a loiter
  are outside), each end where the track crosses the waypoint's line (above). At every sample the
  leg being flown is known from the log (the latest ``MISSION_CURRENT``, or
  ``MISSION_ITEM_REACHED`` of the previous waypoint, whichever came last), and the sample's
  distance is taken to the planned path between the waypoint before the leg's start and the leg's
  target (the leg and the one just completed: the autopilot switches legs early by its acceptance
  radius), so where the path crosses itself a sample is never measured against a branch flown at
  another time. RMS, 95th percentile and maximum, with the window (sequence numbers, times, how
  the legs were known) in the report. Only a log with neither message falls back to the nearest
  point of the whole path, between the closest approaches to its start and end (with a warning).
- **Waypoints**: each planned waypoint's ``MISSION_ITEM_REACHED`` (time), *skipped* when a later
  one was reached but not it, *not reached* when the log ends before it.
- **Length**: flown length over the same window against the planned path length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lrta_mav.mission.coverage import target_coverage
from lrta_mav.planner.tree import SENSE_EPS, sensed_bits
from lrta_mav.replay.plan import PlanWaypoint, ReplayPlan
from lrta_mav.telemetry.resample import WindEstimate, estimate_wind, local_track
from lrta_mav.telemetry.tlog import Track

#: Cross-track of a leg is measured to the path from the waypoint before the leg's start to its
#: target, widened by this many turn radii each side (waypoints placed off the path are switched
#: at other places along it).
LEG_SLACK_R = 0.5
#: A waypoint reported reached this far from the vehicle [m] suggests a log of another mission
#: (ArduPlane accepted waypoints up to 87 m away in the recorded cut arcs, docs/FLIGHT_MODEL.md).
MISMATCH_M = 250.0
#: Targets are scored on the track between telemetry samples too, poses interpolated at most this
#: far apart [m] and this many degrees of heading apart (:func:`between_samples`): at 10 Hz and
#: 23 m/s in a 45 deg turn the samples are 2.3 m and 2.4 deg apart, which moves a long
#: footprint's far corner by several metres, so a margin scored on the samples alone depends on
#: the telemetry's rate and phase (two SITL flights of the same waypoints: every target's margin
#: within 1 m in 75 of 80 on the samples, 78 of 80 between them; benchmarks/results/sitl_dynamics.md).
BETWEEN_SAMPLES_M = 0.5
BETWEEN_SAMPLES_DEG = 0.25
#: ... but not across a gap in the telemetry longer than this many median sample intervals (a
#: dropout: the track flown in it is not known).
MAX_GAP_INTERVALS = 2.5
#: ... and with at most this many poses per interval (a damaged log's jump or spin between two
#: samples is not worth more, and a long log's poses stay bounded).
MAX_POSES_BETWEEN = 50


@dataclass(frozen=True)
class TargetResult:
    """One target, scored inside the planned window: seen or not, when [s from the first sample],
    for how long [s], margin [m], closest approach [m]; and whether it was also (or only) in the
    footprint outside the window (take-off, lead-in, exit, RTL, loiter), with that margin [m]."""

    name: str
    seen: bool
    first_seen_s: float | None
    time_inside_s: float
    margin_m: float | None
    closest_m: float
    seen_outside: bool = False
    margin_outside_m: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "seen": self.seen,
                "first_seen_s": None if self.first_seen_s is None else round(self.first_seen_s, 2),
                "time_inside_s": round(self.time_inside_s, 2),
                "margin_m": None if self.margin_m is None else round(self.margin_m, 2),
                "closest_m": round(self.closest_m, 2),
                "outside_window": {"seen": self.seen_outside,
                                   "margin_m": None if self.margin_outside_m is None
                                   else round(self.margin_outside_m, 2)}}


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
class PathWindow:
    """Where cross-track and flown length were measured.

    Attributes
    ----------
    method : str
        How the leg being flown was known: ``MISSION_CURRENT`` (with ``MISSION_ITEM_REACHED``
        where it is newer), ``MISSION_ITEM_REACHED`` (no ``MISSION_CURRENT`` in the log),
        ``closest approach`` (neither: nearest point of the whole path), or ``none``.
    from_seq, to_seq : int or None
        Mission ``seq`` of the path's first and last waypoint.
    from_role, to_role : str or None
        Their roles (``start``, ``sense``, ...).
    start_s, end_s : float or None
        Time of the first and last sample in the window [s from the first position sample].
    complete : bool
        The last path waypoint was reported reached, or the autopilot went on past it (the whole
        path was flown).
    """

    method: str
    from_seq: int | None = None
    to_seq: int | None = None
    from_role: str | None = None
    to_role: str | None = None
    start_s: float | None = None
    end_s: float | None = None
    complete: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {"method": self.method, "from_seq": self.from_seq, "from_role": self.from_role,
                "to_seq": self.to_seq, "to_role": self.to_role,
                "start_s": None if self.start_s is None else round(self.start_s, 2),
                "end_s": None if self.end_s is None else round(self.end_s, 2),
                "complete": self.complete}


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
    window: PathWindow = field(default=PathWindow("none"))
    plan_mismatch: bool = False
    max_roll_whole_flight_deg: float = math.nan
    wind: WindEstimate | None = None
    planned_wind: tuple[float, float] | None = None
    max_roll_before_deg: float = math.nan
    max_roll_after_deg: float = math.nan

    @property
    def achieved(self) -> bool:
        """Every target seen inside the planned window and every path waypoint reached."""
        if self.targets and self.targets_seen < len(self.targets):
            return False
        return all(w.status == "reached" for w in self.waypoints if w.role not in ("lead_in", "exit", "return"))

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
                              "max": r(self.xtrack_max_m), "samples": self.window_samples,
                              "window": self.window.to_dict()},
            "length_m": {"flown": r(self.flown_length_m), "planned": r(self.planned_length_m)},
            "waypoints": [w.to_dict() for w in self.waypoints],
            "waypoints_reached": sum(1 for w in self.waypoints if w.status == "reached"),
            "waypoints_skipped": sum(1 for w in self.waypoints if w.status == "skipped"),
            "waypoints_not_reached": sum(1 for w in self.waypoints if w.status == "not reached"),
            "max_roll_deg": r(self.max_roll_deg),
            "max_roll_whole_flight_deg": r(self.max_roll_whole_flight_deg),
            "max_roll_before_window_deg": r(self.max_roll_before_deg),
            "max_roll_after_window_deg": r(self.max_roll_after_deg),
            "wind": {"estimated": None if self.wind is None else {
                         "speed_m_s": round(self.wind.speed_m_s, 2), "from_deg": round(self.wind.from_deg, 1),
                         "method": self.wind.method, "samples": self.wind.samples},
                     "planned": None if self.planned_wind is None else {
                         "speed_m_s": self.planned_wind[0], "from_deg": self.planned_wind[1]}},
            "achieved": self.achieved,
            "mission_current_backwards": self.mission_current_backwards,
            "plan_mismatch": self.plan_mismatch,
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


def sub_polyline(line: np.ndarray, cum: np.ndarray, s0: float, s1: float) -> np.ndarray:
    """The part of polyline ``line`` from distance ``s0`` to ``s1`` along it [m], shape (m, 2).

    ``cum`` is the distance along the line of each of its points (increasing from 0).
    """
    s0, s1 = max(0.0, min(s0, s1)), min(float(cum[-1]), max(s0, s1))
    a = int(np.searchsorted(cum, s0, side="right"))
    b = int(np.searchsorted(cum, s1, side="left"))
    p0 = (float(np.interp(s0, cum, line[:, 0])), float(np.interp(s0, cum, line[:, 1])))
    p1 = (float(np.interp(s1, cum, line[:, 0])), float(np.interp(s1, cum, line[:, 1])))
    return np.array([p0, *[tuple(p) for p in line[a:b]], p1], dtype=np.float64)


def active_legs(track: Track, path: tuple[PlanWaypoint, ...]) -> tuple[np.ndarray, str]:
    """Leg of the planned path being flown at every position sample.

    Leg ``j`` (1 .. len(path) - 1) runs from ``path[j - 1]`` to ``path[j]``; 0 = before the
    first path waypoint was reached (take-off, lead-in), ``len(path)`` = after the last one (exit,
    RTL, loiter). The target waypoint at a sample is the ``seq`` of the latest
    ``MISSION_CURRENT``, or the one after the latest ``MISSION_ITEM_REACHED`` when that came
    later in the file; an item between two path waypoints (a camera command) counts as the next
    path waypoint. Returns the legs and the method (``MISSION_CURRENT``,
    ``MISSION_ITEM_REACHED`` or ``none`` when the log has neither: all legs 0).
    """
    events = [(k, seq) for k, _t, seq in track.mission_current]
    events += [(k, seq + 1) for k, _t, seq in track.reached]
    if not events:
        return np.zeros(track.n_samples, dtype=np.int64), "none"
    events.sort(key=lambda e: e[0])
    ek = np.array([k for k, _s in events], dtype=np.int64)
    es = np.array([s for _k, s in events], dtype=np.int64)
    j = np.searchsorted(ek, track.idx, side="right") - 1
    target = np.where(j >= 0, es[np.clip(j, 0, None)], -1)
    seqs = np.array([w.seq for w in path], dtype=np.int64)
    legs = np.searchsorted(seqs, target, side="left").astype(np.int64)
    legs[target < 0] = 0
    method = "MISSION_CURRENT" if track.mission_current else "MISSION_ITEM_REACHED"
    return legs, method


def _line_side(x: np.ndarray, y: np.ndarray, plan: ReplayPlan, w: PlanWaypoint) -> np.ndarray:
    """Signed distance of samples past the line through waypoint ``w`` across the planned path [m]."""
    cum = plan.path_cum_m
    s0 = float(w.path_s_m) if w.path_s_m is not None else 0.0
    a = max(0.0, s0 - 1.0)
    b = min(float(cum[-1]), s0 + 1.0)
    px = np.interp([a, b], cum, plan.path_xy_m[:, 0])
    py = np.interp([a, b], cum, plan.path_xy_m[:, 1])
    tx, ty = px[1] - px[0], py[1] - py[0]
    n = math.hypot(tx, ty) or 1.0
    return np.asarray(((x - w.x_m) * tx + (y - w.y_m) * ty) / n, dtype=np.float64)


def _at_the_lines(in_win: np.ndarray, legs: np.ndarray, x: np.ndarray, y: np.ndarray, plan: ReplayPlan,
                  path: tuple[PlanWaypoint, ...]) -> np.ndarray:
    """The planned window cut where the track crosses the lines through the first and the last
    path waypoint (across the path), not where the autopilot reported them reached: ArduPlane
    accepts a waypoint early (its acceptance radius), or reports it a sample or two after its
    line (its own finish line runs across the last leg's chord, not the path's tangent, and it
    navigates at 10 Hz), which would make the window, and a target sensed right at its end,
    depend on when it said so. Limited to the first / last leg and the leg before / after; at the
    end the last crossing counts (the trailing run of samples past the line is cut), at the start
    the run of lead-in samples just before the report."""
    out = in_win.copy()
    pos = np.flatnonzero(in_win)
    i0, i1 = int(pos[0]), int(pos[-1])
    first, last = path[0], path[-1]
    # start: drop samples of the first leg still short of the start waypoint's line, or, where the
    # report came after the line, add the lead-in's samples already past it (within R of the
    # waypoint: a lead-in that passes the line elsewhere first is not the path)
    side0 = _line_side(x, y, plan, first)
    j = i0
    while j <= i1 and legs[j] == 1 and side0[j] < 0.0:
        out[j] = False
        j += 1
    j = i0 - 1
    while (j >= 0 and legs[j] == 0 and side0[j] >= 0.0
           and math.hypot(float(x[j]) - first.x_m, float(y[j]) - first.y_m) <= plan.turn_radius_m):
        out[j] = True
        j -= 1
    # end: add the samples after the report until the last waypoint's line is crossed, or, where
    # the report came after the line, drop the last leg's samples already past it (after the window)
    side1 = _line_side(x, y, plan, last)
    j = i1 + 1
    while j < x.size and legs[j] == len(path) and side1[j] < 0.0:
        out[j] = True
        j += 1
    j = i1
    while j > i0 and legs[j] == len(path) - 1 and side1[j] >= 0.0:
        out[j] = False
        j -= 1
    return out


def window_edges(x: np.ndarray, y: np.ndarray, psi: np.ndarray, t: np.ndarray, in_win: np.ndarray,
                 plan: ReplayPlan) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The poses where the track crosses the window's lines, between the samples either side.

    Parameters
    ----------
    x, y : numpy.ndarray
        Sample positions East/North of the plan's origin [m].
    psi : numpy.ndarray
        Sample headings [rad].
    t : numpy.ndarray
        Sample times [s].
    in_win : numpy.ndarray of bool
        The planned window (:func:`path_cross_track`, cut at the lines).

    Returns
    -------
    start, end : numpy.ndarray ``(x, y, psi, t)`` or None
        Linearly interpolated (heading the short way round) where the line through the first
        (last) path waypoint is crossed between the sample before (after) the window and its first
        (last) sample; ``None`` where the window does not end at that line (the log begins or ends
        in it, or the legs changed first).
    """
    path = plan.path_waypoints
    pos = np.flatnonzero(in_win)
    if len(path) < 2 or pos.size == 0:
        return None, None

    def cross(a: int, sa: float, sb: float) -> np.ndarray:
        """The pose where the side goes from ``sa`` < 0 (sample ``a``) to ``sb`` >= 0 (``a + 1``)."""
        f = -sa / (sb - sa)
        dpsi = (float(psi[a + 1]) - float(psi[a]) + math.pi) % (2.0 * math.pi) - math.pi
        return np.array([x[a] + f * (x[a + 1] - x[a]), y[a] + f * (y[a + 1] - y[a]), float(psi[a]) + f * dpsi,
                         t[a] + f * (t[a + 1] - t[a])])

    i0, i1 = int(pos[0]), int(pos[-1])
    lo, hi = max(i0 - 1, 0), min(i1 + 1, x.size - 1)
    s0 = _line_side(x[lo:hi + 1], y[lo:hi + 1], plan, path[0])
    s1 = _line_side(x[lo:hi + 1], y[lo:hi + 1], plan, path[-1])
    up0 = np.flatnonzero((s0[:-1] < 0.0) & (s0[1:] >= 0.0))  # crossings of each line, forwards
    up1 = np.flatnonzero((s1[:-1] < 0.0) & (s1[1:] >= 0.0))
    # the first crossing of the start line and the last of the end line: the window's own ends
    start = cross(lo + int(up0[0]), float(s0[up0[0]]), float(s0[up0[0] + 1])) if up0.size else None
    end = cross(lo + int(up1[-1]), float(s1[up1[-1]]), float(s1[up1[-1] + 1])) if up1.size else None
    return start, end


def between_samples(poses: np.ndarray, t: np.ndarray, max_gap_s: float) -> tuple[np.ndarray, np.ndarray]:
    """The poses with the track between consecutive ones filled in.

    Parameters
    ----------
    poses : numpy.ndarray, shape (n, 3)
        ``x, y`` [m] and heading [rad], in time order.
    t : numpy.ndarray
        Their times [s].
    max_gap_s : float
        Consecutive poses further apart in time than this [s] are not joined (a telemetry gap).

    Returns
    -------
    poses, t : numpy.ndarray
        The poses and times with, between every two consecutive poses no more than ``max_gap_s``
        apart, poses interpolated linearly (heading the short way round) at most
        :data:`BETWEEN_SAMPLES_M` and :data:`BETWEEN_SAMPLES_DEG` apart (at most
        :data:`MAX_POSES_BETWEEN` per interval); the given poses are kept.
    """
    if poses.shape[0] < 2:
        return poses, t
    step = np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))
    dpsi = (np.diff(poses[:, 2]) + math.pi) % (2.0 * math.pi) - math.pi
    k = np.maximum(np.ceil(step / BETWEEN_SAMPLES_M), np.ceil(np.abs(np.degrees(dpsi)) / BETWEEN_SAMPLES_DEG))
    k = np.where(np.diff(t) <= max_gap_s, np.clip(np.nan_to_num(k, nan=1.0), 1, MAX_POSES_BETWEEN), 1)
    k = k.astype(np.int64)
    seg = np.repeat(np.arange(k.size), k)  # the interval of each output pose after the first
    f = (np.arange(seg.size) - np.repeat(np.cumsum(k) - k, k) + 1) / np.repeat(k, k)
    a = poses[seg]
    out = np.column_stack([a[:, 0] + f * (poses[seg + 1, 0] - a[:, 0]), a[:, 1] + f * (poses[seg + 1, 1] - a[:, 1]),
                           a[:, 2] + f * dpsi[seg]])
    end = f == 1.0
    out[end] = poses[seg[end] + 1]  # the given poses exactly
    ts = t[seg] + f * (t[seg + 1] - t[seg])
    ts[end] = t[seg[end] + 1]
    return np.vstack([poses[:1], out]), np.concatenate([t[:1], ts])


def path_cross_track(track: Track, plan: ReplayPlan, x: np.ndarray, y: np.ndarray, t_rel: np.ndarray,
                     warnings: list[str]) -> tuple[np.ndarray, np.ndarray, PathWindow]:
    """Cross-track distance [m] of the samples flown on the planned path (module docstring).

    Returns
    -------
    d : numpy.ndarray
        Distance of each sample in the window to the planned path [m].
    in_window : numpy.ndarray of bool
        Which samples are in the window (length ``track.n_samples``).
    window : PathWindow
        The window as stated in the report.
    """
    n = track.n_samples
    line, cum = plan.path_xy_m, plan.path_cum_m
    path = plan.path_waypoints
    legs, method = (active_legs(track, path) if len(path) >= 2
                    else (np.zeros(n, dtype=np.int64), "none"))
    in_win = (legs >= 1) & (legs <= len(path) - 1)
    if method != "none" and in_win.any():
        in_win = _at_the_lines(in_win, legs, x, y, plan, path)
    if method != "none" and not in_win.any():
        warnings.append("the log never shows the planned path being flown (MISSION_CURRENT / "
                        "MISSION_ITEM_REACHED never past its first waypoint): no cross-track")
    if method != "none":
        d = np.empty(int(np.sum(in_win)))
        pos = np.flatnonzero(in_win)
        # before the start waypoint's report but past its line: the first leg; past the last
        # waypoint, before its line: the last leg
        lv = np.clip(legs[in_win], 1, len(path) - 1)
        pad = LEG_SLACK_R * plan.turn_radius_m if plan.kind != "waypoints" else 0.0
        for leg in np.unique(lv):
            sel = lv == leg
            w_lo = path[max(int(leg) - 2, 0)]
            w_hi = path[int(leg)]
            # dense (track-following) waypoints are passed off the path: a little slack each side
            piece = sub_polyline(line, cum, float(w_lo.path_s_m) - pad,  # type: ignore[arg-type]
                                 float(w_hi.path_s_m) + pad)  # type: ignore[arg-type]
            d[sel] = distance_to_polyline(x[pos[sel]], y[pos[sel]], piece)
        when = track.reached_index()
        first, last = path[0], path[-1]
        done = last.seq in when or bool(np.any(legs >= len(path)))
        win = PathWindow(method, first.seq, last.seq, first.role, last.role,
                         float(t_rel[pos[0]]) if pos.size else None,
                         float(t_rel[pos[-1]]) if pos.size else None, done)
        if pos.size and not win.complete:
            warnings.append(f"the log ends before the last path waypoint (seq {last.seq}) was reached: "
                            "cross-track and flown length cover the part of the path flown")
        return d, in_win, win
    # neither MISSION_CURRENT nor MISSION_ITEM_REACHED: closest approach to the path's ends
    start, end = line[0], line[-1]
    i0 = int(np.argmin(np.hypot(x - start[0], y - start[1])))
    i1 = i0 + int(np.argmin(np.hypot(x[i0:] - end[0], y[i0:] - end[1]))) + 1
    in_win = np.zeros(n, dtype=bool)
    in_win[i0:i1] = True
    warnings.append("no MISSION_CURRENT or MISSION_ITEM_REACHED in the log: cross-track window found by "
                    "closest approach to the path's start and end, distance to the nearest point of "
                    "the whole path (a path that crosses itself is measured too kindly)")
    first_w = path[0] if path else None
    last_w = path[-1] if path else None
    win = PathWindow("closest approach", first_w.seq if first_w else None, last_w.seq if last_w else None,
                     first_w.role if first_w else None, last_w.role if last_w else None,
                     float(t_rel[i0]), float(t_rel[i1 - 1]), False)
    return distance_to_polyline(x[i0:i1], y[i0:i1], line), in_win, win


def replay(track: Track, plan: ReplayPlan) -> ReplayReport:
    """Check ``track`` against ``plan`` (see the module docstring).

    Parameters
    ----------
    track : Track
        Telemetry (from :func:`lrta_mav.telemetry.tlog.read_tlog`).
    plan : ReplayPlan
        The plan (from :func:`lrta_mav.replay.plan.load_plan`).

    Returns
    -------
    ReplayReport
    """
    warnings = list(track.warnings)
    lt = local_track(track, plan.frame)
    x, y, psi, t_rel = lt.x_m, lt.y_m, lt.heading_rad, lt.t_s
    dt = np.diff(t_rel, append=t_rel[-1])
    sample_s = float(np.median(np.diff(t_rel))) if track.n_samples > 1 else 0.0  # the telemetry's interval
    if track.n_samples > 1:
        dt[-1] = sample_s
    # the planned window (from leaving the start waypoint to reaching the last path waypoint)
    d, in_win, win = path_cross_track(track, plan, x, y, t_rel, warnings)
    score = in_win.copy()
    edges = np.empty((0, 4))
    if not score.any():
        score[:] = True
        if plan.targets:
            warnings.append("no planned window in the log: targets and roll scored over the whole log")
    elif win.method != "closest approach":
        start, end = window_edges(x, y, psi, t_rel, in_win, plan)
        edges = np.array([e for e in (start, end) if e is not None]).reshape(-1, 4)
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
        # the window's samples with its edges at the lines, in time order, and the track between
        t_sc = np.concatenate([t_rel[score], edges[:, 3]])
        order = np.argsort(t_sc, kind="stable")
        p_sc, t_sc = np.vstack([poses[score], edges[:, :3]])[order], t_sc[order]
        p_sc, t_sc = between_samples(p_sc, t_sc, MAX_GAP_INTERVALS * sample_s)
        outside = ~score
        for j, tgt in enumerate(plan.targets):
            cov = target_coverage(p_sc, t_sc, (tgt.x_m, tgt.y_m), plan.footprint_length_m,
                                  plan.footprint_width_m, plan.turn_radius_m)
            in_j = inside[j] & score
            first = cov.first_seen_along_m  # the first window pose (edges included) that senses it
            seen = first is not None
            out_j = inside[j] & outside
            out_margin = None
            if outside.any():
                out_margin = float(target_coverage(poses[outside], None, (tgt.x_m, tgt.y_m),
                                                   plan.footprint_length_m, plan.footprint_width_m,
                                                   plan.turn_radius_m).margin_m)
            results.append(TargetResult(tgt.name, seen, first, float(np.sum(dt[in_j])),
                                        float(cov.margin_m),
                                        float(np.min(np.hypot(x[score] - tgt.x_m, y[score] - tgt.y_m))),
                                        bool(out_j.any()), out_margin))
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
    on_path = {w.seq for w in plan.path_waypoints}
    far = [w for w in wres if w.reached_dist_m is not None and w.reached_dist_m > MISMATCH_M and w.seq in on_path]
    if far:
        warnings.append(f"{len(far)} waypoint(s) reported reached more than {MISMATCH_M:g} m away from the "
                        f"planned position (seq {', '.join(str(w.seq) for w in far[:5])}"
                        f"{', ...' if len(far) > 5 else ''}): is this log a flight of this plan?")
    # cross-track and length over the path window
    if d.size:
        rms, p95, mx = float(np.sqrt(np.mean(d * d))), float(np.percentile(d, 95)), float(np.max(d))
    else:
        rms = p95 = mx = math.nan
    both = in_win[:-1] & in_win[1:]
    flown = float(np.sum(np.hypot(np.diff(x), np.diff(y))[both]))
    back = 0
    for (_k0, _t0, s0), (_k1, _t1, s1) in zip(track.mission_current[:-1], track.mission_current[1:],
                                              strict=True):
        if s1 < s0:
            back += 1
    if back:
        warnings.append(f"MISSION_CURRENT went backwards {back} time(s)")
    roll_all = float(np.degrees(np.max(np.abs(track.att_roll_rad)))) if track.att_roll_rad.size else math.nan
    roll = roll_all
    roll_before = roll_after = math.nan
    if track.att_roll_rad.size and in_win.any():
        pos = np.flatnonzero(in_win)
        k0, k1 = int(track.idx[pos[0]]), int(track.idx[pos[-1]])
        sel = (track.att_idx >= k0) & (track.att_idx <= k1)
        roll = float(np.degrees(np.max(np.abs(track.att_roll_rad[sel])))) if sel.any() else math.nan
        # take-off, approach and lead-in before the window; exit, return, RTL or loiter after it
        bef, aft = track.att_idx < k0, track.att_idx > k1
        roll_before = float(np.degrees(np.max(np.abs(track.att_roll_rad[bef])))) if bef.any() else math.nan
        roll_after = float(np.degrees(np.max(np.abs(track.att_roll_rad[aft])))) if aft.any() else math.nan
    path = plan.path_waypoints
    planned = (float(path[-1].path_s_m) - float(path[0].path_s_m)  # type: ignore[arg-type]
               if len(path) >= 2 else plan.planned_length_m)
    return ReplayReport(plan.name, plan.kind, track.source, track.n_samples, float(t_rel[-1] - t_rel[0]),
                        tuple(results), tuple(wres), int(d.size), rms, p95, mx, flown,
                        planned, roll, back, tuple(warnings), win, bool(far), roll_all,
                        estimate_wind(track, in_win if in_win.any() else None),
                        max_roll_before_deg=roll_before, max_roll_after_deg=roll_after)
