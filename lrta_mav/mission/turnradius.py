"""The turn radius the planner uses: the radius ArduPlane really flies from plain waypoints.

Rule (derived in docs/MISSIONS.md from the ArduPlane 4.6 SITL arc-tracking calibration):

- ``V = airspeed + wind`` (the largest ground speed), ``L1 = NAVL1_DAMPING * NAVL1_PERIOD * V / pi``
  (:func:`lrta_mav.guidance.l1_distance_m`).
- With waypoints every 15 deg on a circle of commanded radius ``R`` the aircraft flies radius
  ``r`` with ``r (r - R) = L1^2 / 2`` (fit residual 1.5 m over 10 circles); ``r <= 1.1 R`` needs
  ``R >= sqrt(0.5 / 0.11) L1 = 2.13 L1`` (the *guidance floor*).
- The airframe floor is ``1.5 V^2 / (g tan(bank_limit))`` (the calibration saw the model fail
  below about 1.3x the bank-limited radius), or ``min_turn_radius_m`` when the file gives it.
- Planning radius = ``max(guidance floor, airframe floor) * (1 + turn_radius_margin)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from lrta_mav import guidance as gd
from lrta_mav.guidance import K_TRACK_15DEG, flown_radius_m
from lrta_mav.mission.schema import Guidance, Mission, PlannerOptions, Vehicle

#: Relative radius error accepted: flown radius within 10 % of the commanded one.
RADIUS_TOLERANCE = 0.10
#: R >= GUIDANCE_FLOOR_FACTOR * L1 keeps r <= 1.1 R: k L1^2 = r (r - R) <= 1.1 R * 0.1 R gives 2.13.
GUIDANCE_FLOOR_FACTOR = math.sqrt(K_TRACK_15DEG / ((1.0 + RADIUS_TOLERANCE) * RADIUS_TOLERANCE))
#: Margin over the bank-limited radius so the controller keeps spare bank.
BANK_FLOOR_FACTOR = 1.5


def mission_guidance(mission: Mission, base: gd.Guidance | None = None) -> gd.Guidance:
    """The autopilot settings a mission file asks for, as the shared :class:`lrta_mav.guidance.Guidance`.

    ``vehicle.airspeed_m_s`` -> ``AIRSPEED_CRUISE``, ``vehicle.bank_limit_deg`` -> ``ROLL_LIMIT_DEG``
    (kept from ``base`` when the file gives ``min_turn_radius_m`` instead), ``guidance.NAVL1_PERIOD``,
    ``NAVL1_DAMPING``, ``WP_RADIUS``, ``YAW2SRV_DAMP/INT/SLIP`` and ``RTL_RADIUS`` when given;
    everything else from ``base`` (ArduPlane's defaults). The plan may choose ``RTL_RADIUS``
    itself (:attr:`lrta_mav.mission.pipeline.PlannedMission.guidance`).
    This is the one place that maps a mission file to autopilot settings.
    """
    g = base or gd.Guidance()
    v, mg = mission.vehicle, mission.guidance
    g = replace(g, airspeed_cruise_m_s=v.airspeed_m_s, navl1_period_s=mg.navl1_period_s,
                navl1_damping=mg.navl1_damping, wp_radius_m=mg.wp_radius_m, yaw2srv_damp=mg.yaw2srv_damp,
                yaw2srv_int=mg.yaw2srv_int, yaw2srv_slip=mg.yaw2srv_slip)
    if mg.rtl_radius_m is not None:
        g = replace(g, rtl_radius_m=mg.rtl_radius_m)
    if v.bank_limit_deg is not None:
        g = replace(g, roll_limit_deg=v.bank_limit_deg)
    return g


def l1_distance_m(guidance: Guidance, ground_speed_m_s: float) -> float:
    """ArduPlane's L1 distance for a mission file's guidance section [m] (:func:`lrta_mav.guidance.l1_distance_m`)."""
    return gd.l1_distance_m(guidance.navl1_period_s, guidance.navl1_damping, ground_speed_m_s)


@dataclass(frozen=True)
class TurnRadius:
    """The planning radius and how it was chosen.

    Attributes
    ----------
    radius_m : float
        Planning (and commanded) turn radius [m].
    ground_speed_m_s : float
        Airspeed + wind used in the rule [m/s].
    l1_m : float
        ArduPlane L1 distance at that speed [m].
    guidance_floor_m : float
        ``2.13 L1`` [m].
    airframe_floor_m : float
        ``1.5 V^2/(g tan bank)`` or ``min_turn_radius_m`` [m].
    bank_radius_m : float or None
        Plain bank-limited radius ``V^2/(g tan bank)`` [m] (None if a minimum radius was given).
    binding : str
        ``guidance`` or ``airframe``: which floor set the radius.
    expected_flown_radius_m : float
        Radius the model predicts ArduPlane flies round waypoints on ``radius_m`` [m].
    reason : str
        One sentence: the radius and why.
    suggestions : tuple of str
        Autopilot or airframe settings that would allow a tighter radius.
    track_following : bool
        The waypoints are placed so the flown track follows the arcs (tight radius), rather
        than on the arcs.
    """

    radius_m: float
    ground_speed_m_s: float
    l1_m: float
    guidance_floor_m: float
    airframe_floor_m: float
    bank_radius_m: float | None
    binding: str
    expected_flown_radius_m: float
    reason: str
    suggestions: tuple[str, ...]
    track_following: bool = False

    @property
    def expected_excess_m(self) -> float:
        """How far outside the planned arcs the aircraft is expected to fly [m]."""
        return self.expected_flown_radius_m - self.radius_m


def planning_turn_radius(vehicle: Vehicle, guidance: Guidance) -> TurnRadius:
    """Apply the turn-radius rule (module docstring) to a vehicle and its guidance settings.

    Parameters
    ----------
    vehicle : Vehicle
        Airspeed [m/s], bank limit [deg] or minimum radius [m], margin, wind [m/s].
    guidance : Guidance
        NAVL1_PERIOD [s], NAVL1_DAMPING, WP_RADIUS [m].

    Returns
    -------
    TurnRadius
    """
    v = vehicle.airspeed_m_s + vehicle.wind_m_s
    l1 = l1_distance_m(guidance, v)
    guidance_floor = GUIDANCE_FLOOR_FACTOR * l1
    bank_radius: float | None
    if vehicle.bank_limit_deg is not None:
        bank_radius = gd.bank_limited_radius_m(v, vehicle.bank_limit_deg)
        airframe_floor = BANK_FLOOR_FACTOR * bank_radius
        airframe_why = (f"1.5 x the bank-limited radius V^2/(g tan {vehicle.bank_limit_deg:g} deg) = "
                        f"1.5 x {bank_radius:.1f} m")
    else:
        assert vehicle.min_turn_radius_m is not None
        bank_radius = None
        airframe_floor = vehicle.min_turn_radius_m
        airframe_why = "the vehicle's min_turn_radius_m"
    margin = 1.0 + vehicle.turn_radius_margin
    binding = "guidance" if guidance_floor >= airframe_floor else "airframe"
    base = max(guidance_floor, airframe_floor)
    radius = base * margin
    speed_txt = f"V = {vehicle.airspeed_m_s:g} m/s airspeed" + (
        f" + {vehicle.wind_m_s:g} m/s wind" if vehicle.wind_m_s else "")
    l1_txt = (f"L1 = NAVL1_DAMPING {guidance.navl1_damping:g} x NAVL1_PERIOD "
              f"{guidance.navl1_period_s:g} s x {v:g} m/s / pi = {l1:.1f} m")
    if binding == "guidance":
        why = (f"ArduPlane's L1 guidance floor 2.13 L1 = {guidance_floor:.1f} m ({l1_txt}; {speed_txt}); "
               f"below it, arcs flown from 15-deg waypoints come out more than 10 % wider. "
               f"Airframe floor {airframe_floor:.1f} m ({airframe_why}) is lower")
    else:
        why = (f"airframe floor {airframe_floor:.1f} m ({airframe_why}; {speed_txt}); "
               f"the L1 guidance floor 2.13 L1 = {guidance_floor:.1f} m ({l1_txt}) is lower")
    reason = f"turn radius {radius:.1f} m = {base:.1f} m x (1 + margin {vehicle.turn_radius_margin:g}): {why}"

    suggestions: list[str] = []
    coeff = GUIDANCE_FLOOR_FACTOR * gd.L1_FACTOR * v  # guidance floor per (damping * period)
    if binding == "guidance":
        period = airframe_floor / (coeff * guidance.navl1_damping)
        untested = "; below the 7-20 s range the calibration flew" if period < 7.0 else ""
        suggestions.append(
            f"NAVL1_PERIOD {period:.1f} (now {guidance.navl1_period_s:g}{untested}) would lower the guidance "
            f"floor to the airframe floor, planning radius {airframe_floor * margin:.1f} m "
            f"(flight-test a new NAVL1_PERIOD before relying on it)")
        if guidance.navl1_damping > 0.6:
            floor = coeff * 0.6 * guidance.navl1_period_s
            suggestions.append(f"NAVL1_DAMPING 0.6 (now {guidance.navl1_damping:g}) would give a guidance "
                               f"floor of {max(floor, airframe_floor):.1f} m")
    else:
        if vehicle.bank_limit_deg is not None:
            tan_needed = BANK_FLOOR_FACTOR * v * v / (gd.GRAVITY_M_S2 * max(guidance_floor, 1e-9))
            bank_needed = math.degrees(math.atan(tan_needed))
            if bank_needed < 85.0:
                suggestions.append(
                    f"ROLL_LIMIT_DEG {bank_needed:.0f} (now {vehicle.bank_limit_deg:g}) would lower the "
                    f"airframe floor to the guidance floor, planning radius {guidance_floor * margin:.1f} m")
        else:
            suggestions.append(f"a vehicle able to turn at {guidance_floor:.1f} m would allow "
                               f"{guidance_floor * margin:.1f} m")
    suggestions.append("a lower airspeed shrinks both floors (guidance ~ V, bank ~ V^2)")
    return TurnRadius(radius_m=radius, ground_speed_m_s=v, l1_m=l1, guidance_floor_m=guidance_floor,
                      airframe_floor_m=airframe_floor, bank_radius_m=bank_radius, binding=binding,
                      expected_flown_radius_m=flown_radius_m(radius, l1), reason=reason,
                      suggestions=tuple(suggestions))


#: ``planner.turn_radius`` choices: the calibrated L1 rule above, or the tight radius flown
#: with track-following waypoints (docs/MISSIONS.md, "Turn radius").
TURN_RADIUS_MODES = ("guidance", "tight")
#: The documented default (the mission file's ``planner.turn_radius`` default).
DEFAULT_TURN_RADIUS = PlannerOptions().turn_radius


#: Tight radius: at least this many times the smallest radius the airframe can fly at all (its
#: achieved turn rate at the bank limit and its true airspeed, flight model): the track needs
#: spare bank to follow the path within 0.1 R. The SITL plane with its sideslip controller on
#: (turn efficiency 1.0, 23.5 m/s true airspeed: 56 m at 45 deg) followed three_targets at 74.0 m
#: = 1.31 x that within 7.3 m (0.098 R) on ArduPlane SITL in still air and at 10 m/s from
#: four directions, in two sets of flights (benchmarks/results/sitl_flights_tight.md and
#: sitl_dynamics.md); without it (turn efficiency 0.8: 71 m)
#: 1.3 x is 92 m.
TRACK_BANK_HEADROOM = 1.3


def tight_turn_radius(vehicle: Vehicle, guidance: Guidance, radius_m: float | None = None,
                      wind_m_s: float = 0.0, airframe_min_radius_m: float | None = None) -> TurnRadius:
    """The tight planning radius: ``1.5 x`` the bank-limited radius, and at least
    ``TRACK_BANK_HEADROOM`` times the airframe's real minimum radius (or ``radius_m``, not below
    ``1.5 x`` the bank-limited radius).

    The waypoints are then placed so that the track ArduPlane flies, not the waypoint polyline,
    follows the planned path (:mod:`lrta_mav.mission.placement`), so the L1 guidance floor
    ``2.13 L1`` does not bind. The bank-limited radius is the air-relative one,
    ``V_air^2 / (g tan(bank_limit))`` (the planner's arcs are air-relative in wind); L1 is
    taken at the largest ground speed ``V_air + wind``.

    Parameters
    ----------
    vehicle, guidance : Vehicle, Guidance
        From the mission file.
    radius_m : float, optional
        A radius asked for [m]; ``None`` = ``1.5 x`` the bank-limited radius.
    wind_m_s : float
        Wind speed [m/s] (largest of the mission's ``wind`` and ``vehicle.wind_m_s``).
    airframe_min_radius_m : float, optional
        The smallest radius the airframe flies at the bank limit [m] (the flight model's: true
        airspeed and achieved turn rate, ``V_tas^2 / (eta g tan(bank_limit))``).

    Raises
    ------
    ValueError
        ``radius_m`` below the airframe floor (the message says the floor).
    """
    v_air = vehicle.airspeed_m_s
    v = v_air + max(wind_m_s, vehicle.wind_m_s)
    l1 = l1_distance_m(guidance, v)
    if vehicle.bank_limit_deg is not None:
        bank_radius: float | None = gd.bank_limited_radius_m(v_air, vehicle.bank_limit_deg)
        assert bank_radius is not None
        floor = BANK_FLOOR_FACTOR * bank_radius
        floor_why = (f"1.5 x the bank-limited radius V^2/(g tan {vehicle.bank_limit_deg:g} deg) = 1.5 x "
                     f"{bank_radius:.1f} m at {v_air:g} m/s airspeed")
    else:
        assert vehicle.min_turn_radius_m is not None
        bank_radius = None
        floor = vehicle.min_turn_radius_m
        floor_why = "the vehicle's min_turn_radius_m"
    if radius_m is not None and radius_m < floor - 1e-9:
        raise ValueError(f"{radius_m:g} m is below the airframe floor {floor:.1f} m ({floor_why})")
    if radius_m is None and airframe_min_radius_m is not None \
            and TRACK_BANK_HEADROOM * airframe_min_radius_m > floor:
        floor = TRACK_BANK_HEADROOM * airframe_min_radius_m
        floor_why = (f"{TRACK_BANK_HEADROOM:g} x the {airframe_min_radius_m:.1f} m the airframe flies at the "
                     f"bank limit (flight model: true airspeed, achieved turn rate), above 1.5 x the "
                     f"bank-limited radius {BANK_FLOOR_FACTOR * (bank_radius or 0.0):.1f} m: the track needs "
                     f"spare bank to follow the arcs")
    radius = floor if radius_m is None else radius_m
    reason = (f"turn radius {radius:.1f} m (tight: {'asked for' if radius_m is not None else floor_why}); "
              f"waypoints placed so that the flown track follows the planned arcs (L1 = {l1:.1f} m; "
              f"the guidance floor 2.13 L1 = {GUIDANCE_FLOOR_FACTOR * l1:.1f} m applies to plain "
              f"waypoints on the arc only)")
    return TurnRadius(radius_m=radius, ground_speed_m_s=v, l1_m=l1,
                      guidance_floor_m=GUIDANCE_FLOOR_FACTOR * l1, airframe_floor_m=floor,
                      bank_radius_m=bank_radius, binding="airframe (track-following waypoints)",
                      expected_flown_radius_m=radius, reason=reason,
                      suggestions=("a lower airspeed shrinks the bank-limited radius (~ V^2)",),
                      track_following=True)
