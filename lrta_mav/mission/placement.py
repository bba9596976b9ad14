"""Waypoints placed so that the track the autopilot flies follows the planned path.

ArduPlane's L1 guidance does not fly the waypoint polyline: round waypoints on an arc of radius
``R`` it flies a wider circle (``r (r - R) = L1^2 / 2``), it starts a turn early and overshoots
its exit. Instead of keeping the arcs wide enough for that not to matter (the ``2.13 L1``
guidance floor), this module moves the waypoints until the flight model - calibrated on
ArduPlane SITL flights, docs/FLIGHT_MODEL.md - flies the planned path (a form of iterative
learning control, the "hidden turning points" idea of Silverberg & Xu 2019 done numerically):

1. *Stations.* Every waypoint of the planned path sits at a distance ``s`` along it (arc
   waypoints every few degrees, the nodes, and extra hidden points on straight runs near each
   arc's entry and exit and every ``L1`` along long straights, where the track needs steering).
2. *Fly.* The mission is flown in the flight model with the autopilot's settings and wind.
3. *Measure.* Every track sample inside the planned window (from leaving the start waypoint to
   the last path waypoint) is projected on the planned path in flight order, giving its
   station and signed offset (positive = right of the path).
4. *Move.* Each waypoint is moved along the path's normal at its station by ``-gain`` times the
   mean offset of the track near that station (``offset_window_m``).
5. Repeat until the largest offset is within the tolerance, ``max_iterations``, or a stall
   (:data:`STALL_FLIGHTS` flights in a row without a better track, or :data:`MAX_TAKEBACKS`
   steps taken back).

The result is the set of waypoints with the smallest largest offset seen, and that offset.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from lrta_mav.guidance import L1_FACTOR
from lrta_mav.items import MissionItem
from lrta_mav.sim.config import SimConfig
from lrta_mav.sim.run import FlightLog, simulate
from lrta_mav.telemetry.resample import resample_by_distance
from lrta_mav.waypoints import ROLE_ARC, Waypoint, acceptance_radii_m, turn_angles_deg

#: Role of a hidden steering point on a straight run (not a tree node, not on an arc).
ROLE_STEER = "steer"
#: A steering point is added only this far (in L1) from every other waypoint along the path:
#: two waypoints a few metres apart make a leg of arbitrary direction, and ArduPlane SITL looped
#: back over such a pair (eight_targets, tight: waypoints 2 m apart, passed 136 m away).
STEER_MIN_GAP_L1 = 0.25


#: :func:`place_waypoints` gives up after this many flights in a row without a better track, or
#: after :data:`MAX_TAKEBACKS` take-backs at half the gain: such a placement has hit a
#: discontinuity (a moved waypoint makes the autopilot cut a corner or loop). On camera_survey
#: these attempts flew all 26 flights, alternating between the same two tracks (8.5 and 41.7 m),
#: and took most of the planning time; a placement that converges, even slowly, improves on
#: every flight.
STALL_FLIGHTS = 6
#: See :data:`STALL_FLIGHTS`.
MAX_TAKEBACKS = 4


@dataclass(frozen=True)
class PathGeometry:
    """The planned path resampled at 1 m: points, stations and unit right normals."""

    xy: np.ndarray
    s: np.ndarray
    normal: np.ndarray

    @classmethod
    def from_polyline(cls, line: np.ndarray, step_m: float = 1.0) -> PathGeometry:
        xy = resample_by_distance(line[:, 0], line[:, 1], step_m)
        d = np.diff(xy, axis=0)
        s = np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])
        t = np.vstack([d, d[-1:]])
        t = t / np.maximum(np.hypot(t[:, 0], t[:, 1]), 1e-12)[:, None]
        normal = np.column_stack([t[:, 1], -t[:, 0]])  # tangent turned 90 deg clockwise: the right
        return cls(xy, s, normal)

    @property
    def length_m(self) -> float:
        return float(self.s[-1])

    def point(self, s_m: float) -> tuple[np.ndarray, np.ndarray]:
        """Position and right normal at station ``s_m``."""
        k = int(np.clip(np.searchsorted(self.s, s_m), 0, self.s.size - 1))
        return self.xy[k], self.normal[k]

    def project(self, x: np.ndarray, y: np.ndarray, ahead_m: float = 400.0) -> tuple[np.ndarray, np.ndarray]:
        """Station and signed offset of each sample, in flight order (never far back).

        Each sample is matched to the nearest path point between 20 m behind the previous
        sample's station and ``ahead_m`` ahead of it, so a path that crosses itself is matched
        on the branch being flown.
        """
        n = x.size
        st = np.empty(n)
        off = np.empty(n)
        k_prev = 0
        back = 20
        for j in range(n):
            lo = max(0, k_prev - back)
            hi = min(self.s.size, k_prev + int(ahead_m) + 1)
            dx = x[j] - self.xy[lo:hi, 0]
            dy = y[j] - self.xy[lo:hi, 1]
            k = lo + int(np.argmin(dx * dx + dy * dy))
            st[j] = self.s[k]
            off[j] = (x[j] - self.xy[k, 0]) * self.normal[k, 0] + (y[j] - self.xy[k, 1]) * self.normal[k, 1]
            k_prev = k
        return st, off


@dataclass(frozen=True)
class TrackCheck:
    """How the flight model's track followed the planned path.

    Attributes
    ----------
    max_offset_m : float
        Largest |offset| of a track sample in the planned window [m].
    rms_offset_m : float
        RMS offset in the window [m].
    start_heading_error_deg : float
        Vehicle heading (body yaw) minus the planned (air) heading at the start [deg].
    max_roll_deg : float
        Largest bank in the window [deg].
    max_roll_outside_deg : float
        Largest bank outside the window (take-off, lead-in, exit, RTL) [deg].
    flown_length_m : float
        Track length in the window [m].
    samples : int
        Samples in the window.
    iterations : int
        Placement iterations flown (0 = checked only).
    saturated_s : float
        Longest time in the window with the bank within 1 deg of its limit [s] (no headroom left:
        ArduPlane SITL looped where the model held the limit for 5 s in a 10 m/s wind).
    """

    max_offset_m: float
    rms_offset_m: float
    start_heading_error_deg: float
    max_roll_deg: float
    max_roll_outside_deg: float
    flown_length_m: float
    samples: int
    iterations: int = 0
    saturated_s: float = 0.0


def _window(log: FlightLog, start_seq: int, end_seq: int) -> tuple[int, int]:
    """Sample indices [i0, i1) from reaching ``start_seq`` to reaching ``end_seq``."""
    t = np.array([s.t_s for s in log.samples])
    t0 = next((ev.t_s for ev in log.events if ev.kind == "reached" and ev.seq == start_seq), None)
    t1 = next((ev.t_s for ev in log.events if ev.kind == "reached" and ev.seq == end_seq), None)
    i0 = 0 if t0 is None else int(np.searchsorted(t, t0))
    i1 = t.size if t1 is None else int(np.searchsorted(t, t1, side="right"))
    return i0, max(i0, i1)


def window_poses(log: FlightLog, start_seq: int, end_seq: int, shift: tuple[float, float] = (0.0, 0.0)
                 ) -> np.ndarray:
    """East, North [m] (plus ``shift``: home in the path's frame) and heading [rad] of the samples
    from reaching ``start_seq`` to ``end_seq``."""
    i0, i1 = _window(log, start_seq, end_seq)
    return np.array([(s.east_m + shift[0], s.north_m + shift[1], s.yaw_rad) for s in log.samples[i0:i1]],
                    dtype=np.float64).reshape(-1, 3)


def check_track(log: FlightLog, geom: PathGeometry, start_seq: int, end_seq: int,
                start_heading_rad: float, iterations: int = 0, measure_from_m: float = 0.0,
                shift: tuple[float, float] = (0.0, 0.0), measure_to_m: float = math.inf,
                roll_limit_deg: float = math.inf) -> tuple[TrackCheck, np.ndarray, np.ndarray]:
    """Measure a flown log against the planned path (see :class:`TrackCheck`).

    ``shift`` is home (the flight model's origin) in the path's frame [m].
    The window runs from reaching ``start_seq`` to reaching ``end_seq``; the offsets of samples
    at stations below ``measure_from_m`` or above ``measure_to_m`` steer the placement but do not
    count in the check.
    Returns the check and the stations and offsets of the window's samples [m].
    """
    i0, i1 = _window(log, start_seq, end_seq)
    smp = log.samples[i0:i1]
    x = np.array([s.east_m for s in smp]) + shift[0]
    y = np.array([s.north_m for s in smp]) + shift[1]
    roll = np.degrees(np.abs(np.array([s.roll_rad for s in log.samples])))
    if x.size == 0:
        return (TrackCheck(math.inf, math.inf, math.inf, math.nan, float(np.max(roll)), 0.0, 0, iterations),
                np.zeros(0), np.zeros(0))
    st, off = geom.project(x, y)
    counted = (st >= measure_from_m) & (st <= measure_to_m)
    if not counted.any():
        counted[:] = True
    j0 = int(np.argmax(counted))
    j1 = int(counted.size - np.argmax(counted[::-1]))  # one past the last counted sample
    s0 = smp[j0]
    course = math.degrees(math.remainder(s0.yaw_rad - start_heading_rad, 2.0 * math.pi))
    inside = np.zeros(roll.size, dtype=bool)
    inside[i0 + j0:i0 + j1] = True
    oc = off[counted]
    sat = roll[inside] >= roll_limit_deg - 1.0
    run = longest = 0
    for v in sat:
        run = run + 1 if v else 0
        longest = max(longest, run)
    dt = (log.samples[-1].t_s - log.samples[0].t_s) / max(len(log.samples) - 1, 1)
    chk = TrackCheck(float(np.max(np.abs(oc))), float(np.sqrt(np.mean(oc * oc))), course,
                     float(np.max(roll[inside])), float(np.max(roll[~inside])) if (~inside).any() else 0.0,
                     float(np.sum(np.hypot(np.diff(x[j0:j1]), np.diff(y[j0:j1])))), int(oc.size), iterations,
                     longest * dt)
    return chk, st, off


@dataclass(frozen=True)
class Placement:
    """Track-following waypoints and how well the flight model followed the path with them."""

    waypoints: tuple[Waypoint, ...]
    check: TrackCheck
    history_max_offset_m: tuple[float, ...]
    track_poses: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))


def place_waypoints(waypoints: Sequence[Waypoint], stations_m: Sequence[float | None], geom: PathGeometry,
                    items_of: Callable[[tuple[Waypoint, ...]], tuple[tuple[MissionItem, ...], tuple[int, ...]]],
                    config: SimConfig, *, start_heading_rad: float, l1_m: float, acceptance_cap_m: float,
                    tolerance_m: float, max_iterations: int = 25, gain: float = 0.6,
                    offset_window_m: float | None = None, measure_from_m: float = 0.0,
                    start_index: int | None = None, max_offset_m: float = math.inf,
                    initial_offsets_m: np.ndarray | None = None,
                    frame: Any = None, window_shift_m: float | np.ndarray = 0.0,
                    max_slope: float = 0.6,
                    measure_to_m: float = math.inf, end_index: int | None = None,
                    deadline: float | None = None) -> Placement:
    """Move the path's waypoints until the flight model's track follows ``geom`` (module docstring).

    Parameters
    ----------
    waypoints : sequence of Waypoint
        The initial waypoints (on the planned path), lead-in and exit included.
    stations_m : sequence of float or None
        Station of each waypoint along ``geom`` [m]; ``None`` = not moved (lead-in, exit).
    geom : PathGeometry
        The planned path.
    items_of : callable
        ``waypoints -> (mission items, seq of each waypoint)``.
    config : SimConfig
        The flight model flying the mission (autopilot settings, wind).
    start_heading_rad : float
        Planned heading at the start [rad].
    l1_m : float
        L1 distance [m] (acceptance radii).
    acceptance_cap_m : float
        Largest acceptance radius [m].
    tolerance_m : float
        Stop when the largest offset is within this [m].
    max_iterations : int
        Most flights.
    deadline : float, optional
        ``time.monotonic()`` after which no further flight starts (the best set so far is kept;
        the planning's overall time budget).
    gain : float
        Fraction of the measured offset corrected per iteration.
    offset_window_m : float, optional
        Half-width of the station window averaged per waypoint [m] (default: half the distance
        to the neighbouring movable waypoints, at least 2 m).
    measure_from_m : float
        Station from which the offsets count in the check (the start waypoint's) [m].
    start_index : int, optional
        Index of the start waypoint in ``waypoints`` (the check's window starts when it is
        reached; default the first movable waypoint).
    max_offset_m : float
        No waypoint is moved further than this from the path [m].
    initial_offsets_m : numpy.ndarray, optional
        Offsets of the movable waypoints to start from [m] (positive: right of the path).
    frame : LocalFrame, optional
        The path's tangent plane (the flight model flies about the mission's home, or its first
        positioned item when it has no home item); ``None`` = the model's own frame.
    window_shift_m : float or numpy.ndarray
        The offsets averaged for a waypoint are those this far before its station [m] (the
        track approaching a waypoint is steered by the leg that ends there); one value, or one
        per movable waypoint.
    max_slope : float
        Neighbouring waypoints' offsets differ by at most this much per metre of station
        between them [-]: no leg turns more than ``atan(max_slope)`` from the path, and moved
        waypoints never bunch up into legs of a few metres (which made ArduPlane SITL loop).
    measure_to_m : float
        Station up to which the offsets count in the check (the last node's) [m].
    end_index : int, optional
        Index of the last path waypoint in ``waypoints`` (the kept track poses end when it is
        reached; default the last movable waypoint).

    A step that makes the largest offset 20 % worse than the best so far is taken back and
    tried at half the gain (a moved waypoint can make the autopilot cut or loop).
    """
    wps = list(waypoints)
    movable = [i for i, s in enumerate(stations_m) if s is not None]
    st_w = np.array([stations_m[i] for i in movable], dtype=np.float64)
    base = [geom.point(float(s)) for s in st_w]
    offs = np.zeros(len(movable)) if initial_offsets_m is None else \
        _slope_limited(np.clip(np.asarray(initial_offsets_m, dtype=np.float64), -max_offset_m, max_offset_m),
                       st_w, max_slope)
    if offset_window_m is None:
        gaps = np.diff(st_w) if st_w.size > 1 else np.array([10.0])
        left = np.concatenate([[gaps[0] if gaps.size else 10.0], gaps])
        right = np.concatenate([gaps, [gaps[-1] if gaps.size else 10.0]])
        half = np.maximum(0.5 * np.minimum(left, right), 2.0)
    else:
        half = np.full(st_w.size, offset_window_m)
    best: Placement | None = None
    history: list[float] = []

    def build(o: np.ndarray) -> tuple[Waypoint, ...]:
        out = list(wps)
        for j, i in enumerate(movable):
            p, n = base[j]
            out[i] = replace(out[i], x_m=float(p[0] + o[j] * n[0]), y_m=float(p[1] + o[j] * n[1]))
        xy = [(w.x_m, w.y_m) for w in out]
        acc = acceptance_radii_m(xy, l1_m, acceptance_cap_m)
        turns = turn_angles_deg(xy)
        return tuple(replace(w, acceptance_radius_m=a, turn_deg=t) for w, a, t in zip(out, acc, turns, strict=True))

    best_offs = offs.copy()
    best_step = np.zeros_like(offs)
    g = gain
    since = 0  # flights since the last new best
    takebacks = 0
    for it in range(max_iterations + 1):
        cur = build(offs)
        items, seqs = items_of(cur)
        log = simulate(items, config, source="track placement")
        home_shift_m = (0.0, 0.0)
        if frame is not None:
            hx, hy = frame.to_local(log.home.lat_deg, log.home.lon_deg)
            home_shift_m = (float(hx), float(hy))
        chk, st, off = check_track(log, geom, seqs[movable[0]], seqs[movable[-1]], start_heading_rad, it,
                                   measure_from_m, home_shift_m, measure_to_m, config.guidance.roll_limit_deg)
        history.append(chk.max_offset_m)
        improved = best is None or chk.max_offset_m < best.check.max_offset_m
        since = 0 if improved else since + 1
        if improved:
            first = movable[0] if start_index is None else start_index
            last = movable[-1] if end_index is None else end_index
            best = Placement(cur, chk, (), window_poses(log, seqs[first], seqs[last], home_shift_m))
            best_offs = offs.copy()
        if chk.max_offset_m <= tolerance_m or it == max_iterations or st.size == 0 or since >= STALL_FLIGHTS \
                or takebacks >= MAX_TAKEBACKS or (deadline is not None and time.monotonic() >= deadline):
            break
        if not improved and chk.max_offset_m > 1.2 * best.check.max_offset_m:  # type: ignore[union-attr]
            # a step too far (a waypoint now cut or looped): back to the best, half the step
            g *= 0.5
            takebacks += 1
            offs = best_offs + g / gain * best_step
            continue
        # mean track offset near each movable waypoint's station
        order = np.argsort(st, kind="stable")
        st_s, off_s = st[order], off[order]
        csum = np.concatenate([[0.0], np.cumsum(off_s)])
        lo = np.searchsorted(st_s, st_w - half - window_shift_m, side="left")
        hi = np.searchsorted(st_s, st_w + half - window_shift_m, side="right")
        cnt = hi - lo
        mean = np.where(cnt > 0, (csum[hi] - csum[lo]) / np.maximum(cnt, 1), 0.0)
        if np.any(cnt == 0):  # no sample near a station: interpolate from the neighbours
            mean = np.where(cnt > 0, mean, np.interp(st_w, st_s, off_s))
        step = -g * mean
        if improved:
            best_step = -gain * mean
        offs = _slope_limited(np.clip(offs + step, -max_offset_m, max_offset_m), st_w, max_slope)
    assert best is not None
    return Placement(best.waypoints, best.check, tuple(history), best.track_poses)


def _course_speed(geom: PathGeometry, airspeed_m_s: float, wind_en_m_s: tuple[float, float]
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations (segment starts), ground course [rad, unwrapped] and ground speed [m/s] along the path."""
    d = np.diff(geom.xy, axis=0)
    ang = np.unwrap(np.arctan2(d[:, 0], d[:, 1]))  # ground course, clockwise from North
    we, wn = wind_en_m_s
    te, tn = np.sin(ang), np.cos(ang)
    along = we * te + wn * tn
    cross = we * tn - wn * te
    vg = along + np.sqrt(np.maximum(airspeed_m_s ** 2 - cross ** 2, 1.0))
    return geom.s[:-1], ang, vg


def local_l1_m(geom: PathGeometry, stations_m: np.ndarray, *, airspeed_m_s: float,
               wind_en_m_s: tuple[float, float], navl1_period_s: float, navl1_damping: float) -> np.ndarray:
    """ArduPlane's L1 distance at each station, from the ground speed the path's course gives in
    the wind (airspeed along the air heading plus the wind) [m]."""
    s_mid, _ang, vg = _course_speed(geom, airspeed_m_s, wind_en_m_s)
    return np.interp(stations_m, s_mid, L1_FACTOR * navl1_damping * navl1_period_s * vg)


def feedforward_offsets_m(geom: PathGeometry, stations_m: np.ndarray, *, airspeed_m_s: float,
                          wind_en_m_s: tuple[float, float], navl1_period_s: float, navl1_damping: float,
                          smooth_m: float = 10.0) -> np.ndarray:
    """First guess of each waypoint's offset from the path: the L1 law's inverse on an arc [m].

    Round waypoints on a circle of radius ``R'`` ArduPlane's L1 law (gain ``K = 4 NAVL1_DAMPING^2``)
    flies radius ``r`` with ``r (r - R') = L1^2 / K``; to fly the path's local radius ``r = 1 / kappa``
    the waypoints go ``L1^2 kappa / K`` to the inside of the turn, with the L1 distance of the local
    ground speed (airspeed and wind along the path's ground course). ``kappa`` is smoothed over
    ``smooth_m``. Positive = right of the path.
    """
    s_mid, ang, vg = _course_speed(geom, airspeed_m_s, wind_en_m_s)
    ds = np.maximum(np.diff(geom.s), 1e-9)
    kap = np.concatenate([[0.0], np.diff(ang) / ds[1:]])  # > 0: turning right
    n = max(1, int(round(smooth_m / max(float(np.median(ds)), 1e-3))))
    if n > 1:
        kap = np.convolve(kap, np.ones(n) / n, mode="same")
    l1 = L1_FACTOR * navl1_damping * navl1_period_s * vg
    return np.interp(stations_m, s_mid, l1 * l1 * kap / (4.0 * navl1_damping ** 2))


def _slope_limited(offs: np.ndarray, st: np.ndarray, slope: float) -> np.ndarray:
    """``offs`` changed as little as needed so that ``|o[i] - o[i-1]| <= slope * (s[i] - s[i-1])``."""
    o = offs.copy()
    gap = np.diff(st) * slope
    for i in range(1, o.size):  # forward then backward pass: both neighbours' bounds hold
        o[i] = min(max(o[i], o[i - 1] - gap[i - 1]), o[i - 1] + gap[i - 1])
    for i in range(o.size - 2, -1, -1):
        o[i] = min(max(o[i], o[i + 1] - gap[i]), o[i + 1] + gap[i])
    return o


def steer_stations(run_bounds: Sequence[tuple[float, float, bool]], l1_m: float) -> list[float]:
    """Stations of hidden steering points on straight runs [m].

    ``run_bounds`` are ``(s_start, s_end, is_straight)`` of the path's runs; every straight run
    gets points ``L1/4`` and ``L1/2`` inside each end that touches an arc, and one every ``L1``
    in between, so the track can be steered into and out of every arc.
    """
    out: list[float] = []
    for i, (a, b, straight) in enumerate(run_bounds):
        if not straight or b - a < 1.0:
            continue
        pts: list[float] = []
        prev_arc = i > 0 and not run_bounds[i - 1][2]
        next_arc = i + 1 < len(run_bounds) and not run_bounds[i + 1][2]
        for f in (0.25, 0.5):
            if prev_arc:
                pts.append(a + f * l1_m)
            if next_arc:
                pts.append(b - f * l1_m)
        k = 1
        while a + k * l1_m < b - 0.5 * l1_m:
            pts.append(a + k * l1_m)
            k += 1
        out.extend(p for p in pts if a + 2.0 < p < b - 2.0)
    return sorted(set(round(p, 3) for p in out))


__all__ = ["ROLE_ARC", "ROLE_STEER", "PathGeometry", "Placement", "TrackCheck", "check_track",
           "feedforward_offsets_m", "local_l1_m", "place_waypoints", "steer_stations"]


def dubins_points(path: Any, spacing_rad: float) -> list[tuple[float, float]]:
    """Waypoint positions along a Dubins path (start excluded): arcs every ``spacing_rad`` or
    less, straights by their ends [m]."""
    out: list[tuple[float, float]] = []
    s = 0.0
    r = path.turn_radius
    for letter, seg in zip(path.word, path.segments, strict=True):
        if seg * r < 1e-6:
            continue
        if letter == "S":
            s += seg * r
            x, y, _p = path.pose_at(s)
            out.append((x, y))
            continue
        n = max(1, math.ceil(seg / spacing_rad - 1e-9))
        for j in range(1, n + 1):
            x, y, _p = path.pose_at(s + seg * r * j / n)
            out.append((x, y))
        s += seg * r
    return out


def gentle_radius_m(speed_m_s: float, bank_limit_deg: float, turn_efficiency: float,
                    bank_fraction: float) -> float:
    """Radius of a ground circle flown at ``speed_m_s`` (the largest ground speed) with
    ``bank_fraction`` of the bank limit, for an airframe turning at ``turn_efficiency`` of the
    coordinated rate: ``V^2 / (eta g tan(fraction x limit))`` [m]."""
    from lrta_mav.guidance import bank_limited_radius_m

    return bank_limited_radius_m(speed_m_s, bank_fraction * bank_limit_deg) / turn_efficiency


def return_to_circle(exit_pose: tuple[float, float, float], centre: tuple[float, float], circle_m: float,
                     radius_m: float, straight_m: float, directions: Sequence[int] = (1, -1),
                     samples: int = 72) -> tuple[Any, int, tuple[float, float]]:
    """The shortest way from ``exit_pose`` (x, y [m], course [rad] clockwise from North) onto the
    circle of ``circle_m`` round ``centre``: a Dubins path (turns of ``radius_m``) to a point
    ``straight_m`` before the circle on one of its tangents, then straight along the tangent onto
    it, in one of ``directions`` (+1 clockwise, -1 counter-clockwise) [m].

    An autopilot that then circles ``centre`` (ArduPlane's RTL, a loiter) starts on the circle,
    going its way, from a straight: no capture turn at the bank limit and no reversal of the
    bank. Returns the Dubins path, the direction and the entry point on the circle.
    """
    from lrta_mav.dubins import shortest_path

    best: tuple[float, Any, int, tuple[float, float]] | None = None
    for d in directions:
        for k in range(samples):
            th = 2.0 * math.pi * k / samples  # bearing of the entry point from the centre
            ex, ey = centre[0] + circle_m * math.sin(th), centre[1] + circle_m * math.cos(th)
            c = (th + d * 0.5 * math.pi) % (2.0 * math.pi)
            pose = (ex - straight_m * math.sin(c), ey - straight_m * math.cos(c), c)
            path = shortest_path(exit_pose, pose, radius_m)
            if best is None or path.length < best[0]:
                best = (path.length, path, d, (ex, ey))
    assert best is not None
    return best[1], best[2], best[3]


def approach_path(takeoff_end: tuple[float, float, float], lead_pose: tuple[float, float, float],
                  radius_m: float) -> Any:
    """The shortest Dubins path from the end of the take-off climb to the lead-in's start [m, rad]."""
    from lrta_mav.dubins import shortest_path

    return shortest_path(takeoff_end, lead_pose, radius_m)


def path_with_stations(poses_m: np.ndarray, moves: str, turn_radius_m: float, lead_in_m: float,
                       prefix: np.ndarray | None = None,
                       track_at: Callable[[float], tuple[float, float]] | None = None,
                       lead_course_rad: float | None = None, exit_xy: tuple[float, float] | None = None
                       ) -> tuple[np.ndarray, Callable[[float], float], Callable[[float], float],
                                  list[tuple[float, float, bool]]]:
    """The planned path preceded by the straight lead-in (and ``prefix``), as a fine polyline [m].

    Returns the polyline, the functions ``depth -> station`` and ``station -> depth`` [m]
    (station 0 = the polyline's first point; depth -1 at the lead-in's first point, below -1 on
    the prefix) and the runs ``(s_start, s_end, is_straight)`` (the prefix, as one curved run,
    then the lead-in, straight). ``track_at`` gives the ground track in wind
    (:func:`lrta_mav.waypoints.path_points`); ``lead_course_rad`` the lead-in's ground course
    (default the start heading; in wind the course the aircraft makes good with that heading).
    ``exit_xy`` continues the path straight to the exit waypoint (depth above the last node), so
    the track into the last node is steered and measured beyond it.
    """
    from lrta_mav.planner.tree import MOVE_S, encode_moves
    from lrta_mav.waypoints import path_points

    pts = path_points(poses_m, moves, turn_radius_m, math.radians(2.0), set(), track_at)
    x0, y0, psi0 = (float(v) for v in poses_m[0])
    c0 = psi0 if lead_course_rad is None else lead_course_rad
    lead = (x0 - lead_in_m * math.sin(c0), y0 - lead_in_m * math.cos(c0))
    line = np.array([lead, (x0, y0)] + [(p[0], p[1]) for p in pts], dtype=np.float64)
    depths = np.array([-1.0, 0.0] + [p[2] for p in pts], dtype=np.float64)
    if exit_xy is not None:
        line = np.vstack([line, np.array([exit_xy], dtype=np.float64)])
        depths = np.concatenate([depths, [depths[-1] + 1.0]])
    pre_len = 0.0
    if prefix is not None and prefix.shape[0] >= 2:
        dp = np.diff(prefix, axis=0)
        pre_len = float(np.sum(np.hypot(dp[:, 0], dp[:, 1])))
        line = np.vstack([prefix[:-1], line])
        depths = np.concatenate([np.linspace(-2.0, -1.0, prefix.shape[0])[:-1], depths])
    d = np.diff(line, axis=0)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])

    def station(depth: float) -> float:
        return float(np.interp(depth, depths, cum))

    def depth_of(s_m: float) -> float:
        return float(np.interp(s_m, cum, depths))

    codes = encode_moves(moves)
    runs: list[tuple[float, float, bool]] = [(0.0, pre_len, False)] if pre_len > 0 else []
    runs.append((pre_len, pre_len + lead_in_m, True))
    k = 0
    while k < len(codes):
        e = k + 1
        while e < len(codes) and codes[e] == codes[k]:
            e += 1
        runs.append((station(float(k)), station(float(e)), bool(codes[k] == MOVE_S)))
        k = e
    if exit_xy is not None:
        runs.append((station(float(len(codes))), float(cum[-1]), True))
    return line, station, depth_of, runs


def with_steering_points(waypoints: Sequence[Waypoint], station: Callable[[float], float],
                         depth_of: Callable[[float], float], runs: Sequence[tuple[float, float, bool]],
                         l1_m: float, lead_in_m: float, approach: Sequence[tuple[float, float]] = (),
                         approach_stations: Sequence[float] = (), exit_station_m: float | None = None
                         ) -> tuple[list[Waypoint], list[float | None]]:
    """The waypoints with hidden steering points inserted, and every waypoint's station [m].

    ``approach`` waypoints (from the take-off to the lead-in, at ``approach_stations``) come
    first; the first of them is not moved. The lead-in waypoint is moved only when there is an
    approach; the exit and anything after it are not moved.
    """
    wl: list[tuple[float, Waypoint, float | None]] = []
    pre = runs[0][1] if runs and not runs[0][2] else 0.0
    for k, ((ax, ay), s_a) in enumerate(zip(approach, approach_stations, strict=True)):
        wl.append((s_a, Waypoint(ax, ay, "lead_in", None), None if k == 0 else s_a))
    for w in waypoints:
        if w.role == "lead_in":
            wl.append((pre, w, pre if approach else None))
        elif w.depth is None:  # exit: moved when the path runs on to it (``exit_station_m``)
            wl.append((math.inf, w, None) if exit_station_m is None else (exit_station_m, w, exit_station_m))
        else:
            s = station(float(w.depth))
            wl.append((s, w, s))
    # the lead-in (and approach) get steering points every L1 / 2 from 1.5 L1 after the take-off
    extra = [s for s in steer_stations([r for r in runs if r[0] >= pre], l1_m)]
    f = 1.5
    while f * l1_m < pre + lead_in_m - 0.25 * l1_m:
        extra.append(f * l1_m)
        f += 0.5
    have = [s for s, _w, st in wl if st is not None]
    gap = STEER_MIN_GAP_L1 * l1_m
    for s in sorted(set(extra)):
        if min((abs(s - h) for h in have), default=math.inf) < gap:
            continue
        have.append(s)
        if s < pre + lead_in_m:
            wl.append((s, Waypoint(0.0, 0.0, "lead_in", None), s))
        elif exit_station_m is not None and s > runs[-1][0]:  # on the exit leg, off the planned path
            wl.append((s, Waypoint(0.0, 0.0, "exit", None), s))
        else:
            wl.append((s, Waypoint(0.0, 0.0, ROLE_STEER, depth_of(s)), s))
    wl.sort(key=lambda t: t[0])
    # thin out: no two waypoints closer than the gap along the path (in wind the arc waypoints
    # crowd upwind), except the ones that must stay (start, sensing nodes, fixed points)
    kept: list[tuple[float, Waypoint, float | None]] = []
    for s_i, w, st in wl:
        must = st is None or w.role in ("start", "sense") or bool(w.sees)
        if kept and not must and kept[-1][2] is not None and s_i - kept[-1][0] < gap:
            continue
        if kept and must and not (kept[-1][2] is None or kept[-1][1].role in ("start", "sense")
                                  or kept[-1][1].sees) and s_i - kept[-1][0] < gap and len(kept) > 1:
            kept.pop()  # a must-keep point displaces a movable one just before it
        kept.append((s_i, w, st))
    return [w for _s, w, _st in kept], [st for _s, _w, st in kept]
