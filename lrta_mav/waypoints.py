"""Discrete path -> plain NAV_WAYPOINT items with loiter-free turn spacing (local metres).

Rule (reasoning and the recorded flights in docs/MISSIONS.md):

- A maximal run of ``S`` moves is one straight leg: only its end gets a waypoint.
- A maximal run of same-direction turns is one arc of the planning radius ``R``; it gets
  waypoints *on the arc* every ``delta = min(max_spacing, 2 acos(1 - tol / R))`` of heading
  (at most ``max_spacing``, 15 deg = the spacing ArduPlane's arc tracking was calibrated on, and
  a chord sagitta ``R (1 - cos(delta / 2))`` no larger than the cross-track tolerance), equally
  spaced so that the arc's end is a waypoint.
- The node where a target is first sensed is always a waypoint (runs are split there), so the
  straight legs pass exactly through every planned sensing position and a camera trigger can
  follow it.
- Each waypoint's acceptance radius (``param2``) is ArduPlane's own turn anticipation
  ``min(A, L1) * min(1, turn / 90 deg)`` for its turn angle, with ``A`` the acceptance cap of the
  mission file (default ``WP_RADIUS``), but never more than half the shorter adjacent leg, so it
  can never swallow the next waypoint (the arc-cutting failure of the 60/90-deg flights), and at
  least 1 m, rounded to whole metres (ArduPlane stores it as an integer 0-255; 0 would mean
  "use WP_RADIUS").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lrta_mav.planner.tree import MOVE_L, MOVE_R, encode_moves

ROLE_LEAD_IN = "lead_in"
ROLE_START = "start"
ROLE_ARC = "arc"
ROLE_LEG_END = "leg_end"
ROLE_SENSE = "sense"
ROLE_EXIT = "exit"
#: Waypoints after the exit that bring the aircraft onto the RTL circle (off the planned path).
ROLE_RETURN = "return"

#: Smallest heading change between arc waypoints [deg]: a tiny cross-track tolerance would ask
#: for millions of waypoints (issue 10: 1e-9 m ran past 240 s); at 1 deg the chord is within
#: 4e-5 R of the arc, far below any autopilot's tracking.
MIN_SPACING_DEG = 1.0
#: Largest acceptance radius ArduPlane can store in a NAV_WAYPOINT (one byte, LOWBYTE of p1) [m].
ARDUPILOT_MAX_ACCEPTANCE_M = 255.0


@dataclass(frozen=True)
class Waypoint:
    """One NAV_WAYPOINT in the local tangent plane.

    Attributes
    ----------
    x_m, y_m : float
        East / North [m].
    role : str
        ``lead_in``, ``start``, ``arc``, ``leg_end``, ``sense`` or ``exit``.
    depth : float or None
        Position along the discrete path in moves (node index; fractional inside an arc);
        ``None`` off the planned path (lead-in, exit).
    turn_deg : float
        Heading change at the waypoint between its incoming and outgoing legs [deg].
    acceptance_radius_m : float
        The item's acceptance radius (``param2``) [m].
    sees : tuple of int
        Targets first sensed (planned) at this waypoint.
    """

    x_m: float
    y_m: float
    role: str
    depth: float | None
    turn_deg: float = 0.0
    acceptance_radius_m: float = 1.0
    sees: tuple[int, ...] = ()


@dataclass(frozen=True)
class SpacingRule:
    """How far apart arc waypoints are.

    Attributes
    ----------
    spacing_rad : float
        Largest heading change between consecutive arc waypoints [rad].
    sagitta_m : float
        Largest distance between a chord and its arc at that spacing [m].
    reason : str
        Which limit set the spacing.
    """

    spacing_rad: float
    sagitta_m: float
    reason: str

    @property
    def spacing_deg(self) -> float:
        return math.degrees(self.spacing_rad)


def spacing_rule(turn_radius_m: float, cross_track_tolerance_m: float, max_spacing_deg: float
                 ) -> SpacingRule:
    """Arc waypoint spacing from the turn radius and the allowed cross-track deviation.

    Parameters
    ----------
    turn_radius_m : float
        Planning radius ``R`` [m].
    cross_track_tolerance_m : float
        Largest allowed chord-to-arc distance [m].
    max_spacing_deg : float
        Upper limit [deg] (15 = the calibrated spacing).
    """
    cap = math.radians(max_spacing_deg)
    ratio = min(1.0, cross_track_tolerance_m / turn_radius_m)
    sag_limited = 2.0 * math.acos(1.0 - ratio)
    floor = math.radians(MIN_SPACING_DEG)
    if sag_limited < floor:
        spacing, why = floor, (f"the {MIN_SPACING_DEG:g}-deg floor (cross-track tolerance "
                               f"{cross_track_tolerance_m:g} m would need {math.degrees(sag_limited):.2g} deg)")
    elif sag_limited < cap:
        spacing, why = sag_limited, (f"cross-track tolerance {cross_track_tolerance_m:g} m "
                                     f"(chord sagitta R(1-cos(d/2)) <= tolerance)")
    else:
        spacing, why = cap, f"max_spacing_deg {max_spacing_deg:g} (the calibrated 15-deg spacing by default)"
    sag = turn_radius_m * (1.0 - math.cos(spacing / 2.0))
    return SpacingRule(spacing, sag, f"{math.degrees(spacing):.1f} deg between arc waypoints, set by {why}; "
                                     f"chord sagitta {sag:.2f} m")


def _arc_point(x: float, y: float, psi: float, sign: int, radius: float, angle: float
               ) -> tuple[float, float]:
    """Point after turning ``angle`` [rad] from pose ``(x, y, psi)``; sign +1 right, -1 left."""
    # centre lies on the turn side of the heading (right normal = (cos psi, -sin psi))
    cx = x + sign * radius * math.cos(psi)
    cy = y - sign * radius * math.sin(psi)
    p2 = psi + sign * angle
    return cx - sign * radius * math.cos(p2), cy + sign * radius * math.sin(p2)


def path_points(poses_m: np.ndarray, moves: str, turn_radius_m: float, spacing_rad: float,
                breaks: set[int], track_at: Callable[[float], tuple[float, float]] | None = None
                ) -> list[tuple[float, float, float, str]]:
    """Waypoint positions along a discrete path, start excluded.

    Parameters
    ----------
    poses_m : numpy.ndarray, shape (k + 1, 3)
        Node poses ``x, y`` [m], ``psi`` [rad] from the tree replay.
    moves : str
        The branch (``L``/``S``/``R``).
    turn_radius_m : float
        ``R`` [m] (the arcs' radius).
    spacing_rad : float
        Largest heading change between arc waypoints [rad].
    breaks : set of int
        Node depths that must be waypoints (first-sensing nodes).
    track_at : callable, optional
        ``depth -> (x_m, y_m)``: the ground track at a fractional node depth (in wind, where a
        turn is a trochoid on the ground: :func:`lrta_mav.planner.tree.ground_track`); ``None``
        = still air, arcs of radius ``turn_radius_m``.

    Returns
    -------
    list of (x_m, y_m, depth, role)
    """
    codes = encode_moves(moves)
    k = len(codes)
    out: list[tuple[float, float, float, str]] = []
    d = 0
    while d < k:
        m = codes[d]
        e = d + 1
        while e < k and codes[e] == m and e not in breaks:
            e += 1
        role_end = ROLE_SENSE if e in breaks else ROLE_LEG_END
        if m in (MOVE_L, MOVE_R):
            sign = 1 if m == MOVE_R else -1
            x, y, psi = poses_m[d]
            total = abs(poses_m[e, 2] - psi)
            n_seg = max(1, math.ceil(total / spacing_rad - 1e-9))
            for j in range(1, n_seg):
                dep = d + (e - d) * j / n_seg
                if track_at is None:
                    px, py = _arc_point(x, y, psi, sign, turn_radius_m, total * j / n_seg)
                else:
                    px, py = track_at(dep)
                out.append((px, py, dep, ROLE_ARC))
        # the run's end is the tree node itself (exact pose from the replay)
        out.append((float(poses_m[e, 0]), float(poses_m[e, 1]), float(e), role_end))
        d = e
    return out


#: Samples a move of :func:`ground_track_at`'s track (linear in between).
GROUND_TRACK_SAMPLES = 32


def ground_track_at(scenario: object, moves: str, scale_m: float, samples_per_move: int = GROUND_TRACK_SAMPLES
                    ) -> Callable[[float], tuple[float, float]]:
    """``depth -> (x_m, y_m)`` along the planner's ground track of ``moves`` (wind included),
    linear between ``samples_per_move`` samples a move, scaled from planner units by ``scale_m``."""
    from lrta_mav.planner.tree import ground_track

    g = ground_track(scenario, moves, samples_per_move)  # type: ignore[arg-type]
    dep = np.arange(g.shape[0], dtype=np.float64) / samples_per_move
    gx, gy = g[:, 0] * scale_m, g[:, 1] * scale_m

    def at(depth: float) -> tuple[float, float]:
        return float(np.interp(depth, dep, gx)), float(np.interp(depth, dep, gy))

    return at


#: Depth step over which :func:`build_waypoints` measures the ground course at the path's ends in
#: wind: one sample of :func:`ground_track_at` [moves].
COURSE_DEPTH_STEP = 1.0 / GROUND_TRACK_SAMPLES


def _bearing(x0: float, y0: float, x1: float, y1: float) -> float:
    return math.atan2(x1 - x0, y1 - y0)


def turn_angles_deg(xy: list[tuple[float, float]]) -> list[float]:
    """Heading change at every point of a polyline [deg] (0 at both ends)."""
    out = [0.0] * len(xy)
    for i in range(1, len(xy) - 1):
        a = _bearing(*xy[i - 1], *xy[i])
        b = _bearing(*xy[i], *xy[i + 1])
        out[i] = abs(math.degrees((b - a + math.pi) % (2.0 * math.pi) - math.pi))
    return out


def acceptance_radii_m(xy: list[tuple[float, float]], l1_m: float, acceptance_cap_m: float) -> list[float]:
    """Per-waypoint acceptance radius (module docstring rule) [m]."""
    turns = turn_angles_deg(xy)
    base = min(acceptance_cap_m, l1_m, ARDUPILOT_MAX_ACCEPTANCE_M)
    out = []
    for i, turn in enumerate(turns):
        acc = base * min(1.0, turn / 90.0)
        legs = []
        if i > 0:
            legs.append(math.dist(xy[i - 1], xy[i]))
        if i + 1 < len(xy):
            legs.append(math.dist(xy[i], xy[i + 1]))
        if legs:
            acc = min(acc, 0.5 * min(legs))
        out.append(float(max(1.0, round(acc))))
    return out


def build_waypoints(poses_m: np.ndarray, moves: str, turn_radius_m: float, spacing_rad: float,
                    first_sensed_depth: tuple[int | None, ...], *, lead_in_m: float | None,
                    exit_m: float, l1_m: float, acceptance_cap_m: float,
                    track_at: Callable[[float], tuple[float, float]] | None = None) -> tuple[Waypoint, ...]:
    """All NAV_WAYPOINTs of the path, from the lead-in to the exit point.

    Parameters
    ----------
    poses_m : numpy.ndarray, shape (k + 1, 3)
        Tree node poses [m, m, rad].
    moves : str
        The branch.
    turn_radius_m : float
        Planning radius [m].
    spacing_rad : float
        Arc waypoint spacing [rad] (:func:`spacing_rule`).
    first_sensed_depth : tuple of int or None
        Node depth at which each target is first sensed.
    lead_in_m : float or None
        Length of a straight lead-in leg before the start [m]; ``None`` = no lead-in waypoint.
        It runs on the start heading, or in wind (``track_at`` given) on the ground course the
        aircraft makes good with that heading.
    exit_m : float
        Straight continuation after the last node [m], so the autopilot's early turn towards
        the next item happens only after the last target was sensed; on the last heading, or in
        wind on the last ground course (a leg on the air heading would bend the track by the crab
        angle at the last node, and the autopilot's turn into it would start before that node).
    l1_m : float
        L1 distance [m] (turn anticipation).
    acceptance_cap_m : float
        Largest acceptance radius [m].
    track_at : callable, optional
        The ground track at a fractional depth in wind (:func:`path_points`).
    """
    breaks = {d for d in first_sensed_depth if d is not None and d > 0}
    x0, y0, psi0 = (float(v) for v in poses_m[0])
    xe, ye, psie = (float(v) for v in poses_m[-1])
    if track_at is not None:  # in wind the legs before the start and after the end run on the ground course
        k = float(len(moves))
        psi0 = _bearing(*track_at(0.0), *track_at(COURSE_DEPTH_STEP))
        psie = _bearing(*track_at(k - COURSE_DEPTH_STEP), *track_at(k))
    pts: list[tuple[float, float, float | None, str]] = []
    if lead_in_m is not None:
        pts.append((x0 - lead_in_m * math.sin(psi0), y0 - lead_in_m * math.cos(psi0), None, ROLE_LEAD_IN))
    pts.append((x0, y0, 0.0, ROLE_SENSE if 0 in first_sensed_depth else ROLE_START))
    pts.extend(path_points(poses_m, moves, turn_radius_m, spacing_rad, breaks, track_at))
    pts.append((xe + exit_m * math.sin(psie), ye + exit_m * math.cos(psie), None, ROLE_EXIT))
    xy = [(p[0], p[1]) for p in pts]
    acc = acceptance_radii_m(xy, l1_m, acceptance_cap_m)
    turns = turn_angles_deg(xy)
    out = []
    for (x, y, depth, role), a, t in zip(pts, acc, turns, strict=True):
        sees: tuple[int, ...] = ()
        if depth is not None and float(depth).is_integer():
            sees = tuple(i for i, d in enumerate(first_sensed_depth) if d == int(depth))
        out.append(Waypoint(x, y, role, depth, t, a, sees))
    return tuple(out)
