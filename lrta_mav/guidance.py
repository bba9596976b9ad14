"""Guidance facts shared by the mission layer, the flight model, the mock and the uplink checks.

One home for the ArduPlane settings a mission is planned for and flown with (the
:class:`Guidance` record, named after the ArduPlane parameters it stands for), for ArduPlane's
L1 distance ``L1 = (1/pi) * NAVL1_DAMPING * NAVL1_PERIOD * V_ground`` (``AP_L1_Control``:
``L1 = damping * period * V / pi``; often written with the rounded factor 0.3183), for standard
gravity and for the bank-limited turn radius ``V^2 / (g tan(phi))``.

This module is a shared layer: it imports nothing of the stages (mission, sim, mock, uplink).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

#: Standard gravity [m/s^2] (the value ArduPilot uses, ``GRAVITY_MSS``).
GRAVITY_M_S2 = 9.80665
#: ArduPlane's L1 distance per (NAVL1_DAMPING * NAVL1_PERIOD * ground speed): exactly 1/pi.
L1_FACTOR = 1.0 / math.pi

#: ArduPlane firmware defaults of the parameters in :class:`Guidance`.
ARDUPLANE_NAVL1_PERIOD_S = 17.0
ARDUPLANE_NAVL1_DAMPING = 0.75
ARDUPLANE_NAVL1_XTRACK_I = 0.02
ARDUPLANE_WP_RADIUS_M = 90.0
ARDUPLANE_WP_LOITER_RAD_M = 80.0
ARDUPLANE_ROLL_LIMIT_DEG = 45.0
ARDUPLANE_AIRSPEED_CRUISE_M_S = 22.0
ARDUPLANE_RTL_RADIUS_M = 0.0
#: ArduPlane's sideslip controller (``AP_YawController``): ``YAW2SRV_DAMP`` 0 switches it off.
ARDUPLANE_YAW2SRV_DAMP = 0.0
ARDUPLANE_YAW2SRV_INT = 0.0
ARDUPLANE_YAW2SRV_SLIP = 0.0


def l1_distance_m(navl1_period_s: float, navl1_damping: float, ground_speed_m_s: float) -> float:
    """ArduPlane's L1 distance ``(1/pi) * NAVL1_DAMPING * NAVL1_PERIOD * V_ground`` [m].

    Parameters
    ----------
    navl1_period_s : float
        ``NAVL1_PERIOD`` [s].
    navl1_damping : float
        ``NAVL1_DAMPING`` [-].
    ground_speed_m_s : float
        Ground speed [m/s].
    """
    return L1_FACTOR * navl1_damping * navl1_period_s * ground_speed_m_s


def bank_limited_radius_m(speed_m_s: float, bank_limit_deg: float) -> float:
    """Radius of a coordinated level turn at the bank limit, ``V^2 / (g tan(phi))`` [m].

    Parameters
    ----------
    speed_m_s : float
        Speed [m/s] (airspeed in still air; the largest ground speed in wind).
    bank_limit_deg : float
        Bank limit ``phi`` [deg], in (0, 90).
    """
    return speed_m_s * speed_m_s / (GRAVITY_M_S2 * math.tan(math.radians(bank_limit_deg)))


#: Model constant of ``r (r - R) = k L1^2`` for waypoints every 15 deg on an arc (ArduPlane 4.6 SITL
#: calibration, least-squares k = 0.501; docs/FLIGHT_MODEL.md).
K_TRACK_15DEG = 0.5


def flown_radius_m(commanded_radius_m: float, l1_m: float, k: float = K_TRACK_15DEG) -> float:
    """Radius ArduPlane flies round waypoints on a circle of ``commanded_radius_m``: ``r (r - R) = k L1^2`` [m]."""
    r = commanded_radius_m
    return r / 2.0 + math.sqrt(r * r / 4.0 + k * l1_m * l1_m)


@dataclass(frozen=True)
class Guidance:
    """The autopilot settings a mission is planned for and flown with (ArduPlane names).

    Attributes
    ----------
    navl1_period_s : float
        ``NAVL1_PERIOD`` [s].
    navl1_damping : float
        ``NAVL1_DAMPING`` [-].
    navl1_xtrack_i : float
        ``NAVL1_XTRACK_I`` cross-track integrator gain [1/s].
    wp_radius_m : float
        ``WP_RADIUS`` [m].
    loiter_radius_m : float
        ``WP_LOITER_RAD`` [m] (positive: clockwise).
    roll_limit_deg : float
        ``ROLL_LIMIT_DEG`` [deg].
    airspeed_cruise_m_s : float
        ``AIRSPEED_CRUISE`` [m/s]: an equivalent airspeed (EAS) that ArduPlane's TECS holds; the
        true airspeed is larger by the site's EAS-to-TAS ratio.
    rtl_radius_m : float
        ``RTL_RADIUS`` [m]: the circle flown round home in RTL (positive: clockwise); 0 =
        ``WP_LOITER_RAD``.
    yaw2srv_damp, yaw2srv_int, yaw2srv_slip : float
        ``YAW2SRV_DAMP``, ``YAW2SRV_INT``, ``YAW2SRV_SLIP``: ArduPlane's sideslip controller
        (rudder from yaw rate and lateral acceleration). All three above 0 = turns coordinated by
        the rudder (:attr:`sideslip_control`); ``YAW2SRV_DAMP`` 0 (the firmware default) switches
        it off.
    """

    navl1_period_s: float = ARDUPLANE_NAVL1_PERIOD_S
    navl1_damping: float = ARDUPLANE_NAVL1_DAMPING
    navl1_xtrack_i: float = ARDUPLANE_NAVL1_XTRACK_I
    wp_radius_m: float = ARDUPLANE_WP_RADIUS_M
    loiter_radius_m: float = ARDUPLANE_WP_LOITER_RAD_M
    roll_limit_deg: float = ARDUPLANE_ROLL_LIMIT_DEG
    airspeed_cruise_m_s: float = ARDUPLANE_AIRSPEED_CRUISE_M_S
    rtl_radius_m: float = ARDUPLANE_RTL_RADIUS_M
    yaw2srv_damp: float = ARDUPLANE_YAW2SRV_DAMP
    yaw2srv_int: float = ARDUPLANE_YAW2SRV_INT
    yaw2srv_slip: float = ARDUPLANE_YAW2SRV_SLIP

    @property
    def sideslip_control(self) -> bool:
        """True when ArduPlane's sideslip controller runs: ``YAW2SRV_DAMP``, ``YAW2SRV_INT`` and
        ``YAW2SRV_SLIP`` all above 0 (``AP_YawController``: DAMP 0 returns no rudder at all, INT 0
        leaves a steady slip, SLIP 0 does not measure it)."""
        return self.yaw2srv_damp > 0.0 and self.yaw2srv_int > 0.0 and self.yaw2srv_slip > 0.0

    @property
    def rtl_circle_radius_m(self) -> float:
        """Radius ArduPlane commands round home in RTL: ``RTL_RADIUS``, or ``WP_LOITER_RAD`` when it is
        0 [m] (signed: positive clockwise; before ArduPlane's altitude scaling of loiter radii)."""
        return self.rtl_radius_m if self.rtl_radius_m else self.loiter_radius_m

    def l1_distance_m(self, ground_speed_m_s: float) -> float:
        """L1 distance at ``ground_speed_m_s`` [m] (:func:`l1_distance_m`)."""
        return l1_distance_m(self.navl1_period_s, self.navl1_damping, ground_speed_m_s)

    def bank_limited_radius_m(self, speed_m_s: float | None = None) -> float:
        """Bank-limited radius at ``speed_m_s`` (default the cruise airspeed) [m]."""
        v = self.airspeed_cruise_m_s if speed_m_s is None else speed_m_s
        return bank_limited_radius_m(v, self.roll_limit_deg)

    def params(self) -> dict[str, float]:
        """The settings as ArduPlane parameters, ``{name: value}`` (for PARAM_SET / checks)."""
        return {name: float(getattr(self, attr)) for name, attr in PARAM_FIELDS.items()}

    def with_params(self, params: dict[str, float]) -> Guidance:
        """A copy with the ArduPlane parameters in ``params`` (names as :meth:`params`; others ignored)."""
        return replace(self, **{PARAM_FIELDS[k]: float(v) for k, v in params.items() if k in PARAM_FIELDS})


#: ArduPlane parameter name -> :class:`Guidance` attribute.
PARAM_FIELDS = {"NAVL1_PERIOD": "navl1_period_s", "NAVL1_DAMPING": "navl1_damping",
                "NAVL1_XTRACK_I": "navl1_xtrack_i", "WP_RADIUS": "wp_radius_m",
                "WP_LOITER_RAD": "loiter_radius_m", "ROLL_LIMIT_DEG": "roll_limit_deg",
                "AIRSPEED_CRUISE": "airspeed_cruise_m_s", "RTL_RADIUS": "rtl_radius_m",
                "YAW2SRV_DAMP": "yaw2srv_damp", "YAW2SRV_INT": "yaw2srv_int", "YAW2SRV_SLIP": "yaw2srv_slip"}
