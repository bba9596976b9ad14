"""Mission file -> planner scenario -> search -> waypoints -> mission items, verified.

The planner sees a *normalised* scenario (``turn_radius = 1``: every length divided by the
planning radius ``R`` in metres, docs/PLANNER.md's ``R_t`` units); the result's poses are scaled back
by ``R``. The tangent-plane origin is the start position, so the start pose is ``(0, 0, psi0)``.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from lrta_mav.errors import InputError, PlanningError
from lrta_mav.geo import LocalFrame
from lrta_mav.items import (
    MAV_CMD_IMAGE_START_CAPTURE,
    MAV_CMD_NAV_LOITER_UNLIM,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    MAV_FRAME_GLOBAL,
    MAV_FRAME_GLOBAL_RELATIVE_ALT,
    MAV_FRAME_MISSION,
    MissionItem,
    renumber,
)
from lrta_mav.mission.coverage import TargetCoverage, sample_legs, target_coverage
from lrta_mav.mission.flightmodel import CHECK_DYNAMICS, DEFAULT_CHECK_DYNAMICS, DYNAMICS_LABELS, CheckDynamics
from lrta_mav.mission.loader import load_mission
from lrta_mav.mission.schema import MAX_MISSION_ITEMS, Mission
from lrta_mav.mission.turnradius import (
    TurnRadius,
    mission_guidance,
    planning_turn_radius,
    tight_turn_radius,
)
from lrta_mav.mission.windrange import WindCase, fly_range, has_range, range_winds
from lrta_mav.mission.windrange import describe as describe_range
from lrta_mav.planner.result import Limits, SearchResult
from lrta_mav.planner.scenario import Footprint, Pose, Scenario
from lrta_mav.planner.tree import replay_moves
from lrta_mav.waypoints import (
    SpacingRule,
    Waypoint,
    build_waypoints,
    ground_track_at,
    path_points,
    spacing_rule,
)

#: Lead-in leg before the start, in L1 distances: the calibration saw the track settle within
#: 0-2 L1 of a turn's end (NAVL1_PERIOD 7-20), so 3 L1 puts the aircraft on the start heading.
LEAD_IN_L1 = 3.0
#: Track-following waypoints: the straight lead-in after the approach turn [L1]. With 3 L1 the
#: flight model met the start heading within 4.4 deg (ArduPlane SITL 6.3 deg) on three_targets,
#: with 5 L1 within 0.9 deg.
TIGHT_LEAD_IN_L1 = 5.0
#: Coverage sampling along the legs [m].
SAMPLE_M = 1.0
#: How many times the arc spacing may be halved to recover a target missed by the straight legs.
MAX_DENSIFY = 3


@dataclass(frozen=True)
class PlannedMission:
    """Everything the mission layer produced for one mission file.

    Attributes
    ----------
    mission : Mission
        The validated file.
    frame : LocalFrame
        Tangent plane at the start.
    turn : TurnRadius
        Planning radius and why.
    spacing : SpacingRule
        Arc waypoint spacing in force (after any densifying).
    scenario : Scenario
        The normalised planner scenario (``turn_radius = 1``, lengths in units of ``turn.radius_m``).
    result : SearchResult or None
        The planner's result (``None`` when a move string was given instead).
    moves : str
        The branch flown.
    poses_m : numpy.ndarray, shape (k + 1, 3)
        Node poses ``x, y`` [m] East/North of the start and heading [rad].
    first_sensed_depth : tuple of int
        Node depth where each target is first sensed (planned).
    order : tuple of int
        Targets in the order first sensed.
    targets_m : tuple of (x_m, y_m)
        Targets in the tangent plane [m].
    waypoints : tuple of Waypoint
        NAV_WAYPOINTs of the path (local metres).
    items : tuple of MissionItem
        The autopilot mission (home at seq 0 for ArduPilot).
    waypoint_seqs : tuple of int
        Mission ``seq`` of each waypoint.
    planned_coverage, flown_coverage : tuple of TargetCoverage
        Margins at the tree nodes and along the straight legs between the waypoints.
    home : (lat_deg, lon_deg, alt_amsl_m)
        Home position.
    planning_margin_m : float
        The planner's footprint was the real one shrunk by this much on every side [m].
    notes : tuple of str
        What was adjusted or deserves attention.
    placement : Placement or None
        Track-following waypoints: how the flight model followed the path with them.
    guidance : lrta_mav.guidance.Guidance
        The autopilot settings the mission is planned for (the file's, with the ``RTL_RADIUS`` the
        plan chose for its return): the parameters the vehicle must have for the plan to fly as
        planned (the uploader's parameter check compares NAVL1_*, WP_RADIUS, ROLL_LIMIT_DEG and
        AIRSPEED_CRUISE so far; YAW2SRV_* and RTL_RADIUS are not checked, docs/MISSIONS.md).
    end : MissionEnd
        The return waypoints and the circle after the exit.
    wind_range : tuple of WindCase
        The flight-model flights across the mission's wind range, the nominal wind left out
        (:mod:`lrta_mav.mission.windrange`; empty when the wind is known).
    check_dynamics : str
        The vehicle model the mission layer's own flights flew (track placement, the flown margins,
        the track check, the wind range): ``point_mass`` or ``sitl_plane``
        (:data:`lrta_mav.mission.flightmodel.CHECK_DYNAMICS`); the point mass also when the
        SITL plane port was asked for and cannot fly the mission (:attr:`check_dynamics_fallback`).
        Guidance-radius plans fly no model (the margins are along the legs).
    check_dynamics_fallback : str or None
        Why the port asked for was replaced by the point mass (its ``EnvelopeError``), else ``None``.
    """

    mission: Mission
    frame: LocalFrame
    turn: TurnRadius
    spacing: SpacingRule
    scenario: Scenario
    result: SearchResult | None
    moves: str
    poses_m: np.ndarray
    first_sensed_depth: tuple[int, ...]
    order: tuple[int, ...]
    targets_m: tuple[tuple[float, float], ...]
    waypoints: tuple[Waypoint, ...]
    items: tuple[MissionItem, ...]
    waypoint_seqs: tuple[int, ...]
    planned_coverage: tuple[TargetCoverage, ...]
    flown_coverage: tuple[TargetCoverage, ...]
    home: tuple[float, float, float]
    planning_margin_m: float = 0.0
    notes: tuple[str, ...] = field(default=())
    placement: Any = None
    guidance: Any = None
    end: Any = None
    wind_range: tuple[WindCase, ...] = ()
    check_dynamics: str = DEFAULT_CHECK_DYNAMICS
    check_dynamics_fallback: str | None = None

    @property
    def turn_radius_m(self) -> float:
        return self.turn.radius_m

    @property
    def step_length_m(self) -> float:
        """Primitive arc length ``dS`` [m]."""
        return self.scenario.step * self.turn.radius_m

    @property
    def length_m(self) -> float:
        """Planned path length from the start to the last target sensed [m]."""
        return len(self.moves) * self.step_length_m

    @property
    def flight_time_s(self) -> float:
        """Planned path length / airspeed [s] (still air)."""
        return self.length_m / self.mission.vehicle.airspeed_m_s

    @property
    def legs_length_m(self) -> float:
        """Length of the straight legs from the start waypoint to the last path node [m]."""
        pts = [(w.x_m, w.y_m) for w in self.waypoints if w.depth is not None]
        return float(sum(math.dist(a, b) for a, b in zip(pts[:-1], pts[1:], strict=True)))

    @property
    def track_at(self) -> Any:
        """``depth -> (x_m, y_m)`` on the planned ground track in wind; ``None`` in still air."""
        if not any(self.scenario.wind):
            return None
        return ground_track_at(self.scenario, self.moves, self.turn.radius_m)

    def dense_path_m(self, spacing_deg: float = 2.0) -> np.ndarray:
        """The planned path (arcs and straights; trochoids on the ground in wind) as a fine
        polyline, shape (n, 2) [m]."""
        pts = path_points(self.poses_m, self.moves, self.turn.radius_m, math.radians(spacing_deg), set(),
                          self.track_at)
        return np.array([self.poses_m[0, :2]] + [(p[0], p[1]) for p in pts], dtype=np.float64)


def planning_margin_m(mission: Mission, turn: TurnRadius, extra_m: float = 0.0) -> float:
    """Footprint shrink per side the planner works with [m].

    The file's ``sensor.planning_margin_m`` if given, else the expected excess of the flown
    radius over the planned one (``r - R`` of the calibrated model; with track-following
    waypoints the allowed track offset ``0.1 R``), capped at a quarter of the footprint's
    smaller side so the planner keeps half of it.
    """
    if mission.sensor.planning_margin_m is not None:
        return mission.sensor.planning_margin_m
    excess = TRACK_TOLERANCE_R * turn.radius_m if turn.track_following else turn.expected_excess_m
    return min(excess + extra_m, 0.25 * min(mission.sensor.length_m, mission.sensor.width_m))


def scenario_wind(mission: Mission) -> tuple[float, float]:
    """The mission's wind as the planner's ``Scenario.wind``: the air mass's velocity (East,
    North; the direction it blows TO) divided by the true airspeed the aircraft flies [-]
    (docs/PLANNER.md).

    The true airspeed is the flight model's (``vehicle.airspeed_m_s`` is ArduPlane's
    AIRSPEED_CRUISE; the SITL plane flies it 1.073 x faster, :attr:`lrta_mav.sim.config.AircraftParams.tas_ratio`):
    a move of ``dS`` takes ``dS / TAS`` and drifts ``W dS / TAS``. Planned with the setting
    instead, every move drifted 7 % too far, the ground trochoid the waypoints were placed on
    was not the one the aircraft flies, and the flight model held its bank limit for 4.8 s
    following it (eight_targets, 10 m/s from 180 deg, R 74 m).
    """
    from lrta_mav.mission.flightmodel import mission_config

    if mission.wind.speed_m_s <= 0:
        return (0.0, 0.0)
    we, wn = mission.wind.velocity_en_m_s()
    va = mission_config(mission).aircraft.airspeed_m_s
    return (we / va, wn / va)


def build_scenario(mission: Mission, frame: LocalFrame, radius_m: float, margin_m: float = 0.0
                   ) -> tuple[Scenario, tuple[tuple[float, float], ...]]:
    """The normalised planner scenario (footprint shrunk by ``margin_m`` a side) and the targets [m]."""
    lat = np.array([t.lat_deg for t in mission.targets])
    lon = np.array([t.lon_deg for t in mission.targets])
    e, n = frame.to_local(lat, lon)
    targets_m = tuple((float(a), float(b)) for a, b in zip(e, n, strict=True))
    psi0 = math.radians(mission.start.heading_deg) % (2.0 * math.pi)
    scenario = Scenario(
        targets=tuple((x / radius_m, y / radius_m) for x, y in targets_m),
        start=Pose(0.0, 0.0, psi0), step=mission.planner.step_rad,
        footprint=Footprint((mission.sensor.length_m - 2.0 * margin_m) / radius_m,
                            (mission.sensor.width_m - 2.0 * margin_m) / radius_m),
        turn_radius=1.0, lookback=mission.planner.lookback, wind=scenario_wind(mission))
    return scenario, targets_m


#: Part of an overall time budget kept for the work after the search (waypoints, coverage check,
#: flight-model placement, outputs): max(POST_SEARCH_RESERVE_S, POST_SEARCH_RESERVE_FRACTION x budget).
POST_SEARCH_RESERVE_S = 2.0
POST_SEARCH_RESERVE_FRACTION = 0.15

#: Mission-file fields behind the planner scenario's, for messages in the file's own terms.
_SCENARIO_FIELDS = {"step": "planner.step_rad", "lookback": "planner.lookback", "footprint.length": "sensor.length_m",
                    "footprint.width": "sensor.width_m", "targets": "targets", "turn_radius": "vehicle"}


def check_budgets(mission: Mission, scenario: Scenario, radius_m: float, spacing: SpacingRule) -> None:
    """Refuse, before any search, a mission whose derived sizes exceed the budgets.

    The planner's scenario ranges and its tree-depth budget (:func:`lrta_mav.planner.scenario.check_budget`,
    docs/PLANNER.md), and the number of mission items the path would need at the arc spacing
    (:data:`~lrta_mav.mission.schema.MAX_MISSION_ITEMS`). Messages name the mission-file field
    and what to change.

    Raises
    ------
    InputError
    """
    from lrta_mav.planner.scenario import estimated_depth, scenario_from_dict

    try:
        scenario_from_dict(scenario.to_dict(), source=mission.source)  # the planner's ranges and budget
    except InputError as exc:
        field_ = _SCENARIO_FIELDS.get((exc.field or "").split("[")[0], exc.field)
        hint = ""
        if field_ == "targets":
            far = max(math.hypot(x, y) for x, y in scenario.targets)
            hint = (f"; the farthest target is {far:,.0f} turn radii away: bring the targets closer or "
                    f"use a larger turn radius")
        raise InputError(f"in planner units (turn radius {radius_m:.1f} m): {exc.message}{hint}",
                         source=mission.source, field=field_) from None
    depth = estimated_depth(scenario)
    per_move = math.ceil(scenario.step / spacing.spacing_rad)
    items = depth * per_move
    if items > MAX_MISSION_ITEMS:
        raise InputError(f"the path needs at least {depth:,} moves with {per_move:,} arc waypoints each "
                         f"({spacing.reason}): about {items:,} mission items, more than {MAX_MISSION_ITEMS:,}; "
                         f"raise waypoints.cross_track_tolerance_m or max_spacing_deg, or bring the targets "
                         f"closer", source=mission.source, field="waypoints",
                         value={"cross_track_tolerance_m": mission.waypoints.cross_track_tolerance_m,
                                "max_spacing_deg": mission.waypoints.max_spacing_deg})


def _solve(scenario: Scenario, algorithm: str, time_limit_s: float, deadline: float | None) -> SearchResult:
    try:
        from lrta_mav.planner import prepare
        from lrta_mav.planner.heuristics import DEFAULT_HEURISTIC
    except ImportError as exc:  # pragma: no cover - only while the planner is not installed
        raise PlanningError(f"the planner is not available ({exc})") from None
    # mhp-reach for every algorithm and NILRTA* without its loop seeds, as before the searches defaulted
    # to mhp-turn and seeds: the same plans (a different best path at a deadline can fail the flight
    # model's check: eight_targets, LRTA*, 4 s)
    search = prepare(scenario, algorithm=algorithm, heuristic=DEFAULT_HEURISTIC,
                     seeds=())  # one-off work before the clock
    if deadline is not None:  # ... and before the budget's clock: the search keeps its share
        deadline += search.prepare_s
    result: SearchResult = search.run(Limits(time_s=time_limit_s, deadline=deadline))
    return result


@dataclass(frozen=True)
class MissionEnd:
    """How the mission ends after its exit waypoint.

    Attributes
    ----------
    waypoints : tuple of Waypoint
        Return waypoints (role ``return``) from the exit onto the circle the autopilot flies next
        (RTL round home, or the final loiter), arriving along its tangent in its direction, on
        turns no tighter than a gentle radius (:data:`GENTLE_BANK_FRACTION` of the bank limit).
    circle_m : float
        Radius of that circle as flown [m] (``0`` when no circle is planned).
    command_radius_m : float
        The radius to command for it (RTL_RADIUS, or the loiter's param3): ``circle_m`` divided by
        ArduPlane's altitude scaling of loiter radii, signed (positive = clockwise) [m].
    loiter_xy : (x_m, y_m) or None
        Centre of the final ``NAV_LOITER_UNLIM`` (``mission.end: loiter``).
    """

    waypoints: tuple[Waypoint, ...] = ()
    circle_m: float = 0.0
    command_radius_m: float = 0.0
    loiter_xy: tuple[float, float] | None = None


def _mission_items(m: Mission, frame: LocalFrame, waypoints: tuple[Waypoint, ...],
                   home: tuple[float, float, float], radius_m: float, end: MissionEnd | None = None
                   ) -> tuple[tuple[MissionItem, ...], tuple[int, ...]]:
    opts = m.mission
    alt = m.altitude_m
    if end is not None and end.waypoints:
        waypoints = tuple(waypoints) + end.waypoints
    lat, lon = frame.to_geodetic(np.array([w.x_m for w in waypoints]), np.array([w.y_m for w in waypoints]))
    items: list[MissionItem] = []
    if opts.autopilot == "ardupilot":
        items.append(MissionItem(seq=0, command=MAV_CMD_NAV_WAYPOINT, frame=MAV_FRAME_GLOBAL,
                                 lat_deg=home[0], lon_deg=home[1], alt_m=home[2], current=1))
    if opts.takeoff:
        items.append(MissionItem(seq=0, command=MAV_CMD_NAV_TAKEOFF, frame=MAV_FRAME_GLOBAL_RELATIVE_ALT,
                                 param1=opts.takeoff_pitch_deg, lat_deg=float(lat[0]),
                                 lon_deg=float(lon[0]), alt_m=alt))
    seqs: list[int] = []
    for w, la, lo in zip(waypoints, lat, lon, strict=True):
        seqs.append(len(items))
        items.append(MissionItem(seq=0, command=MAV_CMD_NAV_WAYPOINT, frame=MAV_FRAME_GLOBAL_RELATIVE_ALT,
                                 param2=w.acceptance_radius_m, lat_deg=float(la), lon_deg=float(lo),
                                 alt_m=alt))
        if opts.camera_trigger and w.sees:
            # one still image per target coming into view, right as this waypoint is reached
            for _ in w.sees:
                items.append(MissionItem(seq=0, command=MAV_CMD_IMAGE_START_CAPTURE,
                                         frame=MAV_FRAME_MISSION, param3=1.0))
    if opts.end == "rtl":
        items.append(MissionItem(seq=0, command=MAV_CMD_NAV_RETURN_TO_LAUNCH, frame=MAV_FRAME_MISSION))
    elif opts.end == "loiter":
        la, lo, r3 = float(lat[-1]), float(lon[-1]), radius_m
        if end is not None and end.loiter_xy is not None:
            la_c, lo_c = frame.to_geodetic(np.array([end.loiter_xy[0]]), np.array([end.loiter_xy[1]]))
            la, lo, r3 = float(la_c[0]), float(lo_c[0]), end.command_radius_m
        items.append(MissionItem(seq=0, command=MAV_CMD_NAV_LOITER_UNLIM, frame=MAV_FRAME_GLOBAL_RELATIVE_ALT,
                                 param3=r3, lat_deg=la, lon_deg=lo, alt_m=alt))
    return renumber(items), tuple(seqs)


#: Turns outside the planned path (the approach after take-off, the return to RTL or the final
#: loiter and that circle itself) are planned at this fraction of the bank limit, at the largest
#: ground speed (true airspeed + wind): ArduPlane SITL overshot its 45-deg limit to 46-51 deg when
#: such turns demanded the full limit.
GENTLE_BANK_FRACTION = 0.5
#: The return ends with a straight of this many L1 along the circle's tangent onto it.
RETURN_STRAIGHT_L1 = 1.5


def mission_end(mission: Mission, frame: LocalFrame, waypoints: tuple[Waypoint, ...],
                home: tuple[float, float, float], cfg: Any, l1_m: float, acc_cap: float) -> MissionEnd:
    """The return waypoints and the circle after the exit (see :class:`MissionEnd`).

    ArduPilot missions that end in RTL return onto the circle round home (``RTL_RADIUS``, chosen
    here); a final loiter is centred beside the exit so the aircraft enters it along its tangent.
    Circles and return turns are flown at :data:`GENTLE_BANK_FRACTION` of the bank limit at the
    largest ground speed of the planned wind (flight model: true airspeed, turn efficiency).
    PX4 missions and ``end: none`` are left as they are.
    """
    from lrta_mav.mission.placement import dubins_points, gentle_radius_m, return_to_circle
    from lrta_mav.waypoints import ROLE_RETURN, acceptance_radii_m

    opts = mission.mission
    if opts.end == "none" or opts.autopilot != "ardupilot" or len(waypoints) < 2:
        return MissionEnd()
    v_max = cfg.aircraft.airspeed_m_s + cfg.wind.speed_m_s
    circle = gentle_radius_m(v_max, cfg.guidance.roll_limit_deg, cfg.turn_efficiency, GENTLE_BANK_FRACTION)
    scale = cfg.aircraft.loiter_radius_scale
    a = next(w for w in reversed(waypoints) if w.depth is not None)  # the last node
    b = waypoints[-1]
    exit_pose = (b.x_m, b.y_m, math.atan2(b.x_m - a.x_m, b.y_m - a.y_m))
    if opts.end == "loiter":
        # centre to the right of the exit (a clockwise circle): the exit is on it, along its tangent
        c = exit_pose[2]
        r_cmd = math.ceil(circle / scale)
        centre = (b.x_m + r_cmd * scale * math.cos(c), b.y_m - r_cmd * scale * math.sin(c))
        return MissionEnd((), r_cmd * scale, float(r_cmd), centre)
    if mission.guidance.rtl_radius_m is not None:  # the file's RTL_RADIUS (0: WP_LOITER_RAD): onto that circle
        r_cmd = mission.guidance.rtl_radius_m or cfg.guidance.loiter_radius_m
        circle = abs(r_cmd) * scale
        dirs: tuple[int, ...] = (1 if r_cmd >= 0 else -1,)
    else:
        circle = math.ceil(circle / scale) * scale
        dirs = (1, -1)
    if circle <= 0.0:
        return MissionEnd()
    hx, hy = (float(v) for v in frame.to_local(home[0], home[1]))
    path, d, entry = return_to_circle(exit_pose, (hx, hy), circle,
                                      gentle_radius_m(v_max, cfg.guidance.roll_limit_deg, cfg.turn_efficiency,
                                                      GENTLE_BANK_FRACTION), RETURN_STRAIGHT_L1 * l1_m, dirs)
    pts = dubins_points(path, math.radians(15.0)) + [entry]
    xy = [(w.x_m, w.y_m) for w in waypoints] + pts
    acc = acceptance_radii_m(xy, l1_m, acc_cap)[len(waypoints):]
    wps = tuple(Waypoint(x, y, ROLE_RETURN, None, 0.0, r) for (x, y), r in zip(pts, acc, strict=True))
    return MissionEnd(wps, circle, d * circle / scale)


def plan_mission(mission: Mission, *, algorithm: str | None = None, time_limit_s: float | None = None,
                 moves: str | None = None, turn_radius: str | float | None = None,
                 deadline: float | None = None, check_dynamics: CheckDynamics = DEFAULT_CHECK_DYNAMICS,
                 _retry: int = 0, _extra_margin_m: float = 0.0,
                 _tried_margins_m: tuple[float, ...] = (),
                 _placed: dict[tuple[float, str, tuple[int | None, ...]], Any] | None = None) -> PlannedMission:
    """Plan a validated mission end to end.

    Parameters
    ----------
    mission : Mission
        From :func:`lrta_mav.mission.load_mission`.
    algorithm : str, optional
        Overrides ``planner.algorithm`` (``lrta``, ``nilrta``, ``astar``).
    time_limit_s : float, optional
        Overrides ``planner.time_limit_s`` [s].
    moves : str, optional
        Use this branch instead of searching (replayed with the tree formulas).
    turn_radius : str or float, optional
        ``guidance`` (the calibrated L1 rule, waypoints on the arcs), ``tight`` (1.5 x the
        bank-limited radius, waypoints placed so the flown track follows the arcs) or a radius
        [m] flown with track-following waypoints; default the file's ``planner.turn_radius``.
    deadline : float, optional
        ``time.monotonic()`` by which the whole planning should be done (``plan --time-budget``): the
        search stops by ``deadline`` less a reserve for the work after it
        (:data:`POST_SEARCH_RESERVE_S`, :data:`POST_SEARCH_RESERVE_FRACTION`), whatever
        ``time_limit_s`` says. One-off preparation (kernels loaded or compiled, the first-sensing
        table built on a first run; ``result.stats.prepare_s``) is not paid from the budget: the
        deadline moves by what it took, so a cold first run plans as well as a warm one.
    check_dynamics : {"point_mass", "sitl_plane"}
        The vehicle model the track-following waypoints are placed against and the plan's own
        checks fly (margins, cross-track, roll, start heading, the wind range; default
        :data:`~lrta_mav.mission.flightmodel.DEFAULT_CHECK_DYNAMICS`). ``sitl_plane`` costs about
        10-35 times the point mass's CPU per flight; where the port cannot fly the mission
        (no trim at its airspeed) the point mass flies instead and a note says why
        (:attr:`PlannedMission.check_dynamics_fallback`).

    Raises
    ------
    InputError
        A derived size exceeds its budget (:func:`check_budgets`), or ``check_dynamics`` is not a
        vehicle model (field ``check_dynamics``).
    PlanningError
        The branch does not sense every target, or the straight legs miss a target even after
        densifying the arc waypoints.
    """
    if check_dynamics not in CHECK_DYNAMICS:
        raise InputError(f"must be one of {', '.join(CHECK_DYNAMICS)}", field="check_dynamics", value=check_dynamics)
    t_start = time.monotonic()
    prep_s = 0.0  # one-off planner preparation in this attempt (not part of its length)
    frame = LocalFrame(mission.start.lat_deg, mission.start.lon_deg)
    moves_given = moves
    mode: str | float = mission.planner.turn_radius if turn_radius is None else turn_radius
    if mode == "guidance":
        turn = planning_turn_radius(mission.vehicle, mission.guidance)
    else:
        from lrta_mav.mission.flightmodel import mission_config

        cfg = mission_config(mission)
        rmin = cfg.min_turn_radius_m()
        try:
            turn = tight_turn_radius(mission.vehicle, mission.guidance,
                                     None if mode == "tight" else float(mode),
                                     wind_m_s=mission.wind.speed_m_s, airframe_min_radius_m=rmin)
        except ValueError as exc:
            raise InputError(str(exc), source=mission.source, field="turn_radius", value=mode) from None
    radius = turn.radius_m
    margin = planning_margin_m(mission, turn, _extra_margin_m)
    scenario, targets_m = build_scenario(mission, frame, radius, margin)
    check_budgets(mission, scenario, radius,
                  spacing_rule(radius, mission.waypoints.cross_track_tolerance_m, mission.waypoints.max_spacing_deg))
    result: SearchResult | None = None
    if moves is None:
        search_deadline = None
        if deadline is not None:
            budget = max(0.0, deadline - time.monotonic())
            search_deadline = deadline - max(POST_SEARCH_RESERVE_S, POST_SEARCH_RESERVE_FRACTION * budget)
        result = _solve(scenario, algorithm or mission.planner.algorithm,
                        mission.planner.time_limit_s if time_limit_s is None else time_limit_s, search_deadline)
        prep_s = result.stats.prepare_s
        if deadline is not None:
            deadline += prep_s  # the work after the search keeps its reserve too
        moves = result.moves
    replay = replay_moves(scenario, moves)
    if not replay.all_sensed:
        missing = [mission.targets[i].name for i, d in enumerate(replay.first_sensed_depth) if d is None]
        raise PlanningError(f"{mission.source}: the path does not sense target(s) {', '.join(missing)}")
    first = tuple(int(d) for d in replay.first_sensed_depth if d is not None)
    poses_m = replay.poses.copy()
    poses_m[:, :2] *= radius
    notes: list[str] = []

    wp_opts = mission.waypoints
    acc_cap = wp_opts.acceptance_radius_m if wp_opts.acceptance_radius_m is not None \
        else mission.guidance.wp_radius_m
    if mission.start.home is not None:
        lead_in = None
        home = (mission.start.home.lat_deg, mission.start.home.lon_deg, mission.start.home.alt_amsl_m)
        assert mission.start.takeoff_leg_m is not None
        leg = mission.start.takeoff_leg_m
        climb_m = mission.altitude_m / mission.vehicle.climb_rate_m_s * mission.vehicle.airspeed_m_s \
            if mission.mission.takeoff else 0.0
        if leg < climb_m + 2.0 * turn.l1_m:
            notes.append(f"take-off leg {leg:.0f} m is shorter than the climb to {mission.altitude_m:g} m "
                         f"({climb_m:.0f} m at {mission.vehicle.climb_rate_m_s:g} m/s) + 2 L1 "
                         f"({2 * turn.l1_m:.0f} m): the aircraft may pass the start before the take-off "
                         f"completes, or not be on the start heading yet")
    else:
        lead_l1 = TIGHT_LEAD_IN_L1 if turn.track_following else LEAD_IN_L1
        lead_in = mission.start.lead_in_m if mission.start.lead_in_m is not None else lead_l1 * turn.l1_m
        home = (mission.start.lat_deg, mission.start.lon_deg, 0.0)

    hl_planned = [target_coverage(poses_m, None, t, mission.sensor.length_m, mission.sensor.width_m, radius)
                  for t in targets_m]
    spacing = spacing_rule(radius, wp_opts.cross_track_tolerance_m, wp_opts.max_spacing_deg)
    track_at = ground_track_at(scenario, moves, radius) if any(scenario.wind) else None
    for attempt in range(MAX_DENSIFY + 1):
        waypoints = build_waypoints(poses_m, moves, radius, spacing.spacing_rad, replay.first_sensed_depth,
                                    lead_in_m=lead_in, exit_m=turn.l1_m, l1_m=turn.l1_m,
                                    acceptance_cap_m=acc_cap, track_at=track_at)
        # the flown model starts at the start waypoint: the lead-in is not part of the plan
        legs = [(w.x_m, w.y_m) for w in waypoints if w.role != "lead_in"]
        samples, along = sample_legs(legs, SAMPLE_M)
        flown = [target_coverage(samples, along, t, mission.sensor.length_m, mission.sensor.width_m, radius)
                 for t in targets_m]
        missed = [mission.targets[i].name for i, c in enumerate(flown) if not c.seen]
        if not missed or turn.track_following:  # track-following: the flight model's track decides
            break
        if attempt == MAX_DENSIFY:
            worst = ", ".join(f"{mission.targets[i].name} (margin {c.margin_m:.1f} m)"
                              for i, c in enumerate(flown) if not c.seen)
            raise PlanningError(f"{mission.source}: the straight legs between the waypoints miss "
                                f"{worst} even at {spacing.spacing_deg:.2f}-deg arc spacing")
        notes.append(f"straight legs at {spacing.spacing_deg:.1f}-deg spacing missed {', '.join(missed)}: "
                     f"arc spacing halved")
        spacing = SpacingRule(spacing.spacing_rad / 2.0,
                              radius * (1.0 - math.cos(spacing.spacing_rad / 4.0)),
                              spacing.reason + "; halved to keep every target in the footprint")
    from lrta_mav.mission.flightmodel import mission_config

    end = mission_end(mission, frame, waypoints, home, mission_config(mission), turn.l1_m, acc_cap)
    guidance = mission_guidance(mission)
    if mission.mission.end == "rtl" and end.waypoints and mission.guidance.rtl_radius_m is None:
        guidance = replace(guidance, rtl_radius_m=end.command_radius_m)
    placement = None
    wind_cases: tuple[WindCase, ...] = ()
    placed = {} if _placed is None else _placed  # placements of this call's attempts, by radius and path
    dynamics: CheckDynamics = check_dynamics  # the model flown: the point mass where the port cannot fly
    fallback: str | None = None
    if turn.track_following and dynamics != "point_mass":
        from lrta_mav.mission.flightmodel import flyable_config, mission_config

        probe = mission_config(mission, guidance=guidance, dynamics=dynamics)
        _cfg, refused = flyable_config(_mission_items(mission, frame, waypoints, home, radius, end)[0], probe,
                                       source=mission.source)
        if refused is not None:
            fallback = refused.message
            dynamics = "point_mass"
            notes.append(f"{fallback}: the plan's own checks and the waypoint placement flew the point-mass model "
                         f"instead of the {check_dynamics} asked for")
    if turn.track_following:
        key = (radius, moves, tuple(replay.first_sensed_depth))
        if key not in placed:  # a margin retry that finds the same path places the same waypoints
            placed[key] = _place_for_track(mission, frame, scenario, poses_m, moves, radius, turn, waypoints, home,
                                           lead_in if lead_in is not None else LEAD_IN_L1 * turn.l1_m, acc_cap,
                                           end, guidance, deadline, dynamics)
        placement = placed[key]
        waypoints = placement.waypoints
        flown = [target_coverage(placement.track_poses, None, t, mission.sensor.length_m,
                                 mission.sensor.width_m, radius) for t in targets_m]
        chk = placement.check
        model_missed = [mission.targets[i].name for i, c in enumerate(flown) if not c.seen]
        thin = [mission.targets[i].name for i, c in enumerate(flown) if c.seen and c.margin_m < MODEL_MARGIN_FLOOR_M]
        worst_m = [c.margin_m for c in flown]  # the smallest margin of each target in every wind flown
        range_missed: list[str] = []
        if has_range(mission.wind):
            wind_cases = _fly_wind_range(mission, frame, waypoints, home, radius, end, guidance, targets_m,
                                         dynamics)
            worst_m = [min(w, *(c.margins_m[i] for c in wind_cases)) for i, w in enumerate(worst_m)]
            names = [t.name for t in mission.targets]
            range_missed = [names[i] for i, w in enumerate(worst_m) if w < 0.0 and names[i] not in model_missed]
            thin += [names[i] for i, w in enumerate(worst_m)
                     if 0.0 <= w < MODEL_MARGIN_FLOOR_M and names[i] not in thin and names[i] not in model_missed]
        label = DYNAMICS_LABELS[dynamics]
        off_heading = abs(chk.start_heading_error_deg) > START_HEADING_TOLERANCE_DEG
        strayed = chk.max_offset_m > TRACK_TOLERANCE_R * radius or chk.saturated_s > MAX_SATURATED_S or off_heading
        # another attempt only when one as long as this one still fits before the deadline
        now = time.monotonic()
        in_time = deadline is None or now + (now - t_start - prep_s) <= deadline
        if (model_missed or range_missed or strayed or thin) and not in_time and moves_given is None:
            notes.append("the time budget allows no further planning attempt at another footprint margin or "
                         "turn radius")
        # a footprint misses or grazes a target (in the planned wind, or in one of its range), or
        # the track strays on this path: plan again at the same radius with the footprint shrunk by
        # what was missing (a little more; another path)
        deficit = (max(-w for w in worst_m if w < 0.0) if model_missed or range_missed
                   else max((MODEL_MARGIN_FLOOR_M - w for w in worst_m if w < MODEL_MARGIN_FLOOR_M), default=0.0))
        tried = (*_tried_margins_m, _extra_margin_m)
        extra = next_margin_m(_extra_margin_m, deficit, tried)
        if (model_missed or range_missed or strayed or thin) and in_time and moves_given is None \
                and mission.sensor.planning_margin_m is None and extra is not None:
            try:
                pm = plan_mission(mission, algorithm=algorithm, time_limit_s=time_limit_s, turn_radius=mode,
                                  deadline=deadline, check_dynamics=check_dynamics, _retry=_retry,
                                  _extra_margin_m=extra, _tried_margins_m=tried, _placed=placed)
            except PlanningError:
                pm = None
            if pm is not None:
                what = (f"missed {', '.join(model_missed)} by up to {deficit:.1f} m" if model_missed
                        else f"missed {', '.join(range_missed)} in the wind range by up to {deficit:.1f} m"
                        if range_missed
                        else f"saw {', '.join(thin)} with less than {MODEL_MARGIN_FLOOR_M:g} m of margin" if thin
                        else f"held the bank limit for {chk.saturated_s:.1f} s" if chk.saturated_s > MAX_SATURATED_S
                        else f"met the start heading {chk.start_heading_error_deg:+.1f} deg off" if off_heading
                        else f"strayed {chk.max_offset_m:.1f} m from the planned path")
                why = (f"turn radius {radius:.1f} m: the flight-model track {what}; planned again with the "
                       f"footprint shrunk by {pm.planning_margin_m:.1f} m a side")
                return replace(pm, notes=(why, *pm.notes))
        bad = strayed or bool(model_missed)
        if bad and in_time and (mode == "tight" or _retry) and moves_given is None and _retry < TIGHT_RETRIES:
            wider = radius * TIGHT_RETRY_FACTOR
            pm = plan_mission(mission, algorithm=algorithm, time_limit_s=time_limit_s, turn_radius=wider,
                              deadline=deadline, check_dynamics=check_dynamics, _retry=_retry + 1, _placed=placed)
            why = (f"tight radius {radius:.1f} m: the flight-model track strayed {chk.max_offset_m:.1f} m "
                   f"from the planned path (0.1 R = {TRACK_TOLERANCE_R * radius:.1f} m)"
                   + (f" and held the bank limit for {chk.saturated_s:.1f} s" if chk.saturated_s > MAX_SATURATED_S
                      else "")
                   + (f" and met the start heading {chk.start_heading_error_deg:+.1f} deg off" if off_heading else "")
                   + (f" and missed {', '.join(model_missed)}" if model_missed else "")
                   + f"; planned again at {wider:.1f} m")
            return replace(pm, turn=replace(pm.turn, reason=why + "; " + pm.turn.reason),
                           notes=(why, *pm.notes))
        if model_missed:
            worst = ", ".join(f"{mission.targets[i].name} (margin {c.margin_m:.1f} m)"
                              for i, c in enumerate(flown) if not c.seen)
            raise PlanningError(f"{mission.source}: the flight model's track with track-following waypoints "
                                f"misses {worst} at turn radius {radius:.1f} m (track within "
                                f"{chk.max_offset_m:.1f} m of the planned path)")
        if chk.max_offset_m > TRACK_TOLERANCE_R * radius:
            notes.append(f"the flight-model track strays {chk.max_offset_m:.1f} m from the planned path, more "
                         f"than 0.1 R = {TRACK_TOLERANCE_R * radius:.1f} m: a larger turn radius would be "
                         f"followed more closely")
        if thin:
            notes.append(f"the {label} sees {', '.join(thin)} with less than {MODEL_MARGIN_FLOOR_M:g} m of "
                         f"margin{' in some wind of the range' if wind_cases else ''}"
                         + (": ArduPlane SITL flew up to 5.5 m less (docs/FLIGHT_MODEL.md)"
                            if dynamics == "point_mass" else ""))
        if wind_cases:
            notes.append(describe_range(mission.wind, wind_cases, [t.name for t in mission.targets]))
        if off_heading:
            notes.append(f"the flight model meets the start heading {chk.start_heading_error_deg:+.1f} deg off, more "
                         f"than {START_HEADING_TOLERANCE_DEG:g} deg: the path's first turn begins before the start")
        notes.append(f"track-following waypoints: {label} track within {chk.max_offset_m:.1f} m of the "
                     f"planned path (RMS {chk.rms_offset_m:.1f} m, {chk.iterations} placement flights), "
                     f"heading at the start {chk.start_heading_error_deg:+.1f} deg, max roll "
                     f"{chk.max_roll_deg:.0f} deg on the path / {chk.max_roll_outside_deg:.0f} deg outside")
    excess = 0.0 if turn.track_following else turn.expected_excess_m
    for i, c in enumerate(flown):
        if c.margin_m < excess:
            notes.append(f"target {mission.targets[i].name}: margin {c.margin_m:.1f} m is below the "
                         f"{excess:.1f} m the aircraft is expected to fly outside the arcs")
    items, seqs = _mission_items(mission, frame, waypoints, home, radius, end)
    waypoints = tuple(waypoints) + end.waypoints
    if len(items) > MAX_MISSION_ITEMS:
        raise InputError(f"the mission would have {len(items):,} items, more than {MAX_MISSION_ITEMS:,} "
                         f"({spacing.reason}): raise waypoints.cross_track_tolerance_m or max_spacing_deg",
                         source=mission.source, field="waypoints")
    return PlannedMission(mission=mission, frame=frame, turn=turn, spacing=spacing, scenario=scenario,
                          result=result, moves=moves, poses_m=poses_m, first_sensed_depth=first,
                          order=replay.order, targets_m=targets_m, waypoints=waypoints, items=items,
                          waypoint_seqs=seqs,
                          planned_coverage=tuple(hl_planned), flown_coverage=tuple(flown), home=home,
                          planning_margin_m=margin, notes=tuple(notes), placement=placement,
                          guidance=guidance, end=end, wind_range=wind_cases, check_dynamics=dynamics,
                          check_dynamics_fallback=fallback)


def _fly_wind_range(mission: Mission, frame: LocalFrame, waypoints: tuple[Waypoint, ...],
                    home: tuple[float, float, float], radius: float, end: MissionEnd, guidance: Any,
                    targets_m: tuple[tuple[float, float], ...], dynamics: CheckDynamics = DEFAULT_CHECK_DYNAMICS
                    ) -> tuple[WindCase, ...]:
    """The placed mission flown in the flight model (``dynamics``) across the mission's wind range
    (:mod:`lrta_mav.mission.windrange`), with the settings the placement flew it with."""
    from lrta_mav.mission.flightmodel import mission_config

    items, seqs = _mission_items(mission, frame, waypoints, home, radius, end)
    first = next(i for i, w in enumerate(waypoints) if w.depth == 0.0)
    last = max(i for i, w in enumerate(waypoints) if w.depth is not None)
    cfg = replace(mission_config(mission, guidance=guidance, dynamics=dynamics),
                  start_heading_deg=mission.start.heading_deg)
    return fly_range(items, cfg, frame, (seqs[first], seqs[last]), targets_m, mission.sensor.length_m,
                     mission.sensor.width_m, radius, range_winds(mission.wind))


def next_margin_m(extra_m: float, deficit_m: float, tried_m: tuple[float, ...]) -> float | None:
    """The extra footprint margin [m] of the next attempt at the same turn radius, or ``None``
    when every one was tried.

    First the deficit (what a missed or grazed target lacked) + 1 m more than ``extra_m``, at least
    :data:`MARGIN_RETRY_MIN_M` more; then, from the largest down, the steps of
    :data:`MARGIN_RETRY_MIN_M` up to ``MARGIN_RETRIES`` of them that were not tried. Every margin
    gives another path, and which of them the track follows is not monotonic in the margin:
    eight_targets at 10 m/s from 90 deg and R 74 m missed T3 by 8.4 m at 0 m, so the deficit
    asked for 9 m, where the track strayed 8 m; the path at 6 m, never tried before, was followed
    within 2.8 m with every target seen.
    """
    cap = MARGIN_RETRIES * MARGIN_RETRY_MIN_M
    grid = [k * MARGIN_RETRY_MIN_M for k in range(MARGIN_RETRIES, 0, -1)]
    for m in (min(extra_m + max(MARGIN_RETRY_MIN_M, deficit_m + 1.0), cap), *grid):
        if all(abs(m - t) > 1e-6 for t in tried_m):
            return m
    return None


#: Take-off: seconds past altitude / climb rate before the climb counts as done (TECS levels off).
TAKEOFF_SETTLE_S = 6.0
#: Straight flown after the estimated end of the climb before the approach turns [L1].
APPROACH_STRAIGHT_L1 = 1.5
#: Fraction of the measured track offset corrected per placement flight.
PLACEMENT_GAIN = 0.3
#: A waypoint is moved by the track's offset this far (in L1) *after* its station: the phase
#: lead that makes the placement converge (0: it stalled at 0.2 R on three_targets; -0.25 L1 to
#: -0.45 L1 converged to 0.03-0.05 R on the three example missions).
PLACEMENT_LEAD_L1 = -0.3
#: ``tight``: when the placement does not bring the track within 0.1 R, plan again at a radius
#: this much larger, at most this many times.
TIGHT_RETRY_FACTOR = 1.1
TIGHT_RETRIES = 3
#: Track-following: when the flight model's track follows the path but misses a target, plan again
#: at the same radius with the footprint shrunk by the deficit + 1 m (at least this much) more, up
#: to MARGIN_RETRIES x this in all, before a wider radius is tried [m].
MARGIN_RETRY_MIN_M = 3.0
MARGIN_RETRIES = 3
#: Track-following: the flight model may hold the bank limit on the path for at most this long [s]:
#: no headroom left, and ArduPlane SITL (which turned a little wider than the model in a 10 m/s
#: wind) looped where the model held it for 4.8 s (eight_targets, wind from 180 deg, R = 74 m).
MAX_SATURATED_S = 3.0
#: Track-following: a target the flight model sees with less margin than this is planned again
#: like a missed one (at the same radius, with the footprint shrunk) [m]. The model's margins were
#: up to 5.5 m more optimistic than ArduPlane SITL's; camera_survey at 10 m/s from 90 deg was
#: kept with +0.3 m in the model and SITL missed C5 by 5.2 m.
MODEL_MARGIN_FLOOR_M = 1.0
#: Track-following: largest allowed course error of the flight model at the start waypoint [deg].
#: Issue 12 asks for 5 deg on SITL; the model's error matched SITL's within 0.1 deg on the two
#: flights that missed it (eight_targets +5.6 and camera_survey -5.1, 10 m/s from 180 deg), and
#: 0.5 deg is kept for the difference.
START_HEADING_TOLERANCE_DEG = 4.5
#: Track-following waypoints: largest allowed offset of the flight model's track from the
#: planned path, as a fraction of the turn radius (issue 12: within 0.1 R).
TRACK_TOLERANCE_R = 0.1


def _place_for_track(mission: Mission, frame: LocalFrame, scenario: Scenario, poses_m: np.ndarray, moves: str,
                     radius: float,
                     turn: TurnRadius, waypoints: tuple[Waypoint, ...], home: tuple[float, float, float],
                     lead_in_m: float, acc_cap: float, end: MissionEnd | None = None, guidance: Any = None,
                     deadline: float | None = None, dynamics: CheckDynamics = DEFAULT_CHECK_DYNAMICS) -> Any:
    """Move the waypoints so that the flight model's track (vehicle model ``dynamics``) follows the
    planned path (no placement flight starts after ``deadline``, a ``time.monotonic()`` value)."""
    from lrta_mav.mission.flightmodel import mission_config
    from lrta_mav.mission.placement import (
        PathGeometry,
        approach_path,
        dubins_points,
        feedforward_offsets_m,
        gentle_radius_m,
        local_l1_m,
        path_with_stations,
        place_waypoints,
        with_steering_points,
    )

    # the approach: from the end of the take-off climb (on the start heading from home, as the
    # aircraft is launched) a Dubins path to the lead-in on gentle turns (GENTLE_BANK_FRACTION of
    # the bank limit at the largest ground speed), so no turn needs the bank limit;
    # a mission with a take-off leg (home form) climbs on the leg itself
    psi0 = float(poses_m[0, 2])
    we, wn = scenario_wind(mission)
    course0 = math.atan2(math.sin(psi0) + we, math.cos(psi0) + wn)  # ground course of the lead-in
    hx, hy = (float(v) for v in frame.to_local(home[0], home[1]))
    cfg = replace(mission_config(mission, guidance=guidance, dynamics=dynamics),
                  start_heading_deg=mission.start.heading_deg)
    # the take-off climbs on the start heading through the air and drifts with the wind: its end
    # is where the ground velocity (the model's true airspeed along the heading + wind) takes it
    w_e, w_n = mission.wind.velocity_en_m_s() if mission.wind.speed_m_s > 0 else (0.0, 0.0)
    tas = cfg.aircraft.airspeed_m_s
    g_e, g_n = tas * math.sin(psi0) + w_e, tas * math.cos(psi0) + w_n
    v = math.hypot(g_e, g_n)
    climb_course = math.atan2(g_e, g_n)
    climb_m = ((mission.altitude_m / mission.vehicle.climb_rate_m_s + TAKEOFF_SETTLE_S) * v
               if mission.mission.takeoff else 0.0)
    app_pts: list[tuple[float, float]] = []
    app_st: list[float] = []
    dense = None
    approach = mission.start.home is None
    if mission.start.home is not None:
        # the take-off leg (home form) is the lead-in when the climb, drifting with the wind, ends
        # far enough before the start, on its line and course; else an approach as below
        ex, ey = hx + climb_m * math.sin(climb_course), hy + climb_m * math.cos(climb_course)
        dx, dy = float(poses_m[0, 0]) - ex, float(poses_m[0, 1]) - ey
        along = dx * math.sin(course0) + dy * math.cos(course0)
        cross = dx * math.cos(course0) - dy * math.sin(course0)
        off = abs(math.remainder(climb_course - course0, 2.0 * math.pi))
        if along >= TIGHT_LEAD_IN_L1 * turn.l1_m and abs(cross) <= 0.1 * turn.l1_m and off <= math.radians(5.0):
            lead_in_m = along
        else:
            approach = True
            lead_in_m = TIGHT_LEAD_IN_L1 * turn.l1_m
            lx = float(poses_m[0, 0]) - lead_in_m * math.sin(course0)
            ly = float(poses_m[0, 1]) - lead_in_m * math.cos(course0)
            waypoints = (Waypoint(lx, ly, "lead_in", None), *waypoints)
    if approach:
        climb_m += APPROACH_STRAIGHT_L1 * turn.l1_m
        t_end = (hx + climb_m * math.sin(climb_course), hy + climb_m * math.cos(climb_course), climb_course)
        lead_pose = (float(poses_m[0, 0]) - lead_in_m * math.sin(course0),
                     float(poses_m[0, 1]) - lead_in_m * math.cos(course0), course0)
        r_app = max(radius, gentle_radius_m(tas + mission.wind.speed_m_s, cfg.guidance.roll_limit_deg,
                                            cfg.turn_efficiency, GENTLE_BANK_FRACTION))
        app = approach_path(t_end, lead_pose, r_app)
        app_pts = [(t_end[0], t_end[1])] + dubins_points(app, math.radians(15.0))[:-1]
        dense = app.sample(2.0)[:, :2]
        d_app = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(dense, axis=0).T))])
        app_st = [float(d_app[int(np.argmin(np.hypot(dense[:, 0] - x, dense[:, 1] - y)))]) for x, y in app_pts]
    pre_m = 0.0 if dense is None else float(np.sum(np.hypot(*np.diff(dense, axis=0).T)))
    track_at = ground_track_at(scenario, moves, radius) if any(scenario.wind) else None
    exit_w = waypoints[-1]
    exit_xy = (exit_w.x_m, exit_w.y_m) if exit_w.depth is None else None
    line, station, depth_of, runs = path_with_stations(poses_m, moves, radius, lead_in_m, dense, track_at, course0,
                                                       exit_xy=exit_xy)
    end_station = station(float(len(moves)))
    geom = PathGeometry.from_polyline(line)
    g = cfg.guidance
    vn, ve = cfg.wind.velocity_ne()
    flow: dict[str, Any] = {"airspeed_m_s": cfg.aircraft.airspeed_m_s, "wind_en_m_s": (ve, vn),
                            "navl1_period_s": g.navl1_period_s, "navl1_damping": g.navl1_damping}

    wps, stations = with_steering_points(waypoints, station, depth_of, runs, turn.l1_m, lead_in_m,
                                         app_pts, app_st, exit_station_m=None if exit_xy is None else runs[-1][1])
    start_index = next(i for i, w in enumerate(wps) if w.depth == 0.0)

    def items_of(ws: tuple[Waypoint, ...]) -> tuple[tuple[MissionItem, ...], tuple[int, ...]]:
        return _mission_items(mission, frame, ws, home, radius, end)

    movable_st = np.array([s_ for s_ in stations if s_ is not None], dtype=np.float64)
    # first guess: the L1 law's inverse on the path's local curvature (feedforward_offsets_m); the
    # approach and the lead-in start on the path
    init = feedforward_offsets_m(geom, movable_st, **flow)
    init[movable_st < pre_m + 0.5 * lead_in_m] = 0.0
    init = np.clip(init, -0.75 * radius, 0.75 * radius)
    # the phase lead in L1 of the local ground speed (it changes with the course in wind)
    shift = PLACEMENT_LEAD_L1 * local_l1_m(geom, movable_st, **flow)
    return place_waypoints(wps, stations, geom, items_of, cfg, start_heading_rad=float(poses_m[0, 2]),
                           l1_m=turn.l1_m, acceptance_cap_m=acc_cap, tolerance_m=0.5 * TRACK_TOLERANCE_R * radius,
                           measure_from_m=pre_m + lead_in_m, start_index=start_index,
                           max_offset_m=0.75 * radius, gain=PLACEMENT_GAIN, frame=frame,
                           window_shift_m=shift, initial_offsets_m=init, measure_to_m=end_station,
                           end_index=max(i for i, w in enumerate(wps) if w.depth is not None),
                           deadline=deadline)


def plan_mission_file(path: str | os.PathLike[str], *, algorithm: str | None = None,
                      time_limit_s: float | None = None, moves: str | None = None,
                      turn_radius: str | float | None = None, deadline: float | None = None,
                      wind_margin: tuple[float, float] | None = None,
                      check_dynamics: CheckDynamics = DEFAULT_CHECK_DYNAMICS) -> PlannedMission:
    """Load, validate and plan a mission file (see :func:`plan_mission`).

    ``wind_margin`` = ``(direction_margin_deg, speed_margin_m_s)`` replaces the file's
    ``wind.direction_margin_deg`` and ``wind.speed_margin_m_s`` (checked against their ranges).

    Raises
    ------
    InputError
        The file is bad (names file, field and value), or ``wind_margin`` is out of range
        (field ``wind.direction_margin_deg`` or ``wind.speed_margin_m_s``).
    PlanningError
        See :func:`plan_mission`.
    """
    mission = load_mission(path)
    if wind_margin is not None:
        from lrta_mav.mission.schema import RANGES

        for name, v in zip(("direction_margin_deg", "speed_margin_m_s"), wind_margin, strict=True):
            rng = RANGES[f"wind.{name}"]
            if not (math.isfinite(v) and rng.contains(v)):
                raise InputError(f"must be in {rng.text()}", field=f"wind.{name}", value=v)
        mission = replace(mission, wind=replace(mission.wind, direction_margin_deg=float(wind_margin[0]),
                                                speed_margin_m_s=float(wind_margin[1])))
    return plan_mission(mission, algorithm=algorithm, time_limit_s=time_limit_s, moves=moves,
                        turn_radius=turn_radius, deadline=deadline, check_dynamics=check_dynamics)
