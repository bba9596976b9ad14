"""The port of ArduPilot SITL's plane physics and ArduPlane's attitude loops (lrta_mav/sim/sitl_plane.py)
and its use as the flight model's vehicle (AircraftParams.dynamics = "sitl_plane")."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from lrta_mav.errors import InputError
from lrta_mav.guidance import GRAVITY_M_S2
from lrta_mav.sim.autopilot import Simulator
from lrta_mav.sim.config import AircraftParams, SimConfig
from lrta_mav.sim.run import simulate
from lrta_mav.sim.sitl_plane import (
    PlaneCoefficients,
    SitlPlaneParams,
    SitlPlaneVehicle,
    Tecs,
    TecsParams,
    isa_density,
    isa_pressure,
    sitl_pitot_tas_per_eas,
    trim,
)
from tests.sim.helpers import square_mission

SITE_AMSL_M = 684.0  # the recorded SITL flights: CMAC 584 m + 100 m
TAS = 23.6
COORDINATED = (0.5, 1.0, 2.0)  # YAW2SRV_DAMP / INT / SLIP of the recorded tight flights
NO_YAW = (0.0, 0.0, 0.0)  # ArduPlane's defaults: rudder from KFF_RDDRMIX only


# the airspeed SITL's pitot gives the autopilot at the site (the port's default reading): TECS then
# holds TAS when the demand is set with the same ratio
PITOT = sitl_pitot_tas_per_eas(isa_pressure(SITE_AMSL_M), 30.2)


def _vehicle(yaw: tuple[float, float, float], rate_hz: float = 400.0,
             params: SitlPlaneParams | None = None) -> SitlPlaneVehicle:
    return SitlPlaneVehicle(replace(params or SitlPlaneParams(), physics_rate_hz=rate_hz), yaw,
                            SITE_AMSL_M - 100.0, 100.0, 0.0, TAS, (0.0, 0.0), 0.02, tas_per_eas=PITOT)


def _speeds(v: SitlPlaneVehicle, seconds: float, roll_deg: float) -> list[float]:
    """True airspeed [m/s] per 50 Hz step at a held bank demand."""
    out = []
    for _ in range(round(seconds / 0.02)):
        v.step(math.radians(roll_deg), 100.0, TAS)
        out.append(v.true_airspeed_m_s)
    return out


def _fly(v: SitlPlaneVehicle, seconds: float, roll_deg: float) -> list[tuple[float, float, float, float]]:
    """(t, roll deg, heading deg unwrapped, height m) per 50 Hz step."""
    out = []
    last = 0.0
    unwrapped = 0.0
    for k in range(round(seconds / 0.02)):
        v.step(math.radians(roll_deg), 100.0, TAS)
        r, _, y = v.body.euler()
        unwrapped += math.degrees(math.remainder(y - last, 2 * math.pi))
        last = y
        out.append(((k + 1) * 0.02, math.degrees(r), unwrapped, -v.body.pos[2]))
    return out


def test_level_trim_matches_the_recorded_sitl_plane() -> None:
    # SITL's level flight in three_targets_tight_w0_0 (benchmarks/sitl_dynamics.py logs): pitch -3.44 deg,
    # VFR_HUD throttle 48 % at 23.5 m/s true (SERVO_OUTPUT_RAW 1479-1480 us wings level in both kept
    # runs); the coefficients of SIM_Plane.h give the same attitude, and the same throttle with its
    # aerodynamics on the equivalent airspeed (0.481; on the true airspeed, as before h23, 0.513)
    tr = trim(PlaneCoefficients(), 23.48, isa_density(SITE_AMSL_M))
    assert math.degrees(tr.pitch_rad) == pytest.approx(-3.44, abs=0.1)
    assert tr.throttle == pytest.approx(0.48, abs=0.01)
    assert trim(PlaneCoefficients(), 23.48, isa_density(SITE_AMSL_M), aero_speed_eas=False).throttle > 0.5


def test_trim_holds_in_level_flight() -> None:
    v = _vehicle(COORDINATED)
    run = _fly(v, 20.0, 0.0)
    # TECS at 10 Hz and the 10 Hz airspeed reading leave a 5 cm settling wobble (under 5 cm run every loop)
    assert max(abs(h - 100.0) for *_, h in run) < 0.08
    assert max(abs(r) for _, r, _, _ in run) < 0.01
    assert v.true_airspeed_m_s == pytest.approx(TAS, abs=0.01)


def test_tecs_speeds_up_into_a_bank_and_settles_back() -> None:
    # AP_TECS feeds TECS_RLL2THR (10) x (1 / cos^2(phi) - 1) of energy rate forward as throttle; SIM_Plane's
    # induced drag is small, so the plane speeds up on entering the bank and the integrators take it back.
    # SITL's plane flew 1-5 % faster beyond 40 deg of bank (benchmarks/results/sitl_dynamics.md, part 3)
    v = _vehicle(COORDINATED)
    _speeds(v, 2.0, 0.0)
    bank = _speeds(v, 30.0, 45.0)
    assert 0.3 < max(bank[:150]) - TAS < 1.2
    assert abs(bank[-1] - TAS) < 0.1
    assert abs(-v.body.pos[2] - 100.0) < 1.0
    # the PI stand-in of earlier versions holds the speed flat instead
    w = _vehicle(COORDINATED, params=replace(SitlPlaneParams(), tecs=None))
    _speeds(w, 2.0, 0.0)
    assert max(_speeds(w, 5.0, 45.0)) - TAS < 0.15


def test_tecs_holds_its_trim_and_climbs_with_pitch_and_throttle() -> None:
    t = Tecs(TecsParams(), -20.0, 25.0, 10.0)
    t.start(100.0, 22.8, 1.034, math.radians(-3.4), 0.52)
    for _ in range(50):  # steady state: the integrators hold the trim it started at
        t.update_50hz(100.0, 0.0, 22.8 / 1.034, 1.034, GRAVITY_M_S2 * math.sin(math.radians(-3.4)),
                      math.sin(math.radians(3.4)), 0.02)
        pitch, thr = t.update_pitch_throttle(100.0, 22.8 / 1.034, 1.034, 1.0, 1.0, 0.02)
    assert math.degrees(pitch) == pytest.approx(-3.4, abs=0.01)
    assert thr == pytest.approx(0.52, abs=0.001)
    last = pitch
    for _ in range(100):  # 20 m more demanded, the state held: nose up (slew-limited), more throttle
        t.update_50hz(100.0, 0.0, 22.8 / 1.034, 1.034, GRAVITY_M_S2 * math.sin(math.radians(-3.4)),
                      math.sin(math.radians(3.4)), 0.02)
        pitch, thr = t.update_pitch_throttle(120.0, 22.8 / 1.034, 1.034, 1.0, 1.0, 0.02)
        assert pitch - last <= 0.02 * 7.0 / 22.8 + 1e-9  # TECS_VERT_ACC / TAS
        last = pitch
    assert math.degrees(pitch) > 0.0
    assert math.degrees(pitch) <= 15.0  # TECS_PITCH_MAX
    assert thr > 0.6


def test_no_trim_below_the_stall() -> None:
    with pytest.raises(ValueError, match="no trim"):
        trim(PlaneCoefficients(), 3.0, 1.225)


def test_roll_step_response() -> None:
    run = _fly(_vehicle(COORDINATED), 3.0, 30.0)
    t90 = next(t for t, r, _, _ in run if r >= 27.0)
    peak = max(r for _, r, _, _ in run)
    assert 0.3 < t90 < 0.6  # RLL2SRV_TCONST 0.25 s behind 0.14 s servos
    assert 30.0 < peak < 37.0  # overshoot as SITL's (45 -> 49-50 deg at the bank limit)
    assert all(abs(r - 30.0) < 1.0 for t, r, _, _ in run if t > 2.0)


@pytest.mark.parametrize("bank_deg", [20.0, 40.0])
def test_steady_coordinated_turn_matches_the_trim_of_a_banked_turn(bank_deg: float) -> None:
    # with the sideslip controller the turn settles coordinated: rate g tan(phi) / V, lift g / cos(phi)
    v = _vehicle(COORDINATED)
    run = _fly(v, 90.0, bank_deg)
    (t0, _, y0, _), (t1, r1, y1, h1) = run[-501], run[-1]
    rate = math.radians(y1 - y0) / (t1 - t0)
    assert rate == pytest.approx(GRAVITY_M_S2 * math.tan(math.radians(bank_deg)) / TAS, rel=0.04)
    assert r1 == pytest.approx(bank_deg, abs=0.5)
    assert -v.body.accel_b[2] == pytest.approx(GRAVITY_M_S2 / math.cos(math.radians(bank_deg)), rel=0.02)
    assert abs(h1 - 100.0) < 2.0


def test_without_the_yaw_controller_the_plane_slips_out_of_the_turn() -> None:
    # ArduPlane's defaults (YAW2SRV_DAMP 0): SITL's plane turned at about 0.8 of the coordinated rate
    # (docs/FLIGHT_MODEL.md); the port's fuselage side force and weathercock do the same
    run = _fly(_vehicle(NO_YAW), 40.0, 30.0)
    (t0, _, y0, _), (t1, _, y1, _) = run[-501], run[-1]
    ratio = math.radians(y1 - y0) / (t1 - t0) / (GRAVITY_M_S2 * math.tan(math.radians(30.0)) / TAS)
    assert 0.65 < ratio < 0.85


def test_sitl_rate_and_coarser_rate_agree() -> None:
    a = _fly(_vehicle(COORDINATED, 1200.0), 5.0, 40.0)
    b = _fly(_vehicle(COORDINATED, 400.0), 5.0, 40.0)
    assert max(abs(x[1] - y[1]) for x, y in zip(a, b, strict=True)) < 0.3
    assert abs(a[-1][2] - b[-1][2]) < 0.3


def test_flies_a_mission_as_the_flight_model_vehicle() -> None:
    items = square_mission()
    cfg = SimConfig(aircraft=AircraftParams(dynamics="sitl_plane", airspeed_m_s=TAS))
    log = simulate(items, cfg)
    assert log.end_reason == "rtl"
    assert [s for _, s in log.reached()][:5] == [1, 2, 3, 4, 5]
    inside = [s for s in log.samples if s.current_seq in (3, 4)]
    assert max(abs(math.degrees(s.roll_rad)) for s in inside) <= 52.0
    assert all(abs(s.airspeed_m_s - TAS) < 1.5 for s in inside)


def test_point_mass_stays_the_default_and_unknown_dynamics_are_refused() -> None:
    assert AircraftParams().dynamics == "point_mass"
    with pytest.raises(InputError, match="unknown dynamics"):
        Simulator(square_mission(), SimConfig(aircraft=AircraftParams(dynamics="6dof")))


def test_sitl_pitot_reading_matches_the_recorded_flights() -> None:
    # the kept tight flights (benchmarks/results/sitl_dynamics.md): VFR_HUD 21.98 m/s at 23.46 m/s true,
    # SCALED_PRESSURE 30.2 deg C at 684 m
    assert sitl_pitot_tas_per_eas(isa_pressure(SITE_AMSL_M), 30.2) == pytest.approx(23.46 / 21.98, abs=0.002)
    # the ISA temperature and equal pressure ratios give the ISA EAS-to-TAS ratio back
    isa_t = 15.0 - 0.0065 * SITE_AMSL_M
    assert sitl_pitot_tas_per_eas(isa_pressure(SITE_AMSL_M), isa_t, 2.0, 2.0) == pytest.approx(
        math.sqrt(1.225 / isa_density(SITE_AMSL_M)), rel=1e-3)


def test_tecs_holds_the_read_airspeed_at_the_cruise_demand() -> None:
    # the demand is AIRSPEED_CRUISE (TAS demand / tas_per_eas = 22 m/s); the plane flies the true
    # airspeed at which SITL's pitot reads 22 m/s, 22 x 1.0665 = 23.46 m/s, not 22 x 1.073
    v = SitlPlaneVehicle(SitlPlaneParams(), COORDINATED, SITE_AMSL_M - 100.0, 100.0, 0.0, 22.0 * 1.073,
                         (0.0, 0.0), 0.02, tas_per_eas=1.073)
    for _ in range(round(90.0 / 0.02)):
        v.step(0.0, 100.0, 22.0 * 1.073)
    assert v.true_airspeed_m_s == pytest.approx(22.0 * PITOT, abs=0.05)
    # reading TAS / tas_per_eas instead (pitot_temperature_c None) holds 22 x 1.073
    w = SitlPlaneVehicle(SitlPlaneParams(pitot_temperature_c=None), COORDINATED, SITE_AMSL_M - 100.0, 100.0, 0.0,
                         22.0 * 1.073, (0.0, 0.0), 0.02, tas_per_eas=1.073)
    for _ in range(round(20.0 / 0.02)):
        w.step(0.0, 100.0, 22.0 * 1.073)
    assert w.true_airspeed_m_s == pytest.approx(22.0 * 1.073, abs=0.02)


def test_ins_filter_delays_the_rate_feedback() -> None:
    # INS_GYRO_FILTER 20 Hz (the default): the rate loop's damping sees the roll rate about 11 ms
    # late, so the bank builds a little sooner and overshoots less than with the raw gyro
    assert SitlPlaneParams().ins_filter_hz == 20.0
    plain = _fly(_vehicle(COORDINATED, params=SitlPlaneParams(ins_filter_hz=0.0)), 3.0, 30.0)
    filt = _fly(_vehicle(COORDINATED), 3.0, 30.0)
    r_plain = next(r for t, r, _, _ in plain if t >= 0.3 - 1e-9)
    r_filt = next(r for t, r, _, _ in filt if t >= 0.3 - 1e-9)
    assert 0.1 < r_filt - r_plain < 1.0
    assert max(r for _, r, _, _ in filt) < max(r for _, r, _, _ in plain)
    assert abs(filt[-1][1] - 30.0) < 1.0


def test_bank_demand_is_scaled_by_cos_pitch_for_the_sitl_plane(monkeypatch: pytest.MonkeyPatch) -> None:
    # AP_L1_Control::nav_roll_cd: cos(pitch) atan(a / g) before the roll limit
    seen: list[tuple[float, float, float]] = []
    sim = Simulator(square_mission(), SimConfig(aircraft=AircraftParams(dynamics="sitl_plane", airspeed_m_s=TAS)))
    plane = sim._plane
    assert plane is not None
    step = plane.step

    def spy(nav_roll: float, alt: float, tas: float) -> None:
        seen.append((nav_roll, sim.lat_acc, plane.body.euler()[1]))
        step(nav_roll, alt, tas)

    monkeypatch.setattr(plane, "step", spy)
    for _ in range(3000):
        sim.step()
    lim = math.radians(sim.config.guidance.roll_limit_deg)
    inside = [(r, a, p) for r, a, p in seen if abs(math.atan(a / GRAVITY_M_S2)) < lim - 0.05]
    assert len(inside) > 100
    assert any(abs(p) > math.radians(1.0) for _, _, p in inside)
    for r, a, p in inside:
        assert r == pytest.approx(math.cos(p) * math.atan(a / GRAVITY_M_S2), abs=1e-12)


def test_mission_flights_use_sitls_home_altitude_for_the_air() -> None:
    # planned missions carry a home item at 0 m; the port flies in the air of SITL's default home
    # (SIM_OPOS_ALT 584 m) unless told to take the mission's
    sq = square_mission()
    items = [replace(sq[0], alt_m=0.0), *sq[1:]]  # a home item as the planner writes it
    sim = Simulator(items, SimConfig(aircraft=AircraftParams(dynamics="sitl_plane", airspeed_m_s=TAS)))
    assert sim._plane is not None and sim._plane.body.home_amsl_m == 584.0
    own = Simulator(items, SimConfig(aircraft=AircraftParams(dynamics="sitl_plane", airspeed_m_s=TAS,
                                                             sitl_plane=SitlPlaneParams(home_amsl_m=None))))
    assert own._plane is not None and own._plane.body.home_amsl_m == own.home.alt_amsl_m == 0.0
    # the lift coefficient of the trim goes as 1 / density^2 at the same true airspeed: SIM_Plane's
    # dynamic pressure is rho EAS^2 / 2 = (rho / 1.225) rho TAS^2 / 2 (SitlPlaneParams.aero_speed_eas),
    # so 12 % more in SITL's air at 684 m than at 100 m; on the true airspeed (the port before h23)
    # it went as 1 / density, 6 % more
    k = PlaneCoefficients()

    def cl_ratio(eas: bool) -> float:
        low = trim(k, TAS, isa_density(100.0), aero_speed_eas=eas)
        high = trim(k, TAS, isa_density(684.0), aero_speed_eas=eas)
        return (k.c_lift_0 + k.c_lift_a * high.alpha_rad) / (k.c_lift_0 + k.c_lift_a * low.alpha_rad)

    assert cl_ratio(True) == pytest.approx((isa_density(100.0) / isa_density(684.0)) ** 2, rel=0.01)
    assert cl_ratio(True) > 1.10
    assert cl_ratio(False) == pytest.approx(isa_density(100.0) / isa_density(684.0), rel=0.01)


def test_tecs_pitch_and_throttle_demands_change_at_10_hz() -> None:
    # ArduPlane runs AP_TECS::update_pitch_throttle from the 10 Hz update_alt task: with the 50 Hz
    # main loop the pitch and throttle demands the attitude loops get change on every fifth loop only
    assert SitlPlaneParams().tecs_rate_hz == 10.0
    v = _vehicle(COORDINATED)
    outs = []
    for _ in range(40):
        v.step(math.radians(40.0), 110.0, TAS)  # a climb in a bank keeps TECS busy
        outs.append(v.control._tecs_out)
    changes = [k for k in range(1, len(outs)) if outs[k] != outs[k - 1]]
    assert len(changes) >= 6
    assert all((b - a) % 5 == 0 for a, b in zip(changes[:-1], changes[1:], strict=True))
    # every loop (tecs_rate_hz 0, the earlier port): a new demand on (nearly) every loop
    w = _vehicle(COORDINATED, params=SitlPlaneParams(tecs_rate_hz=0.0))
    outs = []
    for _ in range(40):
        w.step(math.radians(40.0), 110.0, TAS)
        outs.append(w.control._tecs_out)
    assert sum(outs[k] != outs[k - 1] for k in range(1, len(outs))) > 30


def test_airspeed_reading_is_filtered_at_10_hz_and_used_a_loop_later() -> None:
    # AP_Airspeed::read at 10 Hz: filtered pressure = 0.7 old + 0.3 new, airspeed = sqrt(pressure);
    # held between reads; the read runs after the attitude loops, so it is used from the next loop
    assert SitlPlaneParams().airspeed_rate_hz == 10.0
    c = _vehicle(COORDINATED).control
    used = []
    for _ in range(11):
        used.append(c._read_airspeed(24.0 if c._loops >= 1 else 20.0, 0.02))
        c._loops += 1
    assert used[0] == 20.0 and used[1] == 20.0  # first read (loop 0) starts the filter at 20
    first = math.sqrt(0.7 * 20.0 ** 2 + 0.3 * 20.0 ** 2)
    assert used[1:6] == [pytest.approx(first)] * 5  # loop 5 reads 24 m/s; loop 6 uses it
    step = math.sqrt(0.7 * 20.0 ** 2 + 0.3 * 24.0 ** 2)
    assert used[6:11] == [pytest.approx(step)] * 5
    assert 20.0 < step < 24.0
    # rate 0: the instantaneous reading, as before
    d = _vehicle(COORDINATED, params=SitlPlaneParams(airspeed_rate_hz=0.0)).control
    assert d._read_airspeed(24.0, 0.02) == 24.0


def test_ac_pid_slew_limiter_cuts_p_and_d_only_when_they_oscillate() -> None:
    # SlewLimiter::modifier (SMAX 150, tau 1 s, AC_PID's slew scale 45): one fast change of the
    # P + D output leaves the gains alone; the same change back and forth twice within a window
    # (an oscillation) cuts them, never below 10 %, and they recover once it stops
    from lrta_mav.sim.sitl_plane import _SlewLimiter

    one = _SlewLimiter(150.0, 1.0)
    mods = [one.modifier(s, 0.02) for s in [0.0] * 10 + [20.0] * 40]  # a 1000/s step, once
    assert min(mods) == 1.0
    osc = _SlewLimiter(150.0, 1.0)
    mods = [osc.modifier(20.0 if (k // 10) % 2 else 0.0, 0.02) for k in range(100)]  # 2.5 Hz square wave
    assert 0.1 < min(mods) < 0.5
    calm = [osc.modifier(0.0, 0.02) for _ in range(300)]
    assert calm[-1] == 1.0
    assert _SlewLimiter(0.0, 1.0).modifier(1e6, 0.02) == 1.0
    # the plane.parm loops carry the AC_PID default, 150
    assert SitlPlaneParams().roll.smax == 150.0 and SitlPlaneParams().pitch.smax == 150.0
