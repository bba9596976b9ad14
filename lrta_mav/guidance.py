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
        ``AIRSPEED_CRUISE`` [m/s].
    """

    navl1_period_s: float = ARDUPLANE_NAVL1_PERIOD_S
    navl1_damping: float = ARDUPLANE_NAVL1_DAMPING
    navl1_xtrack_i: float = ARDUPLANE_NAVL1_XTRACK_I
    wp_radius_m: float = ARDUPLANE_WP_RADIUS_M
    loiter_radius_m: float = ARDUPLANE_WP_LOITER_RAD_M
    roll_limit_deg: float = ARDUPLANE_ROLL_LIMIT_DEG
    airspeed_cruise_m_s: float = ARDUPLANE_AIRSPEED_CRUISE_M_S

    def l1_distance_m(self, ground_speed_m_s: float) -> float:
        """L1 distance at ``ground_speed_m_s`` [m] (:func:`l1_distance_m`)."""
        return l1_distance_m(self.navl1_period_s, self.navl1_damping, ground_speed_m_s)

    def bank_limited_radius_m(self, speed_m_s: float | None = None) -> float:
        """Bank-limited radius at ``speed_m_s`` (default the cruise airspeed) [m]."""
        v = self.airspeed_cruise_m_s if speed_m_s is None else speed_m_s
        return bank_limited_radius_m(v, self.roll_limit_deg)

    def params(self) -> dict[str, float]:
        """The settings as ArduPlane parameters, ``{name: value}`` (for PARAM_SET / checks)."""
        return {"NAVL1_PERIOD": self.navl1_period_s, "NAVL1_DAMPING": self.navl1_damping,
                "NAVL1_XTRACK_I": self.navl1_xtrack_i, "WP_RADIUS": self.wp_radius_m,
                "WP_LOITER_RAD": self.loiter_radius_m, "ROLL_LIMIT_DEG": self.roll_limit_deg,
                "AIRSPEED_CRUISE": self.airspeed_cruise_m_s}

    def with_params(self, params: dict[str, float]) -> Guidance:
        """A copy with the ArduPlane parameters in ``params`` (names as :meth:`params`; others ignored)."""
        names = {"NAVL1_PERIOD": "navl1_period_s", "NAVL1_DAMPING": "navl1_damping",
                 "NAVL1_XTRACK_I": "navl1_xtrack_i", "WP_RADIUS": "wp_radius_m",
                 "WP_LOITER_RAD": "loiter_radius_m", "ROLL_LIMIT_DEG": "roll_limit_deg",
                 "AIRSPEED_CRUISE": "airspeed_cruise_m_s"}
        return replace(self, **{names[k]: float(v) for k, v in params.items() if k in names})
