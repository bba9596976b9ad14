"""Parameters of the flight model: the airframe, the autopilot's guidance settings and the wind.

All values are plain frozen dataclasses (no module globals); names carry their units. The
autopilot's settings are the shared :class:`lrta_mav.guidance.Guidance` record (ArduPlane
parameter names, firmware defaults); what only the model needs (the law gain, the navigation
rate, the airframe's dynamics) is here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

from lrta_mav.guidance import Guidance, bank_limited_radius_m
from lrta_mav.sim.sitl_plane import SitlPlaneParams

#: The recorded ArduPlane SITL plane: true airspeed flown [m/s] at AIRSPEED_CRUISE [m/s].
SITL_TAS_M_S = 23.6
SITL_AIRSPEED_CRUISE_M_S = 22.0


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
    roll_rate_limit_deg_s : float
        Largest roll rate the airframe achieves [deg/s].
    roll_time_constant_s : float
        First-order lag of the achieved bank angle behind the demanded one [s]. 0.2 s fits the
        ArduPlane SITL plane's ATTITUDE.roll against its NAV_CONTROLLER_OUTPUT.nav_roll (eight_targets
        at R = 74 m: RMS 2.7 deg; 5.4 deg with 0.5 s; docs/FLIGHT_MODEL.md).
    roll_natural_freq_rad_s : float
        When > 0, the bank follows its demand as a second-order system instead of the first-order
        lag: ``p' = w^2 (phi_dem - phi) - 2 zeta w p`` with this natural frequency ``w`` [rad/s]
        (and the roll rate ``p`` limited by :attr:`roll_rate_limit_deg_s`). 0 (the default) keeps
        the first-order lag. Fitted on the 15 tight SITL flights of
        ``benchmarks/results/sitl_flights_tight.md`` (``benchmarks/sitl_dynamics.py``): w = 6 rad/s,
        zeta = 0.4, 0.2 s delay, 80 deg/s, roll RMS 0.7 deg against 3.7 deg for the default
        first-order law driven by the same recorded demands; it overshoots a 45 deg demand to about
        50 deg as SITL does. It is not the default: flown in closed loop it did not bring the
        model's target margins closer to SITL's (``benchmarks/results/sitl_dynamics.md``).
    roll_damping : float
        Damping ratio ``zeta`` of the second-order bank response [-] (used when
        :attr:`roll_natural_freq_rad_s` > 0).
    roll_delay_s : float
        Dead time between the navigation's bank demand and the bank response [s] (rounded to
        whole integration steps; 0 = none).
    turn_rate_scale_left, turn_rate_scale_right : float
        Extra factors on the turn rate in left (bank < 0) and right (bank > 0) turns [-], on top
        of :attr:`turn_efficiency` / :attr:`turn_efficiency_coordinated`; 1 = symmetric. The SITL
        plane's air-relative course rate was 0.955 (left) and 0.883 (right) of ``g tan(phi) / V``
        inside the tight missions (``benchmarks/results/sitl_dynamics.md``).
    climb_rate_m_s : float
        Largest climb rate (``TECS_CLMB_MAX``) [m/s].
    sink_rate_m_s : float
        Largest sink rate (``TECS_SINK_MAX``) [m/s].
    turn_efficiency : float
        Achieved turn rate as a fraction of the coordinated-turn rate ``g tan(phi) / V`` [-] when
        the autopilot's sideslip controller is off (ArduPlane's default, ``YAW2SRV_DAMP`` 0; 1 for
        a perfectly coordinated turn). The ArduPlane SITL "plane" turned at about 0.8 of it at every
        bank angle (the arc recordings in ``sitl_fixtures/flights/``; steady circles: mean roll
        13-28 deg where 10-24 deg would do; loiters 0.75: docs/FLIGHT_MODEL.md): it slips in a turn
        and its fuselage's side force pushes it out of the turn.
    turn_efficiency_coordinated : float
        The same with the sideslip controller on (:attr:`lrta_mav.guidance.Guidance.sideslip_control`):
        the SITL plane turned at 0.995-1.012 of the coordinated rate (loiters of 100 and 150 m with
        YAW2SRV_DAMP 0.5 / INT 1 / SLIP 2 and 1 / 2 / 4; docs/FLIGHT_MODEL.md).
    loiter_radius_scale : float
        ArduPlane flies loiter and RTL circles at the commanded radius times ``EAS2TAS^2``
        (``AP_L1_Control::loiter_radius``) [-]: the SITL plane flew 100 / 150 m loiters at 106.6 /
        160.2 m round the centre (1.066) at its site.
    sideslip_per_roll : float
        Body heading minus the direction of the air velocity, per unit of bank, negated [-]:
        the nose points ``sideslip_per_roll * |roll|`` outside the turn. The ArduPlane SITL plane
        did so by 0.087 deg per deg of bank (3.4 deg at 40 deg; ATTITUDE.yaw against the course
        over ground, interpolated to the same autopilot time, three_targets at R = 114 m, no
        wind); the footprint is body-fixed, so this turns it by that much.
    dynamics : str
        ``"point_mass"`` (the default): the bank lag and turn law above. ``"sitl_plane"``: fly
        the port of ArduPilot SITL's "plane" physics under ArduPlane's roll / pitch / yaw
        controllers instead (:mod:`lrta_mav.sim.sitl_plane`); the L1 guidance and the mission
        logic are the same. The ``roll_*``, ``turn_*`` and ``sideslip_per_roll`` terms above are
        not used (the rigid body produces them); ``airspeed_m_s / tas_ratio`` is the airspeed
        TECS holds (``AIRSPEED_CRUISE``, as read from SITL's simulated pitot, so the true airspeed
        flown is SITL's, not :attr:`airspeed_m_s`); TECS's climb and sink limits are
        ``SitlPlaneParams.tecs`` (``TECS_CLMB_MAX`` / ``TECS_SINK_MAX``), :attr:`climb_rate_m_s` /
        :attr:`sink_rate_m_s` limit only the PI stand-in (``tecs=None``);
        :attr:`loiter_radius_scale` stays the guidance's. Results against SITL: ``benchmarks/results/sitl_dynamics.md``.
    physics_rate_hz : float
        Integration rate of the ``"sitl_plane"`` rigid body [Hz] (SITL's is 1200), rounded to
        whole sub-steps of :attr:`SimConfig.dt_s`.
    sitl_plane : SitlPlaneParams or None
        The ``"sitl_plane"`` vehicle's airframe, gains and options
        (:class:`lrta_mav.sim.sitl_plane.SitlPlaneParams`; ``None`` = its defaults); its
        ``physics_rate_hz``, climb and sink rates are replaced by the fields above.
    tas_ratio : float
        True airspeed flown per unit of the autopilot's ``AIRSPEED_CRUISE`` [-], used when the
        model is set from the autopilot's settings (:meth:`SimConfig.with_guidance`). ArduPlane
        holds AIRSPEED_CRUISE as an equivalent airspeed through TECS; the recorded SITL plane
        flew 23.6 m/s true (mean still-air ground speed) at AIRSPEED_CRUISE 22 at its site
        (CMAC, 684 m AMSL): 23.6 / 22 = 1.073 (docs/FLIGHT_MODEL.md). 1 = fly the cruise value.
    turn_speed_gain : float
        Rise of the true airspeed in a banked turn: ``V = V0 (1 + gain (1 / cos(phi) - 1))`` [-].
        The recorded ArduPlane flights gained 3-4 % ground speed at 36-45 deg of bank (TECS
        holding energy); 0 keeps the speed constant.
    """

    airspeed_m_s: float = 22.0
    roll_rate_limit_deg_s: float = 60.0
    roll_time_constant_s: float = 0.2
    roll_natural_freq_rad_s: float = 0.0
    roll_damping: float = 0.4
    roll_delay_s: float = 0.0
    turn_rate_scale_left: float = 1.0
    turn_rate_scale_right: float = 1.0
    climb_rate_m_s: float = 5.0
    sink_rate_m_s: float = 5.0
    turn_efficiency: float = 0.8
    turn_efficiency_coordinated: float = 1.0
    loiter_radius_scale: float = 1.066
    turn_speed_gain: float = 0.15
    sideslip_per_roll: float = 0.087
    tas_ratio: float = SITL_TAS_M_S / SITL_AIRSPEED_CRUISE_M_S
    dynamics: str = "point_mass"
    physics_rate_hz: float = 400.0
    sitl_plane: SitlPlaneParams | None = None


#: The vehicle models :attr:`AircraftConfig.dynamics` can name.
Dynamics = Literal["point_mass", "sitl_plane"]
DYNAMICS: tuple[Dynamics, ...] = get_args(Dynamics)

#: The model a flight *prediction* flies (``lrta-mav simulate`` unless told otherwise): the port of
#: ArduPilot SITL's plane physics, whose thinnest target margins agree with real ArduPlane SITL's on
#: the 15 tight example flights nearly as often and as closely as SITL's own repeat flights of the
#: same waypoints do (within 1 m in 15 and 14 of 15 against two sets of SITL flights and in 15
#: against their mean, SITL against itself 14; the point mass 5:
#: ``benchmarks/results/sitl_dynamics.md``). The
#: mission layer's own flights (track placement, the planned mission's margins) keep the point mass,
#: :class:`AircraftConfig`'s default, which costs a fraction of the port's CPU per flight, unless
#: told otherwise (``lrta_mav.mission.flightmodel.DEFAULT_CHECK_DYNAMICS``, ``plan --check-dynamics``).
PREDICTION_DYNAMICS = "sitl_plane"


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
    aircraft : AircraftParams
        The airframe.
    guidance : Guidance
        The autopilot's settings (NAVL1_*, WP_RADIUS, WP_LOITER_RAD, ROLL_LIMIT_DEG, ...).
    wind : Wind
        Steady wind.
    l1_gain : float or None
        Gain ``K`` of the lateral law ``a = K V^2 / L1 sin(eta)``; ``None`` uses ArduPilot's
        ``4 * NAVL1_DAMPING^2``.
    nav_rate_hz : float
        Rate of the navigation update (L1 and waypoint checks) [Hz]; ArduPlane runs it at 10.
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
    guidance: Guidance = field(default_factory=Guidance)
    wind: Wind = field(default_factory=Wind)
    l1_gain: float | None = None
    nav_rate_hz: float = 10.0
    dt_s: float = 0.02
    telemetry_rate_hz: float = 10.0
    max_time_s: float = 7200.0
    rtl_laps: float = 1.0
    start_heading_deg: float | None = None
    start_epoch_s: float = 1_767_225_600.0

    def turn_radius_m(self) -> float:
        """Bank-limited turn radius at the model's airspeed in still air [m]."""
        return bank_limited_radius_m(self.aircraft.airspeed_m_s, self.guidance.roll_limit_deg)

    @property
    def turn_efficiency(self) -> float:
        """The airframe's turn rate per coordinated-turn rate with these autopilot settings [-]
        (:attr:`AircraftParams.turn_efficiency_coordinated` when the sideslip controller runs)."""
        ac = self.aircraft
        return ac.turn_efficiency_coordinated if self.guidance.sideslip_control else ac.turn_efficiency

    def min_turn_radius_m(self, wind_m_s: float = 0.0) -> float:
        """The smallest circle the airframe flies at its bank limit, ``(V + W)^2 / (eta g tan(limit))``
        at its true airspeed ``V`` (plus ``wind_m_s``: the largest ground speed) [m]."""
        return bank_limited_radius_m(self.aircraft.airspeed_m_s + wind_m_s,
                                     self.guidance.roll_limit_deg) / self.turn_efficiency

    def with_guidance(self, guidance: Guidance, airspeed_m_s: float | None = None) -> SimConfig:
        """A copy flying with ``guidance`` at true airspeed ``airspeed_m_s`` [m/s] (default: its
        ``AIRSPEED_CRUISE`` times :attr:`AircraftParams.tas_ratio`).

        The one mapping from the autopilot's settings to the model (used by ``simulate``, the
        mock's ``--fly`` and the flight-model checks of the mission layer).
        """
        v = guidance.airspeed_cruise_m_s * self.aircraft.tas_ratio if airspeed_m_s is None else airspeed_m_s
        return replace(self, guidance=guidance, aircraft=replace(self.aircraft, airspeed_m_s=v))
