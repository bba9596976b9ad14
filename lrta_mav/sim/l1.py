"""ArduPlane's L1 lateral guidance (``AP_L1_Control``), in a local North/East frame.

Written from the published control law (Park, Deyst & How 2004, as ArduPilot implements it):
along a leg from ``A`` to ``B`` the lateral acceleration demand is
``a = K * V^2 / L1 * sin(Nu)`` with ``L1 = damping * period * V_ground / pi``,
``Nu = Nu1 + Nu2``, ``Nu2`` the angle of the ground velocity to the leg and
``sin(Nu1) = crosstrack / L1`` (limited to +-45 deg capture), plus ArduPilot's small
cross-track integrator. Behind ``A`` (more than L1 away and more than 135 deg off the leg) it
steers to ``A``; more than 3 s past ``B`` it steers to ``B``. Loiter circles use ArduPilot's
capture / PD-circle blend. Positive acceleration turns right (clockwise seen from above).

Vectors are ``(north, east)`` tuples [m] or [m/s]; ``cross(a, b) = a_n b_e - a_e b_n``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lrta_mav.guidance import Guidance

Vec = tuple[float, float]


def _cross(a: Vec, b: Vec) -> float:
    return a[0] * b[1] - a[1] * b[0]


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1]


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def turn_distance(wp_radius_m: float, l1_dist_m: float, turn_angle_deg: float) -> float:
    """ArduPlane's waypoint acceptance distance for a turn (``AP_L1_Control::turn_distance``).

    ``min(WP_RADIUS, L1) * min(|turn|, 90) / 90`` [m].
    """
    d90 = min(wp_radius_m, l1_dist_m)
    a = abs(turn_angle_deg)
    return d90 if a >= 90.0 else d90 * a / 90.0


def past_finish_line(a: Vec, b: Vec, p: Vec) -> bool:
    """True when ``p`` lies beyond the line through ``b`` perpendicular to the leg ``a -> b``."""
    ab = (b[0] - a[0], b[1] - a[1])
    ll = _dot(ab, ab)
    if ll < 1e-12:
        return True
    return _dot((p[0] - a[0], p[1] - a[1]), ab) / ll >= 1.0


@dataclass
class L1Controller:
    """Stateful L1 controller (it keeps the integrator and the last ``Nu``).

    Parameters
    ----------
    params : Guidance
        Period, damping, integrator gain (ArduPlane's settings).
    k_l1 : float or None
        Gain ``K`` of the law; ``None`` = ArduPilot's ``4 * NAVL1_DAMPING^2``.
    """

    params: Guidance
    k_l1: float | None = None
    l1_dist_m: float = 0.0
    crosstrack_m: float = 0.0
    _xtrack_i: float = 0.0
    _last_nu: float = 0.0

    @property
    def gain(self) -> float:
        """The law gain ``K`` in use."""
        return 4.0 * self.params.navl1_damping ** 2 if self.k_l1 is None else self.k_l1

    def reset(self) -> None:
        """Forget the integrator (ArduPilot does so when the gain changes)."""
        self._xtrack_i = 0.0
        self._last_nu = 0.0

    def _ground(self, vel: Vec, yaw_rad: float) -> tuple[Vec, float]:
        gs = math.hypot(vel[0], vel[1])
        if gs < 0.1:
            gs = 0.1
            vel = (math.cos(yaw_rad) * gs, math.sin(yaw_rad) * gs)
        return vel, gs

    def _prevent_indecision(self, nu: float, target_bearing_rad: float, yaw_rad: float) -> float:
        limit = 0.9 * math.pi
        off = abs(math.remainder(target_bearing_rad - yaw_rad, 2 * math.pi))
        if abs(nu) > limit and abs(self._last_nu) > limit and off > math.radians(120) \
                and nu * self._last_nu < 0.0:
            return self._last_nu
        return nu

    def waypoint(self, a: Vec, b: Vec, pos: Vec, vel: Vec, yaw_rad: float, dt_s: float) -> float:
        """Lateral acceleration demand [m/s^2] to follow the leg ``a -> b``.

        Parameters
        ----------
        a, b : (north, east)
            Leg start and end [m].
        pos, vel : (north, east)
            Position [m] and ground velocity [m/s].
        yaw_rad : float
            Heading [rad], used only when the ground speed is ~0.
        dt_s : float
            Time since the previous call [s] (integrator).
        """
        p = self.params
        vel, gs = self._ground(vel, yaw_rad)
        l1 = max(p.l1_distance_m(gs), 0.1)
        self.l1_dist_m = l1
        ab = (b[0] - a[0], b[1] - a[1])
        ab_len = math.hypot(*ab)
        if ab_len < 1e-6:
            ab = (b[0] - pos[0], b[1] - pos[1])
            if math.hypot(*ab) < 1e-6:
                ab = (math.cos(yaw_rad), math.sin(yaw_rad))
        n = math.hypot(*ab)
        ab = (ab[0] / n, ab[1] / n)
        a_air = (pos[0] - a[0], pos[1] - a[1])
        self.crosstrack_m = _cross(a_air, ab)
        wpa_dist = math.hypot(*a_air)
        along = _dot(a_air, ab)
        if wpa_dist > l1 and along / max(wpa_dist, 1.0) < -0.7071:
            u = (-a_air[0] / wpa_dist, -a_air[1] / wpa_dist)
            nu = math.atan2(_cross(vel, u), _dot(vel, u))
            target = math.atan2(u[1], u[0])
        elif along > ab_len + gs * 3.0:
            b_air = (pos[0] - b[0], pos[1] - b[1])
            d = max(math.hypot(*b_air), 1e-9)
            u = (-b_air[0] / d, -b_air[1] / d)
            nu = math.atan2(_cross(vel, u), _dot(vel, u))
            target = math.atan2(u[1], u[0])
        else:
            nu2 = math.atan2(_cross(vel, ab), _dot(vel, ab))
            sine_nu1 = _clamp(self.crosstrack_m / l1, -0.7071, 0.7071)
            nu1 = math.asin(sine_nu1)
            if p.navl1_xtrack_i <= 0.0:
                self._xtrack_i = 0.0
            elif abs(nu1) < math.radians(5.0):
                self._xtrack_i = _clamp(self._xtrack_i + nu1 * p.navl1_xtrack_i * dt_s, -0.1, 0.1)
            nu1 += self._xtrack_i
            nu = nu1 + nu2
            target = math.atan2(ab[1], ab[0]) + nu1
        nu = self._prevent_indecision(nu, target, yaw_rad)
        self._last_nu = nu
        nu = _clamp(nu, -math.pi / 2, math.pi / 2)
        return self.gain * gs * gs / l1 * math.sin(nu)

    def loiter(self, centre: Vec, radius_m: float, direction: int, pos: Vec, vel: Vec,
               yaw_rad: float) -> float:
        """Lateral acceleration demand [m/s^2] to capture and fly a circle.

        Parameters
        ----------
        centre : (north, east)
            Circle centre [m].
        radius_m : float
            Circle radius [m] (> 0).
        direction : int
            +1 clockwise, -1 counter-clockwise.
        pos, vel, yaw_rad : as in :meth:`waypoint`.
        """
        p = self.params
        vel, gs = self._ground(vel, yaw_rad)
        l1 = max(p.l1_distance_m(gs), 0.1)
        self.l1_dist_m = l1
        omega = 2.0 * math.pi / p.navl1_period_s
        kx = omega * omega
        kv = 2.0 * p.navl1_damping * omega
        a_air = (pos[0] - centre[0], pos[1] - centre[1])
        d = math.hypot(*a_air)
        if d > 0.1:
            u = (a_air[0] / d, a_air[1] / d)
        else:
            u = (vel[0] / gs, vel[1] / gs)
        xv_cap = _cross(u, vel)
        lv_cap = -_dot(vel, u)
        nu = math.atan2(xv_cap, lv_cap)
        nu = self._prevent_indecision(nu, math.atan2(-u[1], -u[0]), yaw_rad)
        self._last_nu = nu
        nu = _clamp(nu, -math.pi / 2, math.pi / 2)
        acc_cap = self.gain * gs * gs / l1 * math.sin(nu)
        xv_circ = -lv_cap
        xe_circ = d - radius_m
        self.crosstrack_m = xe_circ
        acc_pd = xe_circ * kx + xv_circ * kv
        v_tan = xv_cap * direction
        if lv_cap < 0.0 and v_tan < 0.0:
            acc_pd = max(acc_pd, 0.0)
        acc_ctr = v_tan * v_tan / max(0.5 * radius_m, radius_m + xe_circ)
        acc_circ = direction * (acc_pd + acc_ctr)
        if xe_circ > 0.0 and direction * acc_cap < direction * acc_circ:
            return acc_cap
        return acc_circ
