"""A Python port of ArduPilot SITL's fixed-wing physics and ArduPlane's attitude controllers.

The opt-in alternative to the point-mass vehicle of :mod:`lrta_mav.sim.autopilot`
(``AircraftParams.dynamics = "sitl_plane"``): instead of a bank lag and a turn law it flies the
rigid body that ArduPlane SITL flies for its default ``--model plane`` frame, under ArduPlane's own
roll, pitch and yaw (sideslip) controllers. The L1 guidance stays :mod:`lrta_mav.sim.l1`.

Written from these ArduPilot sources (GPLv3; the SITL binary was built from
fbb785859a36e9f9bc11d22bee2af74ee146ee7c, as its README says; that commit was not available
here, so the files were read as stored at the commits named, or, where no commit is named, in
copies of the file found by text search):

- ``libraries/SITL/SIM_Plane.cpp`` (05c3a9e33237ce913de44b5e96dc18b4e4590bb0): the aerodynamic
  force and moment build-up from "last_letter" (``liftCoeff``, ``dragCoeff``, ``getForce``,
  ``getTorque``, ``calculate_forces``), mass 2 kg, thrust scale ``m g / hover_throttle``.
- ``libraries/SITL/SIM_Plane.h`` (copies of 2020-2024; the stored header is an older one): the
  coefficient set (last_letter ``skywalker_2013``), ``hover_throttle`` 0.7, CG offset
  (-0.15, 0, -0.05) m. The level trim they give is the recorded SITL plane's (pitch -3.45 deg
  against -3.44 deg, tests/sim/test_sitl_plane.py), with the ISA density at the altitude.
- ``libraries/SITL/SIM_Aircraft.cpp`` (``update_dynamics``, ``filtered_idx``): the aerodynamic
  moments are added to the body rates *without* an inertia (``gyro += rot_accel * dt``), then the
  DCM is rotated by ``gyro * dt`` and re-orthonormalised, then velocity and position are
  integrated (explicit Euler; SITL runs it at 1200 Hz); every servo passes a first-order low-pass
  of time constant ``SIM_SERVO_SPEED`` (0.14 s, the parameter's default as remembered, not re-read
  here); air density and EAS-to-TAS from the ISA at the altitude above sea level. As stored at
  2ea4bcbcd2e13ccdb94cf1cec6302b00769e4729 (newer than the binary), ``update_dynamics`` sets
  ``air_density`` and ``eas2tas`` from ``AP_Baro``'s atmosphere and ``update_eas_airspeed`` makes
  ``airspeed`` the *equivalent* airspeed, ``|v_air| / eas2tas``, which ``SIM_Plane::getForce`` /
  ``getTorque`` square with ``air_density``: the aerodynamics see ``rho / 1.225`` of the true
  dynamic pressure (:attr:`SitlPlaneParams.aero_speed_eas`; ArduPilot issue 31004 describes the
  double correction). The binary does so: its level-flight throttle (SERVO_OUTPUT_RAW 1479-1480 us
  in both kept three_targets still-air runs, VFR_HUD 48 %) is the 0.94 of the port's on the true
  airspeed (51 %) that ``rho / 1.225`` at 684 m predicts.
- ``libraries/APM_Control/AP_RollController.cpp`` / ``AP_PitchController.cpp`` and
  ``libraries/AC_PID/AC_PID.cpp``: ArduPlane 4.x's rate loops (angle error / TCONST -> rate
  demand limited by RMAX; AC_PID on ``demand * scaler^2`` against ``gyro * scaler^2`` with its
  target (3 Hz) and derivative (12 Hz) filters, ``rate_pid{...}`` of ``AP_RollController.h``;
  feed-forward ``FF * demand * scaler / EAS2TAS``; output in centidegrees within +-4500; the pitch
  loop adds the turn-coordination rate ``cos(theta) |g / V tan(phi) sin(phi)| PTCH2SRV_RLL``).
  The stored ``AP_RollController.cpp`` (00199d110a59554727e5c2ba0dc75a0d5888873f) is the older
  law before AC_PID; the AC_PID form here is written from the 4.x structure, not from a stored file.
- ``libraries/APM_Control/AP_YawController.cpp`` (00199d110a59554727e5c2ba0dc75a0d5888873f):
  the sideslip damper (``YAW2SRV_DAMP`` / ``INT`` / ``SLIP`` / ``RLL``), yaw rate minus
  ``g / V sin(phi)`` through a 0.2 rad/s wash-out, integrator on lateral acceleration.
- ``ArduPlane/Attitude.cpp``: speed scaler ``SCALING_SPEED / airspeed`` (15 m/s), rudder = yaw
  controller + ``KFF_RDDRMIX`` (0.5) x aileron.
- ``libraries/AP_TECS/AP_TECS.cpp`` (0009b9d883f10045d3b8510efbe5e0dcf99336df, newer than the
  binary's commit): speed and height by pitch and throttle in cruise (:class:`Tecs`), with the
  defaults of its ``var_info`` and plane.parm's ``TRIM_THROTTLE`` 50, ``AIRSPEED_MAX`` 30,
  ``PTCH_LIM_*``; its ``TECS_RLL2THR`` throttle for a bank and its energy balance make the speed
  rise by about 0.6 m/s on entering a 45 deg bank, as SITL's does (``Attitude.cpp``
  ``update_load_factor`` gives it the load factor).
- ``libraries/AP_HAL_SITL/sitl_airspeed.cpp`` and ``AP_Airspeed``: the airspeed the autopilot
  reads is SITL's pitot true airspeed over an EAS-to-TAS ratio of its own
  (:func:`sitl_pitot_tas_per_eas`), not the ISA one the controllers and TECS use.
- ``libraries/AP_L1_Control/AP_L1_Control.cpp`` ``nav_roll_cd``: the bank demand is
  ``cos(pitch) atan(a / g)`` (applied in :mod:`lrta_mav.sim.autopilot` for this vehicle only).
- ``ArduPlane/ArduPlane.cpp`` (``scheduler_tasks``, ``update_speed_height``, ``update_alt``) and
  ``libraries/AP_Vehicle/AP_Vehicle.cpp`` (``scheduler_tasks``): TECS's ``update_50hz`` runs in the
  50 Hz ``update_speed_height`` task but its ``update_pitch_throttle`` in the 10 Hz ``update_alt``
  task (demands held for 0.1 s, its filters stepped by 0.1 s); ``AP_Airspeed::update`` runs at
  10 Hz after the attitude loops (priority 41), and ``AP_Airspeed::read`` low-passes the pressure
  (``0.7 filtered + 0.3 new``) before ``airspeed = sqrt(filtered * ARSPD_RATIO)``. That the SITL
  binary filters its reading shows in the kept flights: VFR_HUD's airspeed changes by 0.056 m/s
  RMS from one 10 Hz message to the next where the unfiltered pressure (AIRSPEED_AUTOCAL) scatters
  by 0.2 m/s, about what the 0.7/0.3 filter gives (0.065 m/s; unfiltered, 0.28 m/s).

Not ported: TECS's take-off, landing, gliding and no-airspeed branches and the ground (the
port starts airborne in cruise trim and climbs out under TECS's cruise branch, where SITL rolls
on the ground and climbs out at full throttle); the EKF and sensor noise (the controllers see
the true attitude, position and velocity, and the gyro and accelerometer through
AP_InertialSensor's 20 Hz filters; SITL's airspeed sensor noise, ``SIM_ARSPD_RND``, is left
out), the slew limiter of ``AC_PID``, and wind turbulence (the wind is steady and uniform). Gains
are plane.parm's (``RLL_RATE_*``, ``PTCH_RATE_*``, ``*_TCONST`` 0.25, ``RLL2SRV_RMAX`` 90,
``KFF_RDDRMIX`` 0.5, ``AIRSPEED_MIN`` 10); the servos' 1100-1900 us throw (``SERVOn_MIN/MAX``
defaults) is 0.8 of the 1000-2000 us the simulator reads.

Frames: earth North-East-Down, body x forward / y right / z down; angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from lrta_mav.guidance import GRAVITY_M_S2

_RHO0 = 1.225  # ISA sea-level density [kg/m^3]


def isa_pressure(alt_amsl_m: float) -> float:
    """ISA static pressure [Pa] at ``alt_amsl_m`` [m] above sea level (troposphere)."""
    return 101325.0 * ((288.15 - 0.0065 * alt_amsl_m) / 288.15) ** 5.25588


def isa_density(alt_amsl_m: float) -> float:
    """ISA air density [kg/m^3] at ``alt_amsl_m`` [m] above sea level (troposphere)."""
    return isa_pressure(alt_amsl_m) / (287.053 * (288.15 - 0.0065 * alt_amsl_m))


@dataclass(frozen=True)
class PlaneCoefficients:
    """SIM_Plane's airframe: geometry [m, m^2], mass [kg] and aerodynamic coefficients [-, per rad].

    Names as in ``SIM_Plane.h``; ``cg_offset_m`` is the (x, y, z) offset from the centre of
    gravity to the centre of lift [m] that adds ``r x F`` to the moments.
    """

    mass_kg: float = 2.0
    hover_throttle: float = 0.7
    s: float = 0.45
    b: float = 1.88
    c: float = 0.24
    c_lift_0: float = 0.56
    c_lift_deltae: float = 0.0
    c_lift_a: float = 6.9
    c_lift_q: float = 0.0
    mcoeff: float = 50.0
    oswald: float = 0.9
    alpha_stall: float = 0.4712
    c_drag_q: float = 0.0
    c_drag_deltae: float = 0.0
    c_drag_p: float = 0.1
    c_y_0: float = 0.0
    c_y_b: float = -0.98
    c_y_p: float = 0.0
    c_y_r: float = 0.0
    c_y_deltaa: float = 0.0
    c_y_deltar: float = -0.2
    c_l_0: float = 0.0
    c_l_p: float = -1.0
    c_l_b: float = -0.12
    c_l_r: float = 0.14
    c_l_deltaa: float = 0.25
    c_l_deltar: float = -0.037
    c_m_0: float = 0.045
    c_m_a: float = -0.7
    c_m_q: float = -20.0
    c_m_deltae: float = 1.0
    c_n_0: float = 0.0
    c_n_b: float = 0.25
    c_n_p: float = 0.022
    c_n_r: float = -1.0
    c_n_deltaa: float = 0.0
    c_n_deltar: float = 0.1
    cg_offset_m: tuple[float, float, float] = (-0.15, 0.0, -0.05)

    @property
    def thrust_scale_n(self) -> float:
        """Thrust at full throttle [N] (``m g / hover_throttle``)."""
        return self.mass_kg * GRAVITY_M_S2 / self.hover_throttle


@dataclass(frozen=True)
class RateLoopGains:
    """One ArduPlane attitude axis (``RLL_RATE_*`` / ``PTCH_RATE_*`` and ``*2SRV_*``).

    Attributes
    ----------
    tau_s : float
        ``*2SRV_TCONST``: angle error [deg] / tau [s] = rate demand [deg/s].
    p, i, d, ff : float
        ``*_RATE_P/I/D/FF`` (AC_PID, in radians).
    rmax_deg_s : float
        ``*2SRV_RMAX``: largest rate demand [deg/s] (0 = none).
    imax : float
        ``*_RATE_IMAX`` [-] (AC_PID units).
    filt_t_hz, filt_d_hz : float
        AC_PID target and derivative filters [Hz] (``FLTT``, ``FLTD``).
    smax, smax_tau_s : float
        ``*_RATE_SMAX`` [1/s] and its time constant [s]: AC_PID's slew limiter on the P and D
        terms (:class:`_SlewLimiter`; the defaults of ``AP_RollController`` /
        ``AP_PitchController``'s ``AC_PID::Defaults``, 150 and 1 s, which plane.parm leaves as they
        are; 0 = off, the earlier port).
    """

    tau_s: float
    p: float
    i: float
    d: float
    ff: float
    rmax_deg_s: float = 90.0
    imax: float = 0.666
    filt_t_hz: float = 3.0
    filt_d_hz: float = 12.0
    smax: float = 150.0
    smax_tau_s: float = 1.0


#: The roll and pitch loops of plane.parm (ArduPilot Tools/autotest/models/plane.parm, the defaults file SITL ran with).
PLANE_PARM_ROLL = RateLoopGains(0.25, 0.3, 0.25, 0.01743, 0.237212)
PLANE_PARM_PITCH = RateLoopGains(0.25, 0.15, 0.11, 0.007265, 0.595723)


@dataclass(frozen=True)
class TecsParams:
    """``AP_TECS``'s parameters with their ArduPilot defaults (``AP_TECS.cpp`` ``var_info``) and the
    ArduPlane settings it reads (plane.parm, the defaults file SITL ran with, where it sets them).

    Attributes
    ----------
    clmb_max_m_s, sink_min_m_s, sink_max_m_s : float
        ``TECS_CLMB_MAX`` 5, ``TECS_SINK_MIN`` 2, ``TECS_SINK_MAX`` 5 [m/s].
    time_const_s : float
        ``TECS_TIME_CONST`` 5 [s].
    thr_damp, integ_gain, ptch_damp : float
        ``TECS_THR_DAMP`` 0.5, ``TECS_INTEG_GAIN`` 0.3, ``TECS_PTCH_DAMP`` 0.3 [-].
    vert_acc_m_s2 : float
        ``TECS_VERT_ACC`` 7 [m/s^2] (pitch demand slew limit).
    spd_omega_rad_s : float
        ``TECS_SPD_OMEGA`` 2 [rad/s] (airspeed complementary filter).
    rll2thr : float
        ``TECS_RLL2THR`` 10 [(m/s)^2/s] (throttle for the induced drag of a bank).
    spdweight : float
        ``TECS_SPDWEIGHT`` 1 [-].
    pitch_max_deg, pitch_min_deg : float
        ``TECS_PITCH_MAX`` 15, ``TECS_PITCH_MIN`` 0 [deg] (0 = ``PTCH_LIM_*``).
    hdem_tconst_s : float
        ``TECS_HDEM_TCONST`` 3 [s] (height demand filter).
    throttle_cruise : float
        ``TRIM_THROTTLE`` 50 [%] (plane.parm).
    throttle_max, throttle_min : float
        ``THR_MAX`` 100 (plane.parm), ``THR_MIN`` 0 [%].
    throttle_slewrate : float
        ``THR_SLEWRATE`` 100 [%/s].
    airspeed_max_m_s, airspeed_cruise_m_s : float
        ``AIRSPEED_MAX`` 30, ``AIRSPEED_CRUISE`` 22 [m/s] (plane.parm).
    stall_prevention : bool
        ``STALL_PREVENTION`` 1: the lowest speed rises with the square root of the load factor.
    """

    clmb_max_m_s: float = 5.0
    sink_min_m_s: float = 2.0
    sink_max_m_s: float = 5.0
    time_const_s: float = 5.0
    thr_damp: float = 0.5
    integ_gain: float = 0.3
    ptch_damp: float = 0.3
    vert_acc_m_s2: float = 7.0
    spd_omega_rad_s: float = 2.0
    rll2thr: float = 10.0
    spdweight: float = 1.0
    pitch_max_deg: float = 15.0
    pitch_min_deg: float = 0.0
    hdem_tconst_s: float = 3.0
    throttle_cruise: float = 50.0
    throttle_max: float = 100.0
    throttle_min: float = 0.0
    throttle_slewrate: float = 100.0
    airspeed_max_m_s: float = 30.0
    airspeed_cruise_m_s: float = 22.0
    stall_prevention: bool = True


@dataclass(frozen=True)
class SitlPlaneParams:
    """Everything the port needs besides the guidance and the mission.

    Attributes
    ----------
    airframe : PlaneCoefficients
        SIM_Plane's airframe.
    roll, pitch : RateLoopGains
        ArduPlane's roll and pitch loops.
    rudder_mix : float
        ``KFF_RDDRMIX``: rudder per aileron [-].
    yaw_rll : float
        ``YAW2SRV_RLL`` [-].
    yaw_imax_cd : float
        ``YAW2SRV_IMAX`` [centidegrees].
    pitch_rll : float
        ``PTCH2SRV_RLL`` [-].
    scaling_speed_m_s : float
        ``SCALING_SPEED`` [m/s].
    airspeed_min_m_s : float
        ``AIRSPEED_MIN`` [m/s].
    servo_speed_s : float
        ``SIM_SERVO_SPEED``: time constant of the simulated servos [s].
    servo_throw : float
        Servo travel at +-4500 centidegrees as a fraction of the simulator's +-1 [-].
    physics_rate_hz : float
        Rigid-body integration rate [Hz] (SITL: 1200); rounded to whole sub-steps of the 50 Hz loop.
    pitch_min_deg, pitch_max_deg : float
        ``PTCH_LIM_MIN_DEG`` / ``PTCH_LIM_MAX_DEG`` [deg].
    climb_rate_m_s, sink_rate_m_s : float
        Largest climb / sink rate the PI stand-in demands [m/s] (TECS's are ``tecs``'s
        ``clmb_max_m_s`` / ``sink_max_m_s``).
    height_time_constant_s : float
        Height error [m] / this = climb-rate demand [m/s] (the PI stand-in for TECS).
    home_amsl_m : float or None
        Height of home above sea level [m] for the air density, the EAS-to-TAS ratio and the
        pitot reading when the port flies a mission (:mod:`lrta_mav.sim.autopilot`): 584 m is
        SITL's default home (``SIM_OPOS_ALT``, CMAC; ``libraries/SITL/SITL.cpp``), where the kept
        flights were flown. Planned missions leave the home item's altitude at 0 (the autopilot
        sets its own home), which would fly the port in sea-level air, 6 % denser than SITL's at
        684 m. ``None`` = the mission's home item.
    pitot_temperature_c : float or None
        Air temperature of SITL's simulated airspeed sensor [deg C]: the autopilot reads the
        true airspeed over :func:`sitl_pitot_tas_per_eas` at the ISA static pressure of the
        altitude and this temperature (``libraries/AP_HAL_SITL/sitl_airspeed.cpp``), while TECS
        holds the demand ``tas_dem / tas_per_eas`` (``AIRSPEED_CRUISE``). 30.2 deg C is the
        temperature SITL reported (``SCALED_PRESSURE``) in the kept flights (``SIM_TEMP_START``
        25 deg C, then the simulated warm-up); it gives 1.0665 at 684 m, where those flights read
        ``VFR_HUD`` 21.98 m/s at 23.46 m/s true (1.067). The copy of ``sitl_airspeed.cpp`` read
        here takes 25 deg C less the ISA lapse instead (1.049), which those flights contradict.
        ``None`` = read ``tas / tas_per_eas`` (earlier versions).
    pitot_tas_per_eas : float or None
        A fixed reading ratio instead [-] (overrides ``pitot_temperature_c``).
    aero_speed_eas : bool
        Fly SIM_Plane's aerodynamics on the equivalent airspeed, as the SITL binary does (True):
        ``SIM_Aircraft::update_dynamics`` sets ``air_density`` and ``eas2tas`` from the altitude
        (``AP_Baro::get_air_density_for_alt_amsl`` / ``get_EAS2TAS_for_alt_amsl``, the ISA) and
        ``update_eas_airspeed`` makes ``airspeed = |v_air| / eas2tas``, which ``SIM_Plane::getForce``
        and ``getTorque`` square with ``air_density``: ``qbar = rho EAS^2 S / 2``, the true dynamic
        pressure times ``rho / 1.225`` (0.936 at 684 m; ArduPilot issue 31004 reports the double
        correction), and ``b p / (2 EAS)`` in the rate terms. Every aerodynamic force and moment is
        6.4 % weaker than with the true airspeed there, and level flight at 23.5 m/s true takes
        48 % throttle (SITL's VFR_HUD: 48 %) instead of 51 %. False = the true airspeed (earlier
        versions).
    ins_filter_hz : float
        ``INS_GYRO_FILTER`` / ``INS_ACCEL_FILTER`` (AP_InertialSensor's default, 20 Hz): cut-off
        of the second-order low-pass on the gyro and accelerometer the controllers and TECS read
        [Hz]; 0 = none.
    tecs : TecsParams or None
        ``AP_TECS``'s parameters (:class:`Tecs` holds speed and height); ``None`` = the PI stand-in
        of earlier versions (a PI of true airspeed by throttle and of height by pitch).
    tecs_rate_hz : float
        Rate of ``AP_TECS::update_pitch_throttle`` [Hz]: ArduPlane calls it from ``Plane::update_alt``,
        a 10 Hz task of its scheduler (``ArduPlane/ArduPlane.cpp`` ``scheduler_tasks``), while
        ``update_50hz`` runs from the 50 Hz ``update_speed_height``; the pitch and throttle demands
        are held between calls and TECS's filters step by 0.1 s. 0 = every main loop (earlier versions).
    airspeed_rate_hz : float
        Rate of ``AP_Airspeed::update`` [Hz] (10: ``AP_Vehicle.cpp`` ``scheduler_tasks``). Each read
        low-passes the differential pressure, ``filtered = 0.7 filtered + 0.3 pressure``, and the
        airspeed the controllers and TECS use is ``sqrt(filtered * ARSPD_RATIO)``, held until the
        next read (``AP_Airspeed::read``). 0 = the instantaneous reading every loop (earlier versions).
    """

    airframe: PlaneCoefficients = field(default_factory=PlaneCoefficients)
    roll: RateLoopGains = PLANE_PARM_ROLL
    pitch: RateLoopGains = PLANE_PARM_PITCH
    rudder_mix: float = 0.5
    yaw_rll: float = 1.0
    yaw_imax_cd: float = 1500.0
    pitch_rll: float = 1.0
    scaling_speed_m_s: float = 15.0
    airspeed_min_m_s: float = 10.0
    servo_speed_s: float = 0.14
    servo_throw: float = 0.8
    physics_rate_hz: float = 400.0
    pitch_min_deg: float = -20.0
    pitch_max_deg: float = 25.0
    climb_rate_m_s: float = 5.0
    sink_rate_m_s: float = 5.0
    height_time_constant_s: float = 2.0
    home_amsl_m: float | None = 584.0
    pitot_temperature_c: float | None = 30.2
    pitot_tas_per_eas: float | None = None
    ins_filter_hz: float = 20.0
    aero_speed_eas: bool = True
    tecs: TecsParams | None = field(default_factory=TecsParams)
    tecs_rate_hz: float = 10.0
    airspeed_rate_hz: float = 10.0


def sitl_pitot_tas_per_eas(pressure_pa: float, temperature_c: float, sim_ratio: float = 1.99,
                           arspd_ratio: float = 2.0) -> float:
    """True airspeed per unit of the airspeed ArduPlane reads from SITL's simulated pitot [-]:
    SITL's sensor (``libraries/AP_HAL_SITL/sitl_airspeed.cpp``) turns the true airspeed into an
    equivalent one with ``sqrt(1.225 / (p / (287.26 T)))`` at the static pressure ``pressure_pa``
    [Pa] and temperature ``temperature_c`` [deg C], and into a differential pressure with
    ``SIM_ARSPD_RATIO`` (1.99); ``AP_Airspeed`` reads it back with ``ARSPD_RATIO`` (2.0)."""
    rho = pressure_pa / (287.26 * (temperature_c + 273.15))
    return math.sqrt(_RHO0 / rho) * math.sqrt(sim_ratio / arspd_ratio)


def _every(rate_hz: float, dt: float) -> int:
    # main loops per run of a task scheduled at rate_hz (0 = every loop)
    return 1 if rate_hz <= 0.0 else max(1, round(1.0 / (rate_hz * dt)))


def _lowpass_alpha(dt: float, hz: float) -> float:
    # ArduPilot's calc_lowpass_alpha_dt; 0 Hz = no filter
    if hz <= 0.0:
        return 1.0
    rc = 1.0 / (2.0 * math.pi * hz)
    return dt / (dt + rc)


class _Biquad:
    """``LowPassFilter2p`` (``libraries/Filter/LowPassFilter2p.cpp``, ``DigitalBiquadFilter``): a
    second-order Butterworth low-pass of cut-off ``cutoff_hz`` [Hz] at ``sample_hz`` [Hz], started
    at its first sample (as ``reset`` does)."""

    def __init__(self, sample_hz: float, cutoff_hz: float) -> None:
        fr = sample_hz / cutoff_hz
        ohm = math.tan(math.pi / fr)
        c = 1.0 + 2.0 * math.cos(math.pi / 4.0) * ohm + ohm * ohm
        self.b0 = ohm * ohm / c
        self.b1 = 2.0 * self.b0
        self.b2 = self.b0
        self.a1 = 2.0 * (ohm * ohm - 1.0) / c
        self.a2 = (1.0 - 2.0 * math.cos(math.pi / 4.0) * ohm + ohm * ohm) / c
        self.d1 = self.d2 = 0.0
        self.started = False

    def apply(self, x: float) -> float:
        if not self.started:
            self.started = True
            self.d1 = self.d2 = x / (self.b0 + self.b1 + self.b2)
        d0 = x - self.d1 * self.a1 - self.d2 * self.a2
        out = d0 * self.b0 + self.d1 * self.b1 + self.d2 * self.b2
        self.d2 = self.d1
        self.d1 = d0
        return out


class _SlewLimiter:
    """``SlewLimiter::modifier`` (``libraries/Filter/SlewLimiter.cpp``, with ``N_EVENTS`` 2,
    ``WINDOW_MS`` 300, ``MODIFIER_GAIN`` 1.5 and the 25 Hz slew filter of ``SlewLimiter.h``): the
    factor in (0, 1] on AC_PID's P and D terms once their output slews faster than ``smax`` back
    and forth (two exceedances each way within about 0.9 s); 1 for a single fast change."""

    N_EVENTS = 2
    WINDOW_MS = 300
    MODIFIER_GAIN = 1.5
    CUTOFF_HZ = 25.0

    def __init__(self, smax: float, tau_s: float) -> None:
        self.smax, self.tau = smax, tau_s
        self.filtered = 0.0
        self.last = 0.0
        self.max_pos = self.max_neg = 0.0
        old = -10 ** 9  # the autopilot has run long before (SITL boots 30-50 s ahead): no recent event
        self.max_pos_ms = self.max_neg_ms = old
        self.pos_ms = [old] * self.N_EVENTS
        self.neg_ms = [old] * self.N_EVENTS
        self.pos_i = self.neg_i = 0
        self.pos_stored = self.neg_stored = False
        self.mod_rate = 0.0
        self.now_ms = 0

    def modifier(self, sample: float, dt: float) -> float:
        self.now_ms += round(dt * 1000.0)
        if self.smax <= 0.0 or dt <= 0.0:
            return 1.0
        now = self.now_ms
        self.filtered += _lowpass_alpha(dt, self.CUTOFF_HZ) * ((sample - self.last) / dt - self.filtered)
        rate = self.filtered
        self.last = sample
        decay = min(dt, self.tau) / self.tau
        if not self.pos_stored and rate > self.smax:
            self.pos_i %= self.N_EVENTS
            self.pos_ms[self.pos_i] = now
            self.pos_i += 1
            self.pos_stored, self.neg_stored = True, False
        if not self.neg_stored and rate < -self.smax:
            self.neg_i %= self.N_EVENTS
            self.neg_ms[self.neg_i] = now
            self.neg_i += 1
            self.neg_stored, self.pos_stored = True, False
        oldest = min(now, *self.pos_ms, *self.neg_ms)
        if rate > self.max_pos:
            self.max_pos, self.max_pos_ms = min(rate, 10.0 * self.smax), now
        elif now - self.max_pos_ms > self.WINDOW_MS:
            self.max_pos *= 1.0 - decay
        if rate < -self.max_neg:
            self.max_neg, self.max_neg_ms = min(-rate, 10.0 * self.smax), now
        elif now - self.max_neg_ms > self.WINDOW_MS:
            self.max_neg *= 1.0 - decay
        raw = 0.5 * (self.max_pos + self.max_neg)
        mod_in = raw
        window_ms = (self.N_EVENTS + 1) * self.WINDOW_MS
        if now - oldest > window_ms:
            mod_in *= math.exp(-0.001 * (now - oldest - window_ms) / self.tau)
        attack = min(2.0 * decay, 1.0)
        self.mod_rate = min((1.0 - attack) * self.mod_rate + attack * mod_in, mod_in)
        if self.mod_rate > self.smax:
            return self.smax / (self.smax + self.MODIFIER_GAIN * (self.mod_rate - self.smax))
        return 1.0


class _Pid:
    """AC_PID's ``update_all`` (target / error / derivative filters, I with anti-wind-up, the slew
    limiter on P and D with ``set_slew_limit_scale(45)`` as the fixed-wing controllers set it)."""

    SLEW_LIMIT_SCALE = 45.0

    def __init__(self, g: RateLoopGains) -> None:
        self.g = g
        self.target = 0.0
        self.error = 0.0
        self.deriv = 0.0
        self.integ = 0.0
        self.reset = True
        self.slew = _SlewLimiter(g.smax, g.smax_tau_s)
        self.last_pd = 0.0  # the P + D output of the update before (what AC_PID feeds the limiter)
        self.dmod = 1.0

    def update(self, target: float, measured: float, dt: float, limit: bool) -> tuple[float, float, float]:
        """One update; returns (P, I, D) [radian units]."""
        g = self.g
        if self.reset:
            self.reset = False
            self.target = target
            self.error = target - measured
            self.deriv = 0.0
        else:
            last = self.error
            self.target += _lowpass_alpha(dt, g.filt_t_hz) * (target - self.target)
            self.error = self.target - measured
            self.deriv += _lowpass_alpha(dt, g.filt_d_hz) * ((self.error - last) / dt - self.deriv)
        if g.i > 0.0:
            if not limit or (self.integ > 0 > self.error) or (self.integ < 0 < self.error):
                self.integ = max(-g.imax, min(g.imax, self.integ + self.error * g.i * dt))
        else:
            self.integ = 0.0
        self.dmod = self.slew.modifier(self.last_pd * self.SLEW_LIMIT_SCALE, dt)
        pp, dd = self.error * g.p * self.dmod, self.deriv * g.d * self.dmod
        self.last_pd = pp + dd
        return pp, self.integ, dd


class SitlPlane:
    """SIM_Plane's rigid body with its servos (state in SI units, NED earth frame).

    Parameters
    ----------
    params : SitlPlaneParams
        Airframe, servo model, rates.
    home_amsl_m : float
        Height of the local origin above sea level [m] (air density).
    """

    def __init__(self, params: SitlPlaneParams, home_amsl_m: float) -> None:
        self.p = params
        self.home_amsl_m = home_amsl_m
        self.pos = [0.0, 0.0, 0.0]      # N, E, D [m]
        self.vel = [0.0, 0.0, 0.0]      # ground velocity N, E, D [m/s]
        self.dcm = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]  # body -> earth, row major
        self.gyro = [0.0, 0.0, 0.0]     # p, q, r [rad/s]
        self.servo = [0.0, 0.0, 0.0, 0.0]  # filtered aileron, elevator, rudder (+-1), throttle (0..1)
        self.accel_b = [0.0, 0.0, -GRAVITY_M_S2]  # specific force [m/s^2] at the centre of gravity
        # what the autopilot reads: the IMU's gyro and accelerometer through INS_GYRO_FILTER /
        # INS_ACCEL_FILTER (AP_InertialSensor: 20 Hz LowPassFilter2p each, run here at the physics rate)
        self.gyro_f = [0.0, 0.0, 0.0]
        self.accel_f = [0.0, 0.0, -GRAVITY_M_S2]
        self._filters: list[_Biquad] | None = None
        self.airspeed = 0.0
        self.alpha = 0.0
        self.beta = 0.0

    # -------------------------------------------------------------- aerodynamics
    def forces(self, v_air_b: tuple[float, float, float], ail: float, elev: float, rud: float,
               rho: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """Aerodynamic force [N] and moment (applied as angular acceleration [rad/s^2]) in body axes
        for the body air velocity ``v_air_b`` [m/s] and surface inputs in +-1 (SIM_Plane)."""
        k = self.p.airframe
        u, v, w = v_air_b
        va = math.sqrt(u * u + v * v + w * w)
        if va < 1e-6:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        alpha = math.atan2(w, u)
        beta = math.atan2(v, u)
        self.alpha, self.beta, self.airspeed = alpha, beta, va
        if self.p.aero_speed_eas:
            # SIM_Aircraft::update_eas_airspeed: SIM_Plane's ``airspeed`` is the equivalent airspeed,
            # |v_air| / eas2tas, with eas2tas = sqrt(1.225 / rho) of the same altitude
            # (AP_Baro::get_EAS2TAS_for_alt_amsl), while its dynamic pressure and rate terms take it
            # with the local density ``air_density``: qbar = rho^2 / 1.225 V^2 S / 2
            va *= math.sqrt(rho / _RHO0)
        p, q, r = self.gyro
        # lift: linear below stall blended into a flat plate by a sigmoid (alpha clamped so that
        # the exponentials stay finite, as SIM_Plane does)
        a0, m = k.alpha_stall, k.mcoeff
        al = min(max(alpha, a0 - 0.8), a0 + 0.8)
        e1 = math.exp(-m * (al - a0))
        e2 = math.exp(m * (al + a0))
        sig = (1.0 + e1 + e2) / (1.0 + e1) / (1.0 + e2)
        cl = (1.0 - sig) * (k.c_lift_0 + k.c_lift_a * al) + \
            sig * 2.0 * math.copysign(1.0, al) * math.sin(al) ** 2 * math.cos(al)
        ar = k.b * k.b / k.s
        cd = k.c_drag_p + (k.c_lift_0 + k.c_lift_a * alpha) ** 2 / (math.pi * k.oswald * ar)
        ca, sa = math.cos(alpha), math.sin(alpha)
        c_x = -cd * ca + cl * sa
        c_xq = -k.c_drag_q * ca + k.c_lift_q * sa
        c_z = -cd * sa - cl * ca
        c_zq = -k.c_drag_q * sa - k.c_lift_q * ca
        qbar = 0.5 * rho * va * va * k.s
        fx = qbar * (c_x + c_xq * k.c * q / (2 * va) - k.c_drag_deltae * ca * abs(elev)
                     + k.c_lift_deltae * sa * elev)
        fy = qbar * (k.c_y_0 + k.c_y_b * beta + k.c_y_p * k.b * p / (2 * va) + k.c_y_r * k.b * r / (2 * va)
                     + k.c_y_deltaa * ail + k.c_y_deltar * rud)
        fz = qbar * (c_z + c_zq * k.c * q / (2 * va) - k.c_drag_deltae * sa * abs(elev)
                     - k.c_lift_deltae * ca * elev)
        la = qbar * k.b * (k.c_l_0 + k.c_l_b * beta + k.c_l_p * k.b * p / (2 * va) + k.c_l_r * k.b * r / (2 * va)
                           + k.c_l_deltaa * ail + k.c_l_deltar * rud)
        ma = qbar * k.c * (k.c_m_0 + k.c_m_a * alpha + k.c_m_q * k.c * q / (2 * va) + k.c_m_deltae * elev)
        na = qbar * k.b * (k.c_n_0 + k.c_n_b * beta + k.c_n_p * k.b * p / (2 * va) + k.c_n_r * k.b * r / (2 * va)
                           + k.c_n_deltaa * ail + k.c_n_deltar * rud)
        cx, cy, cz = k.cg_offset_m
        la += cy * fz - cz * fy
        ma += -cx * fz + cz * fx
        na += -cy * fx + cx * fy
        return (fx, fy, fz), (la, ma, na)

    def air_velocity_body(self, wind_ned: tuple[float, float, float]) -> tuple[float, float, float]:
        """Air velocity in body axes [m/s] for the air-mass velocity ``wind_ned`` [m/s]."""
        d = self.dcm
        an, ae, ad = self.vel[0] - wind_ned[0], self.vel[1] - wind_ned[1], self.vel[2] - wind_ned[2]
        return (d[0] * an + d[3] * ae + d[6] * ad, d[1] * an + d[4] * ae + d[7] * ad,
                d[2] * an + d[5] * ae + d[8] * ad)

    def step(self, cmd: tuple[float, float, float, float], wind_ned: tuple[float, float, float],
             dt: float) -> None:
        """Advance ``dt`` [s] with the servo commands ``cmd`` = (aileron, elevator, rudder in +-1,
        throttle in 0..1) (SIM_Plane ``update`` + SIM_Aircraft ``update_dynamics``)."""
        a = _lowpass_alpha(dt, 1.0 / (2.0 * math.pi * self.p.servo_speed_s)) if self.p.servo_speed_s > 0 else 1.0
        s = self.servo
        for i in range(4):
            s[i] += a * (cmd[i] - s[i])
        k = self.p.airframe
        rho = isa_density(self.home_amsl_m - self.pos[2])
        (fx, fy, fz), (la, ma, na) = self.forces(self.air_velocity_body(wind_ned), s[0], s[1], s[2], rho)
        thrust = s[3] * k.thrust_scale_n
        ax, ay, az = (thrust + fx) / k.mass_kg, fy / k.mass_kg, fz / k.mass_kg
        g = self.gyro
        g[0] += la * dt
        g[1] += ma * dt
        g[2] += na * dt
        self._rotate(g[0] * dt, g[1] * dt, g[2] * dt)
        d = self.dcm
        an = d[0] * ax + d[1] * ay + d[2] * az
        ae = d[3] * ax + d[4] * ay + d[5] * az
        ad = d[6] * ax + d[7] * ay + d[8] * az + GRAVITY_M_S2
        self.accel_b = [ax, ay, az]
        if self.p.ins_filter_hz > 0.0:
            if self._filters is None:
                self._filters = [_Biquad(1.0 / dt, self.p.ins_filter_hz) for _ in range(6)]
            f = self._filters
            self.gyro_f = [f[0].apply(g[0]), f[1].apply(g[1]), f[2].apply(g[2])]
            self.accel_f = [f[3].apply(ax), f[4].apply(ay), f[5].apply(az)]
        else:
            self.gyro_f = list(g)
            self.accel_f = [ax, ay, az]
        v = self.vel
        v[0] += an * dt
        v[1] += ae * dt
        v[2] += ad * dt
        self.pos[0] += v[0] * dt
        self.pos[1] += v[1] * dt
        self.pos[2] += v[2] * dt

    def _rotate(self, x: float, y: float, z: float) -> None:
        # Matrix3::rotate (R += R [w]x) then Matrix3::normalize, as SITL integrates its DCM
        d = self.dcm
        rows = []
        for i in (0, 3, 6):
            r0, r1, r2 = d[i], d[i + 1], d[i + 2]
            rows.append([r0 + r1 * z - r2 * y, r1 + r2 * x - r0 * z, r2 + r0 * y - r1 * x])
        ra, rb = rows[0], rows[1]
        err = ra[0] * rb[0] + ra[1] * rb[1] + ra[2] * rb[2]
        t0 = [ra[j] - rb[j] * 0.5 * err for j in range(3)]
        t1 = [rb[j] - ra[j] * 0.5 * err for j in range(3)]
        t2 = [t0[1] * t1[2] - t0[2] * t1[1], t0[2] * t1[0] - t0[0] * t1[2], t0[0] * t1[1] - t0[1] * t1[0]]
        out = []
        for t in (t0, t1, t2):
            n = math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
            out += [t[0] / n, t[1] / n, t[2] / n]
        self.dcm = out

    # -------------------------------------------------------------- state access
    def euler(self) -> tuple[float, float, float]:
        """Roll, pitch, yaw [rad] (yaw in [0, 2 pi))."""
        d = self.dcm
        pitch = -math.asin(max(-1.0, min(1.0, d[6])))
        roll = math.atan2(d[7], d[8])
        yaw = math.atan2(d[3], d[0]) % (2 * math.pi)
        return roll, pitch, yaw

    def set_attitude(self, roll: float, pitch: float, yaw: float) -> None:
        """Set the DCM from Euler angles [rad] (ZYX)."""
        cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                                  math.cos(yaw), math.sin(yaw))
        self.dcm = [cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy,
                    cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy,
                    -sp, sr * cp, cr * cp]


@dataclass(frozen=True)
class Trim:
    """Steady flight of the port (:func:`trim`).

    Attributes
    ----------
    alpha_rad, pitch_rad : float
        Angle of attack and pitch attitude [rad].
    elevator, throttle : float
        Elevator (+-1) and throttle (0..1) inputs of the simulator [-].
    """

    alpha_rad: float
    pitch_rad: float
    elevator: float
    throttle: float


def trim(airframe: PlaneCoefficients, tas_m_s: float, rho: float, climb_rate_m_s: float = 0.0,
         aero_speed_eas: bool = True) -> Trim:
    """Wings-level steady flight at true airspeed ``tas_m_s`` [m/s], density ``rho`` [kg/m^3],
    climbing at ``climb_rate_m_s`` [m/s]: angle of attack, elevator and throttle with the body
    forces and the pitch moment balanced (Newton's method on SIM_Plane's force model; its
    aerodynamics on the equivalent airspeed unless ``aero_speed_eas`` is False, see
    :attr:`SitlPlaneParams.aero_speed_eas`).

    Raises
    ------
    ValueError
        No trim with the throttle in 0..1, the elevator in +-1 and the wing below the stall
        (speed too low for the airframe).
    """
    gamma = math.asin(max(-0.5, min(0.5, climb_rate_m_s / tas_m_s)))
    body = SitlPlane(SitlPlaneParams(airframe=airframe, aero_speed_eas=aero_speed_eas), 0.0)
    m, gg = airframe.mass_kg, GRAVITY_M_S2

    def resid(x: tuple[float, float, float]) -> tuple[float, float, float]:
        al, de, th = x
        theta = al + gamma
        (fx, _, fz), (_, mm, _) = body.forces((tas_m_s * math.cos(al), 0.0, tas_m_s * math.sin(al)),
                                              0.0, de, 0.0, rho)
        return (fx + th * airframe.thrust_scale_n - m * gg * math.sin(theta), fz + m * gg * math.cos(theta), mm)

    x = [0.0, 0.0, 0.5]
    for _ in range(50):
        r = resid((x[0], x[1], x[2]))
        if max(abs(v) for v in r) < 1e-9:
            break
        jac = []
        for j in range(3):
            xp = list(x)
            xp[j] += 1e-6
            rp = resid((xp[0], xp[1], xp[2]))
            jac.append([(rp[i] - r[i]) / 1e-6 for i in range(3)])
        # solve J dx = -r (J[j][i] = d r_i / d x_j), Cramer's rule on the 3x3 system
        a = [[jac[j][i] for j in range(3)] for i in range(3)]
        det = _det3(a)
        if abs(det) < 1e-12:
            raise ValueError("no trim: singular Jacobian")
        dx = []
        for j in range(3):
            aj = [row[:] for row in a]
            for i in range(3):
                aj[i][j] = -r[i]
            dx.append(_det3(aj) / det)
        x = [x[i] + dx[i] for i in range(3)]
    r = resid((x[0], x[1], x[2]))
    if max(abs(v) for v in r) > 1e-6 or not 0.0 <= x[2] <= 1.0 or abs(x[1]) > 1.0 or x[0] >= airframe.alpha_stall:
        raise ValueError(f"no trim at {tas_m_s:.1f} m/s (alpha {math.degrees(x[0]):.1f} deg, elevator {x[1]:.2f}, "
                         f"throttle {x[2]:.2f})")
    return Trim(x[0], x[0] + gamma, x[1], x[2])


def _det3(a: list[list[float]]) -> float:
    return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


class Tecs:
    """``AP_TECS`` in cruise (flight stage NORMAL, airspeed sensor in use, no landing, no
    take-off, no gliding): ``update_50hz`` (height and climb rate from the navigation state, the
    speed complementary filter), ``update_pitch_throttle`` with ``_update_speed_demand``,
    ``_update_height_demand``, ``_detect_underspeed``, ``_update_energies``, ``_update_pitch``,
    ``_update_throttle_with_airspeed`` and ``_detect_bad_descent`` (``libraries/AP_TECS/AP_TECS.cpp``,
    read at 0009b9d883f10045d3b8510efbe5e0dcf99336df). Energies are specific [m^2/s^2], speeds
    true airspeeds [m/s], angles [rad], throttle 0..1.

    Parameters
    ----------
    p : TecsParams
        Gains and limits.
    pitch_lim_min_deg, pitch_lim_max_deg : float
        ``PTCH_LIM_MIN_DEG`` / ``PTCH_LIM_MAX_DEG`` [deg].
    airspeed_min_m_s : float
        ``AIRSPEED_MIN`` [m/s].
    """

    def __init__(self, p: TecsParams, pitch_lim_min_deg: float, pitch_lim_max_deg: float,
                 airspeed_min_m_s: float) -> None:
        self.p = p
        self.aspd_min = airspeed_min_m_s
        pmax = pitch_lim_max_deg if p.pitch_max_deg == 0 else min(p.pitch_max_deg, pitch_lim_max_deg)
        pmin = pitch_lim_min_deg if p.pitch_min_deg >= 0 else max(p.pitch_min_deg, pitch_lim_min_deg)
        self.pitch_maxf = math.radians(pmax)
        self.pitch_minf = min(math.radians(pmin), self.pitch_maxf)
        self.thr_maxf = max(p.throttle_max * 0.01, p.throttle_min * 0.01 + 0.01)
        self.thr_minf = p.throttle_min * 0.01

    def start(self, height_m: float, tas_m_s: float, eas2tas: float, pitch_rad: float, throttle: float) -> None:
        """Start in steady level flight at ``height_m`` [m], ``tas_m_s`` [m/s], trim ``pitch_rad``
        [rad] and ``throttle`` [0..1]: ``_initialise_states``' reset, with the integrators set to
        hold that trim (ArduPlane comes out of the take-off with them wound up; the model starts
        in cruise)."""
        p = self.p
        self.height = height_m
        self.climb_rate = 0.0
        self.vdot_buf = [0.0] * 5
        self.vdot_n = 0
        self.vel_dot = 0.0
        self.vel_dot_lpf = 0.0
        self.tas_state = tas_m_s
        self.integ_dtas = 0.0
        self.tas_max = p.airspeed_max_m_s * eas2tas
        self.tas_dem_adj = tas_m_s
        self.tas_rate_dem = 0.0
        self.tas_rate_dem_lpf = 0.0
        self.hgt_dem_in_prev = height_m
        self.hgt_dem_rate_ltd = height_m
        self.hgt_dem_lpf = height_m
        self.hgt_dem = height_m
        self.hgt_dem_prev = height_m
        self.hgt_rate_dem = 0.0
        self.max_climb_scaler = 1.0
        self.max_sink_scaler = 1.0
        self.pitch_dem_unc = pitch_rad
        self.sebdot_clip = 0
        self.thr_clip = 0
        self.underspeed = False
        self.bad_descent = False
        self.ste_err_last = 0.0
        self.last_throttle_dem = p.throttle_cruise * 0.01
        self.integ_thr = max(-0.5, min(0.5, throttle - p.throttle_cruise * 0.01))
        self.integ_seb = pitch_rad * tas_m_s * GRAVITY_M_S2
        self.integ_ke = 0.0
        self.last_pitch_dem = pitch_rad
        self.pitch_dem = pitch_rad
        self.throttle_dem = throttle
        self.load_factor = 1.0
        self.tas_min = self.aspd_min * eas2tas

    def update_50hz(self, height_m: float, climb_rate_m_s: float, eas_m_s: float, eas2tas: float,
                    accel_x_m_s2: float, dcm_c_x: float, dt: float) -> None:
        """``update_50hz`` / ``_update_speed``: ``height_m`` [m] and ``climb_rate_m_s`` [m/s] from
        the navigation solution, ``eas_m_s`` the airspeed estimate [m/s], ``accel_x_m_s2`` the
        body-x specific force [m/s^2], ``dcm_c_x`` the (down, x) element of the body-to-NED DCM."""
        p = self.p
        self.height = height_m
        self.climb_rate = climb_rate_m_s
        temp = dcm_c_x * GRAVITY_M_S2 + accel_x_m_s2
        # AverageFilterFloat_Size5: mean of the last (up to) five samples
        self.vdot_buf[self.vdot_n % 5] = temp
        self.vdot_n += 1
        self.vel_dot = sum(self.vdot_buf) / min(self.vdot_n, 5)
        alpha = dt / (dt + p.time_const_s)
        self.vel_dot_lpf = self.vel_dot_lpf * (1.0 - alpha) + self.vel_dot * alpha
        if self.thr_clip == 1:
            rate = 0.5 * self._ste_dot_min() / max(self.tas_state, self.aspd_min * eas2tas)
            self.tas_max = max(self.tas_max + dt * rate, p.airspeed_cruise_m_s * eas2tas)
        else:
            rate = 0.5 * self._ste_dot_max() / max(self.tas_state, self.aspd_min * eas2tas)
            self.tas_max += dt * rate
        self.tas_max = min(self.tas_max, p.airspeed_max_m_s * eas2tas)
        self.tas_min = self.aspd_min * eas2tas
        if p.stall_prevention:
            self.tas_min *= math.sqrt(max(self.load_factor, 0.0))
        self.tas_max = max(self.tas_max, self.tas_min)
        err = eas_m_s * eas2tas - self.tas_state
        din = err * p.spd_omega_rad_s ** 2
        if self.tas_state < 3.1:
            din = max(din, 0.0)
        self.integ_dtas += din * dt
        tas_in = self.integ_dtas + self.vel_dot + err * p.spd_omega_rad_s * 1.4142
        self.tas_state = max(3.0, self.tas_state + tas_in * dt)

    def _ste_dot_max(self) -> float:
        return self.p.clmb_max_m_s * self.max_climb_scaler * GRAVITY_M_S2

    def _ste_dot_min(self) -> float:
        return -self.p.sink_min_m_s * GRAVITY_M_S2

    def update_pitch_throttle(self, hgt_dem_m: float, eas_dem_m_s: float, eas2tas: float, load_factor: float,
                              cos_phi: float, dt: float) -> tuple[float, float]:
        """One ``update_pitch_throttle`` (flight stage NORMAL): the height demand ``hgt_dem_m``
        [m], the airspeed demand ``eas_dem_m_s`` [m/s, equivalent], the aerodynamic load factor
        and ``cos_phi`` = sqrt(a.y^2 + b.y^2) of the DCM; returns (pitch demand [rad], throttle
        demand 0..1)."""
        p = self.p
        self.load_factor = load_factor
        tc = max(p.time_const_s, 0.1)
        # don't let the height demand run on in a direction the vehicle cannot follow
        climb_cond = self.pitch_dem_unc > self.pitch_maxf or self.thr_clip == 1
        desc_cond = self.pitch_dem_unc < self.pitch_minf or self.thr_clip == -1
        if climb_cond and hgt_dem_m > self.hgt_dem_in_prev or desc_cond and hgt_dem_m < self.hgt_dem_in_prev:
            hgt_in = self.hgt_dem_in_prev
        else:
            hgt_in = hgt_dem_m
        # _update_STE_rate_lim
        climb_lim = p.clmb_max_m_s * self.max_climb_scaler
        sink_lim = p.sink_max_m_s * self.max_sink_scaler
        ste_max = climb_lim * GRAVITY_M_S2
        ste_min = -p.sink_min_m_s * GRAVITY_M_S2
        # _update_speed_demand
        tas_dem = eas_dem_m_s * eas2tas
        if self.bad_descent or self.underspeed:
            tas_dem = self.tas_min
        tas_dem = max(self.tas_min, min(self.tas_max, tas_dem))
        vmax, vmin = 0.5 * ste_max / self.tas_state, 0.5 * ste_min / self.tas_state
        prev = self.tas_dem_adj
        if tas_dem - prev > vmax * dt:
            self.tas_dem_adj, self.tas_rate_dem = prev + vmax * dt, vmax
        elif tas_dem - prev < vmin * dt:
            self.tas_dem_adj, self.tas_rate_dem = prev + vmin * dt, vmin
        else:
            self.tas_rate_dem, self.tas_dem_adj = (tas_dem - prev) / dt, tas_dem
        a = dt / (dt + tc)
        self.tas_rate_dem_lpf = self.tas_rate_dem_lpf * (1.0 - a) + self.tas_rate_dem * a
        self.tas_dem_adj = max(self.tas_min, min(self.tas_max, self.tas_dem_adj))
        # _update_height_demand (not flaring, not landing)
        hd = 0.5 * (hgt_in + self.hgt_dem_in_prev)
        self.hgt_dem_in_prev = hgt_in
        if hd - self.hgt_dem_rate_ltd > climb_lim * dt:
            self.hgt_dem_rate_ltd += climb_lim * dt
        elif hd - self.hgt_dem_rate_ltd < -sink_lim * dt:
            self.hgt_dem_rate_ltd -= sink_lim * dt
        else:
            self.hgt_dem_rate_ltd = hd
        coef = min(dt / (dt + max(p.hdem_tconst_s, dt)), 1.0)
        self.hgt_rate_dem = (self.hgt_dem_rate_ltd - self.hgt_dem_lpf) / p.hdem_tconst_s
        self.hgt_dem_lpf = self.hgt_dem_rate_ltd * coef + (1.0 - coef) * self.hgt_dem_lpf
        self.hgt_dem = self.hgt_dem_lpf
        mc = self.pitch_dem_unc > self.pitch_maxf or self.sebdot_clip == 1 or self.thr_clip == 1
        md = self.pitch_dem_unc < self.pitch_minf or self.sebdot_clip == -1 or self.thr_clip == -1
        ha = dt / max(dt + p.hdem_tconst_s, dt)
        if mc and self.hgt_dem > self.hgt_dem_prev:
            self.max_climb_scaler *= 1.0 - ha
        elif md and self.hgt_dem < self.hgt_dem_prev:
            self.max_sink_scaler *= 1.0 - ha
        else:
            self.max_climb_scaler = self.max_climb_scaler * (1.0 - ha) + ha
            self.max_sink_scaler = self.max_sink_scaler * (1.0 - ha) + ha
        self.hgt_dem_prev = self.hgt_dem
        # _detect_underspeed (the 3 s hold on clearing is not modelled: cruise never enters it)
        if self.tas_state < self.tas_min * 0.9 and self.throttle_dem >= self.thr_maxf * 0.95 or \
                self.height < self.hgt_dem and self.underspeed:
            self.underspeed = True
        else:
            self.underspeed = False
        # _update_energies
        spe_dem = self.hgt_dem * GRAVITY_M_S2
        ske_dem = 0.5 * self.tas_dem_adj ** 2
        skedot_dem = self.tas_state * (self.tas_rate_dem - self.tas_rate_dem_lpf)
        spe_est = self.height * GRAVITY_M_S2
        ske_est = 0.5 * self.tas_state ** 2
        spedot = self.climb_rate * GRAVITY_M_S2
        skedot = self.tas_state * (self.vel_dot - self.vel_dot_lpf)
        # _update_pitch
        w_ske = 2.0 if self.underspeed else max(0.0, min(2.0, p.spdweight))
        w_spe = min(2.0 - w_ske, 1.0)
        w_ske = min(w_ske, 1.0)
        seb_err = (spe_dem * w_spe - ske_dem * w_ske) - (spe_est * w_spe - ske_est * w_ske)
        sebdot_dem = self.hgt_rate_dem * GRAVITY_M_S2 * w_spe + seb_err / tc
        if sebdot_dem < -p.sink_max_m_s * GRAVITY_M_S2:
            sebdot_dem, self.sebdot_clip = -p.sink_max_m_s * GRAVITY_M_S2, -1
        elif sebdot_dem > p.clmb_max_m_s * GRAVITY_M_S2:
            sebdot_dem, self.sebdot_clip = p.clmb_max_m_s * GRAVITY_M_S2, 1
        else:
            self.sebdot_clip = 0
        sebdot_err = sebdot_dem - (spedot * w_spe - skedot * w_ske)
        total = sebdot_dem + sebdot_err * p.ptch_damp
        gain_inv = self.tas_state * GRAVITY_M_S2
        i_min = gain_inv * (self.pitch_minf - math.radians(5.0)) - total
        i_max = gain_inv * (self.pitch_maxf + math.radians(5.0)) - total
        rng = i_max - i_min
        delta = max(-0.1 * rng, min(0.1 * rng, sebdot_err * p.integ_gain * dt))
        unc = (total + self.integ_seb + delta + self.integ_ke) / gain_inv
        if unc > self.pitch_maxf and delta > 0.0 or unc < self.pitch_minf and delta < 0.0:
            c = 1.0 - dt / (dt + tc)
            self.integ_seb *= c
            self.integ_ke *= c
        else:
            self.integ_seb += delta
            self.integ_ke += (ske_est - ske_dem) * w_ske * dt / tc
        self.integ_seb = max(i_min, min(i_max, self.integ_seb))
        ke_lim = 0.25 * (self.pitch_maxf - self.pitch_minf) * gain_inv
        self.integ_ke = max(-ke_lim, min(ke_lim, self.integ_ke))
        self.pitch_dem_unc = (total + self.integ_seb + self.integ_ke) / gain_inv
        pd = max(self.pitch_minf, min(self.pitch_maxf, self.pitch_dem_unc))
        incr = dt * p.vert_acc_m_s2 / self.tas_state
        pd = max(self.last_pitch_dem - incr, min(self.last_pitch_dem + incr, pd))
        self.last_pitch_dem = self.pitch_dem = pd
        # _update_throttle_with_airspeed
        spe_err_max = max(ske_est - 0.5 * self.tas_min ** 2, 0.0)
        spe_err_min = min(ske_est - 0.5 * self.tas_max ** 2, 0.0)
        spedot_dem = (spe_dem - spe_est) / tc
        ste_err = max(spe_err_min, min(spe_err_max, spe_dem - spe_est)) + ske_dem - ske_est
        stedot_dem = max(ste_min, min(ste_max, spedot_dem + skedot_dem))
        stedot_err = stedot_dem - spedot - skedot
        fc = 2.0 * dt
        stedot_err = fc * stedot_err + (1.0 - fc) * self.ste_err_last
        self.ste_err_last = stedot_err
        if self.underspeed:
            thr = 1.0
        else:
            k_thr = 1.0 / (tc * (ste_max - ste_min) / (self.thr_maxf - self.thr_minf))
            stedot_dem += p.rll2thr * (1.0 / max(0.1, min(1.0, cos_phi * cos_phi)) - 1.0)
            ff = p.throttle_cruise * 0.01 + stedot_dem / (ste_max - ste_min) * (self.thr_maxf - self.thr_minf)
            thr = (ste_err + stedot_err * p.thr_damp) * k_thr + ff
            thr_min0 = max(0.0, min(self.thr_maxf, self.thr_minf))
            amp = 0.5 * (self.thr_maxf - thr_min0)
            imax = max(-amp, min(amp, self.thr_maxf - thr + 0.1))
            imin = max(-amp, min(amp, self.thr_minf - thr - 0.1))
            self.integ_thr = max(imin, min(imax, self.integ_thr + ste_err * p.integ_gain * dt * k_thr))
            if p.throttle_slewrate != 0:
                inc = dt * (self.thr_maxf - thr_min0) * p.throttle_slewrate * 0.01
                thr = max(self.last_throttle_dem - inc, min(self.last_throttle_dem + inc, thr))
                self.last_throttle_dem = thr
            thr += self.integ_thr
        if thr > self.thr_maxf:
            self.thr_clip, thr = 1, self.thr_maxf
        elif thr < self.thr_minf:
            self.thr_clip, thr = -1, self.thr_minf
        else:
            self.thr_clip = 0
        self.throttle_dem = thr
        # _detect_bad_descent
        stedot = spedot + skedot
        self.bad_descent = (not self.underspeed and ste_err > 200.0 and stedot < 0.0
                            and thr >= self.thr_maxf * 0.9) or (self.bad_descent and not self.underspeed
                                                                 and ste_err > 0.0)
        return pd, thr


class ArduPlaneControl:
    """ArduPlane's roll, pitch and yaw controllers and TECS (:class:`Tecs`, or the PI stand-in when
    ``params.tecs`` is ``None``), run at the main-loop rate (50 Hz).

    As in ArduPlane's scheduler (``ArduPlane/ArduPlane.cpp``: the fast tasks ``update_control_mode``
    and ``stabilize`` run before the 50 Hz ``update_speed_height`` task), the attitude loops of one
    loop use the pitch and throttle demands TECS computed in the loop before.

    Parameters
    ----------
    params : SitlPlaneParams
        Gains.
    yaw_damp, yaw_int, yaw_slip : float
        ``YAW2SRV_DAMP``, ``YAW2SRV_INT``, ``YAW2SRV_SLIP`` (0 = no yaw controller, rudder mix only).
    trim_state : Trim
        Level trim at the speed flown (the loops start at it).
    tas_per_eas : float or None
        True airspeed per unit of the airspeed the controllers read [-] (their speed scaler and
        the yaw loop's turn rate) and per unit of the airspeed demand (TECS holds the read
        airspeed at ``tas_dem / tas_per_eas``, i.e. ``AIRSPEED_CRUISE``); ``None`` = the ISA
        EAS-to-TAS ratio at the altitude. The recorded SITL plane read 22.0 m/s at 23.5 m/s true
        in still air (ratio 1.068, where the ISA gives 1.034 at 684 m).
        ``SitlPlaneParams.pitot_tas_per_eas``, when set, replaces it for the reading (not the demand).
    """

    def __init__(self, params: SitlPlaneParams, yaw_damp: float, yaw_int: float, yaw_slip: float,
                 trim_state: Trim, tas_per_eas: float | None = None) -> None:
        self.p = params
        self.tas_per_eas = tas_per_eas
        self.k_d, self.k_i, self.k_a = yaw_damp, yaw_int, yaw_slip
        self.roll_pid = _Pid(params.roll)
        self.pitch_pid = _Pid(params.pitch)
        self.trim = trim_state
        # start the pitch integrator at the trim elevator so that level flight holds from t = 0
        self.pitch_pid.integ = math.radians(trim_state.elevator / params.servo_throw * 45.0)
        self._roll_last = 0.0
        self._pitch_last = 0.0
        self._yaw_last = 0.0
        self._hp_in = 0.0
        self._hp_out = 0.0
        self._yaw_i = 0.0
        self._thr_i = trim_state.throttle
        self._hgt_i = 0.0
        self.tecs = None if params.tecs is None else Tecs(params.tecs, params.pitch_min_deg, params.pitch_max_deg,
                                                          params.airspeed_min_m_s)
        self._tecs_out: tuple[float, float] | None = None
        self._loops = 0  # main loops run (the 10 Hz tasks run on every n-th)
        self._eas_sq_f: float | None = None  # AP_Airspeed's filtered pressure, as EAS^2 [m^2/s^2]
        self._eas_read = 0.0

    def _axis(self, pid: _Pid, desired_deg_s: float, rate_rad_s: float, scaler: float, eas2tas: float,
              last: float, dt: float, underspeed: bool) -> float:
        old_i = pid.integ
        pp, ii, dd = pid.update(math.radians(desired_deg_s) * scaler * scaler, rate_rad_s * scaler * scaler,
                                dt, abs(last) >= 45.0 or underspeed)
        if underspeed:
            pid.integ = old_i
            ii = old_i
        ff = math.degrees(pid.target * pid.g.ff / (scaler * eas2tas))
        return ff + math.degrees(pp + ii + dd)

    def _tecs(self, body: SitlPlane, h: float, hdot: float, eas: float, eas2tas: float, nav_roll_rad: float,
              target_alt_m: float, eas_dem_m_s: float, dt: float) -> tuple[float, float]:
        """TECS's pitch [rad] and throttle [0..1] demands for this loop (those of the loop before),
        then TECS's update for the next (``AP_TECS::update_50hz`` and ``update_pitch_throttle`` with
        ArduPlane's ``aerodynamic_load_factor`` = 1 / sqrt(cos(nav_roll)), ``Attitude.cpp``
        ``update_load_factor``)."""
        assert self.tecs is not None
        p = self.p
        if self._tecs_out is None:
            self.tecs.start(h, eas * eas2tas, eas2tas, self.trim.pitch_rad, self.trim.throttle)
            self._tecs_out = (self.trim.pitch_rad, self.trim.throttle)
        out = self._tecs_out
        d = body.dcm
        self.tecs.update_50hz(h, hdot, eas, eas2tas, body.accel_f[0], d[6], dt)
        every = _every(p.tecs_rate_hz, dt)
        if self._loops % every:
            return out
        load = 1.0 / math.sqrt(math.cos(min(abs(nav_roll_rad), math.radians(85.0))))
        pd, thr = self.tecs.update_pitch_throttle(target_alt_m, eas_dem_m_s, eas2tas, load,
                                                  math.sqrt(d[1] * d[1] + d[4] * d[4]), dt * every)
        # Attitude.cpp calc_nav_pitch: the demand within PTCH_LIM_MIN/MAX_DEG
        self._tecs_out = (max(math.radians(p.pitch_min_deg), min(math.radians(p.pitch_max_deg), pd)), thr)
        return out

    def _pi_speed_height(self, h: float, hdot: float, tas: float, target_alt_m: float, tas_dem_m_s: float,
                         dt: float) -> tuple[float, float]:
        """The PI stand-in for TECS: climb-rate demand from the height error, pitch from it,
        throttle PI on the true airspeed; (pitch [rad], throttle [0..1])."""
        p = self.p
        hdot_dem = max(-p.sink_rate_m_s, min(p.climb_rate_m_s, (target_alt_m - h) / p.height_time_constant_s))
        self._hgt_i = max(-0.15, min(0.15, self._hgt_i + 0.01 * (hdot_dem - hdot) * dt))
        nav_pitch = self.trim.pitch_rad + math.asin(max(-0.5, min(0.5, hdot_dem / max(tas, 1.0)))) \
            + 0.03 * (hdot_dem - hdot) + self._hgt_i
        nav_pitch = max(math.radians(p.pitch_min_deg), min(math.radians(p.pitch_max_deg), nav_pitch))
        verr = tas_dem_m_s - tas
        self._thr_i = max(0.0, min(1.0, self._thr_i + 0.05 * verr * dt))
        thr = max(0.0, min(1.0, self._thr_i + 0.1 * verr + 0.05 * hdot_dem))
        return nav_pitch, thr

    def update(self, body: SitlPlane, nav_roll_rad: float, target_alt_m: float, tas_dem_m_s: float,
               wind_ned: tuple[float, float, float], dt: float) -> tuple[float, float, float, float]:
        """One main-loop update: servo commands (aileron, elevator, rudder in +-1, throttle 0..1)."""
        p = self.p
        roll, pitch, _ = body.euler()
        vb = body.air_velocity_body(wind_ned)
        tas = math.sqrt(vb[0] ** 2 + vb[1] ** 2 + vb[2] ** 2)
        eas2tas = math.sqrt(_RHO0 / isa_density(body.home_amsl_m - body.pos[2]))
        if p.pitot_tas_per_eas:
            pitot = p.pitot_tas_per_eas
        elif p.pitot_temperature_c is not None:
            pitot = sitl_pitot_tas_per_eas(isa_pressure(body.home_amsl_m - body.pos[2]), p.pitot_temperature_c)
        else:
            pitot = self.tas_per_eas or eas2tas
        eas = self._read_airspeed(tas / pitot, dt)
        scaler = max(0.5, min(2.0, p.scaling_speed_m_s / max(eas, 1.0)))
        under = eas <= p.airspeed_min_m_s
        # roll (AP_RollController::get_servo_out)
        rate = math.degrees(nav_roll_rad - roll) / p.roll.tau_s
        if p.roll.rmax_deg_s:
            rate = max(-p.roll.rmax_deg_s, min(p.roll.rmax_deg_s, rate))
        out = self._axis(self.roll_pid, rate, body.gyro_f[0], scaler, eas2tas, self._roll_last, dt, under)
        self._roll_last = out
        ail_cd = max(-4500.0, min(4500.0, out * 100.0))
        h = -body.pos[2]
        hdot = -body.vel[2]
        if self.tecs is not None:
            nav_pitch, thr = self._tecs(body, h, hdot, eas, eas2tas, nav_roll_rad, target_alt_m,
                                        tas_dem_m_s / (self.tas_per_eas or eas2tas), dt)
        else:
            nav_pitch, thr = self._pi_speed_height(h, hdot, tas, target_alt_m, tas_dem_m_s, dt)
        # pitch (AP_PitchController::get_servo_out with the turn-coordination offset)
        bank = max(-math.radians(80), min(math.radians(80), roll))
        offset = math.cos(pitch) * abs(math.degrees(GRAVITY_M_S2 / max(tas, p.airspeed_min_m_s)
                                                    * math.tan(bank) * math.sin(bank))) * p.pitch_rll
        rate = math.degrees(nav_pitch - pitch) / p.pitch.tau_s + offset
        if p.pitch.rmax_deg_s:
            rate = max(-p.pitch.rmax_deg_s, min(p.pitch.rmax_deg_s, rate))
        out = self._axis(self.pitch_pid, rate, body.gyro_f[1], scaler, eas2tas, self._pitch_last, dt, under)
        self._pitch_last = out
        elev_cd = max(-4500.0, min(4500.0, out * 100.0))
        # yaw (AP_YawController::get_servo_out) + KFF_RDDRMIX
        yaw_cd = 0.0
        aspd = max(eas, p.airspeed_min_m_s)
        rate_offset = GRAVITY_M_S2 / aspd * math.sin(bank) * p.yaw_rll
        hp_in = math.degrees(body.gyro_f[2] - rate_offset)
        self._hp_out = 0.9960080 * self._hp_out + hp_in - self._hp_in
        self._hp_in = hp_in
        if self.k_d > 0.0:
            integ_in = -self.k_i * (self.k_a * body.accel_f[1] + self._hp_out)
            if eas > p.airspeed_min_m_s:
                if self._yaw_last < -45:
                    self._yaw_i += max(integ_in * dt, 0.0)
                elif self._yaw_last > 45:
                    self._yaw_i += min(integ_in * dt, 0.0)
                else:
                    self._yaw_i += integ_in * dt
            lim = p.yaw_imax_cd * 0.01 / (self.k_d * scaler * scaler)
            self._yaw_i = max(-lim, min(lim, self._yaw_i))
            self._yaw_last = self.k_d * (self._yaw_i - self._hp_out) * scaler * scaler
            yaw_cd = max(-4500.0, min(4500.0, self._yaw_last * 100.0))
        rud_cd = max(-4500.0, min(4500.0, yaw_cd + ail_cd * p.rudder_mix))
        k = p.servo_throw / 4500.0
        self._loops += 1
        return ail_cd * k, elev_cd * k, rud_cd * k, thr

    def _read_airspeed(self, eas_sensor_m_s: float, dt: float) -> float:
        """The airspeed the autopilot uses this loop [m/s] for the sensor's present reading
        ``eas_sensor_m_s``: ``AP_Airspeed::read`` at ``airspeed_rate_hz`` (the pressure, proportional
        to the reading squared, through ``0.7 filtered + 0.3 new``; the first read starts the
        filter), held between reads and used from the loop after the read; the instantaneous reading
        when the rate is 0."""
        if self.p.airspeed_rate_hz <= 0.0:
            return eas_sensor_m_s
        if self._eas_sq_f is None:
            self._eas_sq_f = eas_sensor_m_s * eas_sensor_m_s
            self._eas_read = eas_sensor_m_s
        used = self._eas_read
        if self._loops % _every(self.p.airspeed_rate_hz, dt) == 0:
            # AP_Airspeed::update runs after this loop's attitude loops and update_speed_height
            # (scheduler priority 41 against FAST_TASK and 12): the new reading is used from the next loop
            self._eas_sq_f = 0.7 * self._eas_sq_f + 0.3 * eas_sensor_m_s * eas_sensor_m_s
            self._eas_read = math.sqrt(max(self._eas_sq_f, 0.0))
        return used


class SitlPlaneVehicle:
    """The port as the autopilot's vehicle: :class:`SitlPlane` under :class:`ArduPlaneControl`.

    Parameters
    ----------
    params : SitlPlaneParams
        Airframe, gains, rates.
    guidance_yaw : tuple of float
        (``YAW2SRV_DAMP``, ``YAW2SRV_INT``, ``YAW2SRV_SLIP``).
    home_amsl_m : float
        Height of the local origin above sea level [m].
    alt_m, yaw_rad, tas_m_s : float
        Start: height above home [m], heading [rad], true airspeed [m/s] (wings level, in trim).
    wind_ne : tuple of float
        Air-mass velocity (North, East) [m/s].
    loop_dt_s : float
        Main-loop period [s] (ArduPlane: 0.02).
    tas_per_eas : float or None
        See :class:`ArduPlaneControl`.
    """

    def __init__(self, params: SitlPlaneParams, guidance_yaw: tuple[float, float, float], home_amsl_m: float,
                 alt_m: float, yaw_rad: float, tas_m_s: float, wind_ne: tuple[float, float], loop_dt_s: float,
                 tas_per_eas: float | None = None) -> None:
        self.params = params
        self.body = SitlPlane(params, home_amsl_m)
        self.wind = (wind_ne[0], wind_ne[1], 0.0)
        tr = trim(params.airframe, tas_m_s, isa_density(home_amsl_m + alt_m), aero_speed_eas=params.aero_speed_eas)
        self.control = ArduPlaneControl(params, *guidance_yaw, trim_state=tr, tas_per_eas=tas_per_eas)
        b = self.body
        b.pos = [0.0, 0.0, -alt_m]
        b.set_attitude(0.0, tr.pitch_rad, yaw_rad)
        vb = (tas_m_s * math.cos(tr.alpha_rad), 0.0, tas_m_s * math.sin(tr.alpha_rad))
        d = b.dcm
        b.vel = [d[0] * vb[0] + d[2] * vb[2] + wind_ne[0], d[3] * vb[0] + d[5] * vb[2] + wind_ne[1],
                 d[6] * vb[0] + d[8] * vb[2]]
        b.servo = [0.0, tr.elevator, 0.0, tr.throttle]
        self.loop_dt_s = loop_dt_s
        self.substeps = max(1, round(params.physics_rate_hz * loop_dt_s))

    def step(self, nav_roll_rad: float, target_alt_m: float, tas_dem_m_s: float) -> None:
        """One main-loop period: the controllers once, then the physics sub-steps."""
        cmd = self.control.update(self.body, nav_roll_rad, target_alt_m, tas_dem_m_s, self.wind, self.loop_dt_s)
        h = self.loop_dt_s / self.substeps
        for _ in range(self.substeps):
            self.body.step(cmd, self.wind, h)

    @property
    def true_airspeed_m_s(self) -> float:
        """True airspeed [m/s]."""
        vb = self.body.air_velocity_body(self.wind)
        return math.sqrt(vb[0] ** 2 + vb[1] ** 2 + vb[2] ** 2)
