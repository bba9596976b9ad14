"""Parameters of the flight model: the airframe, the autopilot's guidance settings and the wind.

All values are plain frozen dataclasses (no module globals); names carry their units. The
guidance names follow the ArduPlane parameters they stand for (``NAVL1_PERIOD`` ->
:attr:`GuidanceParams.navl1_period_s`, ...), with ArduPlane's firmware defaults unless noted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

#: Standard gravity [m/s^2] (the value ArduPilot uses).
GRAVITY_M_S2 = 9.80665


@dataclass(frozen=True)
class AircraftParams:
    """The airframe as the flight model sees it.

    The defaults of the roll and turn terms are the values calibrated against the recorded
    ArduPlane 4.6 SITL flights (docs/FLIGHT_MODEL.md); airspeed and bank limit are ArduPlane's
    AIRSPEED_CRUISE and its default ROLL_LIMIT_DEG.

    Attributes
    ----------
    airspeed_m_s : float
        True airspeed held in cruise [m/s].
    roll_limit_deg : float
        Bank-angle limit (``ROLL_LIMIT_DEG``) [deg].
    roll_rate_limit_deg_s : float
        Largest roll rate the airframe achieves [deg/s].
    roll_time_constant_s : float
        First-order lag of the achieved bank angle behind the demanded one [s].
    climb_rate_m_s : float
        Largest climb rate (``TECS_CLMB_MAX``) [m/s].
    sink_rate_m_s : float
        Largest sink rate (``TECS_SINK_MAX``) [m/s].
    turn_efficiency : float
        Achieved turn rate as a fraction of the coordinated-turn rate ``g tan(phi) / V`` [-]
        (1 for a perfectly coordinated turn). The ArduPlane SITL "plane" recorded in
        ``sitl_recordings`` turned at about 0.8 of it at every bank angle (steady circles:
        mean roll 13-28 deg where 10-24 deg would do; see docs/FLIGHT_MODEL.md).
    turn_speed_gain : float
        Rise of the true airspeed in a banked turn: ``V = V0 (1 + gain (1 / cos(phi) - 1))`` [-].
        The recorded ArduPlane flights gained 3-4 % ground speed at 36-45 deg of bank (TECS
        holding energy); 0 keeps the speed constant.
    """

    airspeed_m_s: float = 22.0
    roll_limit_deg: float = 45.0
    roll_rate_limit_deg_s: float = 60.0
    roll_time_constant_s: float = 0.5
    climb_rate_m_s: float = 5.0
    sink_rate_m_s: float = 5.0
    turn_efficiency: float = 0.8
    turn_speed_gain: float = 0.15

    def turn_radius_m(self) -> float:
        """Bank-limited turn radius ``V^2 / (g tan(phi_max))`` in still air [m]."""
        return self.airspeed_m_s ** 2 / (GRAVITY_M_S2 * math.tan(math.radians(self.roll_limit_deg)))


@dataclass(frozen=True)
class GuidanceParams:
    """ArduPlane-like navigation settings.

    Attributes
    ----------
    navl1_period_s : float
        ``NAVL1_PERIOD`` [s] (firmware default 17).
    navl1_damping : float
        ``NAVL1_DAMPING`` [-].
    navl1_xtrack_i : float
        ``NAVL1_XTRACK_I`` cross-track integrator gain [1/s]; 0 disables it.
    l1_gain : float or None
        Gain ``K`` of the lateral law ``a = K V^2 / L1 sin(eta)``; ``None`` uses ArduPilot's
        ``4 * NAVL1_DAMPING^2``.
    wp_radius_m : float
        ``WP_RADIUS`` [m]: default acceptance radius (scaled by the turn angle, see
        :func:`lrta_mav.sim.l1.turn_distance`) for items whose param2 is 0.
    loiter_radius_m : float
        ``WP_LOITER_RAD`` [m]: RTL / loiter circle radius (positive: clockwise).
    nav_rate_hz : float
        Rate of the navigation update (L1 and waypoint checks) [Hz]; ArduPlane runs it at 10.
    """

    navl1_period_s: float = 17.0
    navl1_damping: float = 0.75
    navl1_xtrack_i: float = 0.02
    l1_gain: float | None = None
    wp_radius_m: float = 90.0
    loiter_radius_m: float = 80.0
    nav_rate_hz: float = 10.0

    @property
    def k_l1(self) -> float:
        """The gain ``K`` actually used."""
        return 4.0 * self.navl1_damping ** 2 if self.l1_gain is None else self.l1_gain

    def l1_distance_m(self, ground_speed_m_s: float) -> float:
        """``L1 = 0.3183 * NAVL1_DAMPING * NAVL1_PERIOD * V_ground`` [m]."""
        return 0.3183099 * self.navl1_damping * self.navl1_period_s * ground_speed_m_s


@dataclass(frozen=True)
class Wind:
    """A steady, horizontally uniform wind.

    Attributes
    ----------
    speed_m_s : float
        Wind speed [m/s].
    from_deg : float
        Direction the wind blows *from*, clockwise from North [deg] (meteorological).
    """

    speed_m_s: float = 0.0
    from_deg: float = 0.0

    def velocity_ne(self) -> tuple[float, float]:
        """Air-mass velocity (North, East) [m/s]."""
        a = math.radians(self.from_deg)
        return -self.speed_m_s * math.cos(a), -self.speed_m_s * math.sin(a)


@dataclass(frozen=True)
class SimConfig:
    """Everything one simulated flight needs besides the mission.

    Attributes
    ----------
    aircraft, guidance, wind : see the classes.
    dt_s : float
        Integration step [s].
    telemetry_rate_hz : float
        Rate of the position/attitude telemetry [Hz].
    max_time_s : float
        Hard stop for the flight [s].
    rtl_laps : float
        Circles flown round home after RTL (or an unlimited loiter) before the flight ends.
    start_heading_deg : float or None
        Heading at take-off [deg]; ``None`` points at the first waypoint.
    start_epoch_s : float
        Unix time of the first telemetry record [s] (fixed so that output is reproducible).
    """

    aircraft: AircraftParams = field(default_factory=AircraftParams)
    guidance: GuidanceParams = field(default_factory=GuidanceParams)
    wind: Wind = field(default_factory=Wind)
    dt_s: float = 0.02
    telemetry_rate_hz: float = 10.0
    max_time_s: float = 7200.0
    rtl_laps: float = 1.0
    start_heading_deg: float | None = None
    start_epoch_s: float = 1_767_225_600.0
