"""The vehicle's guidance parameters: read (PARAM_REQUEST_READ), write (PARAM_SET, read back), check.

A plan is only flyable with the guidance it assumed: the turn radius the planner used and the
waypoint spacing depend on ``NAVL1_PERIOD``, ``NAVL1_DAMPING``, ``WP_RADIUS``, ``ROLL_LIMIT_DEG``
and ``AIRSPEED_CRUISE``, on ArduPlane also on its sideslip controller (``YAW2SRV_DAMP``,
``YAW2SRV_INT``, ``YAW2SRV_SLIP``: a plan made with it on is refused by a vehicle with it off) and,
where the plan returns onto the RTL circle, ``RTL_RADIUS`` (PX4: ``NPFG_PERIOD``, ``NPFG_DAMPING``,
``NAV_ACC_RAD``, ``FW_R_LIM``, ``FW_AIRSPD_TRIM``; names from :mod:`lrta_mav.autopilots`).
:func:`guidance_checker` reads them before an upload and refuses
(:class:`~lrta_mav.uplink.errors.ParameterError`) when the vehicle would fly wider than planned,
giving the values and the radius it would really fly:

* ArduPilot: the radius flown round the planned arcs is ``r (r - R) = L1^2 / 2`` with the vehicle's
  ``L1 = (1/pi) NAVL1_DAMPING NAVL1_PERIOD V`` (:mod:`lrta_mav.guidance`), at least its bank-limited
  radius ``V^2 / (g tan ROLL_LIMIT_DEG)``, with
  ``V = AIRSPEED_CRUISE`` + the planned wind; refused when that exceeds the planned flown radius by more
  than :data:`RADIUS_TOLERANCE_M`. A larger ``WP_RADIUS`` is refused when some waypoint leaves its
  acceptance radius to it (param2 = 0).
* PX4: its NPFG turn radius is not modelled, so each parameter is compared with the plan's in the
  direction that widens the flown path (period, damping, acceptance radius, airspeed larger; roll
  limit smaller).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.autopilots import GUIDANCE_FIELDS, Profile
from lrta_mav.guidance import Guidance, flown_radius_m
from lrta_mav.uplink.errors import ParameterError
from lrta_mav.uplink.link import VehicleSession

#: Flown radius above the planned one that is still accepted [m] (float noise, not a margin).
RADIUS_TOLERANCE_M = 0.5


def _name(raw: Any) -> str:
    text = raw if isinstance(raw, str) else bytes(raw).decode(errors="replace")
    return text.rstrip("\x00")


def _f32(x: float) -> float:
    return float(np.float32(x))


def read_params(s: VehicleSession, names: Iterable[str]) -> dict[str, float]:
    """Read parameters by name with ``PARAM_REQUEST_READ`` (re-sent on timeout).

    Raises
    ------
    ParameterError
        The vehicle does not answer for a parameter (it may not have it).
    """
    out: dict[str, float] = {}
    for name in names:
        out[name] = _read_one(s, name)
    return out


def _read_one(s: VehicleSession, name: str) -> float:
    tries = 0
    start = s.clock()
    while True:
        s.send(s.conn.mav.param_request_read_encode(s.target_system, s.target_component, name.encode(), -1))
        tries += 1
        sent = s.clock()
        deadline = sent + s.rtt.timeout_s
        while s.clock() < deadline:
            msg = s.recv(deadline - s.clock(), types=("PARAM_VALUE",))
            if msg is not None and _name(msg.param_id) == name:
                if tries == 1:
                    s.rtt.sample(s.clock() - sent)
                return float(msg.param_value)
        if tries > s.timing.retries and s.clock() - start >= s.timing.patience_s:
            raise ParameterError(f"the vehicle did not answer PARAM_REQUEST_READ for {name} ({tries} tries): it may "
                                 "not have this parameter", step=f"params: read {name}")


def write_params(s: VehicleSession, values: dict[str, float]) -> dict[str, float]:
    """Write parameters with ``PARAM_SET`` and check each ``PARAM_VALUE`` echo; returns what was read back.

    Raises
    ------
    ParameterError
        No echo, or the vehicle kept another value.
    """
    out: dict[str, float] = {}
    for name, value in values.items():
        tries = 0
        start = s.clock()
        got: float | None = None
        while got is None:
            s.send(s.conn.mav.param_set_encode(s.target_system, s.target_component, name.encode(), float(value),
                                               mavlink.MAV_PARAM_TYPE_REAL32))
            tries += 1
            deadline = s.clock() + s.rtt.timeout_s
            while s.clock() < deadline:
                msg = s.recv(deadline - s.clock(), types=("PARAM_VALUE",))
                if msg is not None and _name(msg.param_id) == name:
                    got = float(msg.param_value)
                    break
            if got is None and tries > s.timing.retries and s.clock() - start >= s.timing.patience_s:
                raise ParameterError(f"no PARAM_VALUE after setting {name} {tries} times", step=f"params: set {name}")
        back = _read_one(s, name)
        if _f32(back) != _f32(value) and not math.isclose(back, value, rel_tol=1e-6, abs_tol=1e-6):
            raise ParameterError(f"the vehicle keeps {name} = {back:g} after PARAM_SET {value:g}",
                                 step=f"params: set {name}")
        out[name] = back
        s.note(f"params: set {name} = {back:g} (read back)")
    return out


@dataclass(frozen=True)
class PlannedGuidance:
    """What a plan assumed of the vehicle's guidance.

    Attributes
    ----------
    guidance : Guidance
        The settings the plan was made for (:class:`lrta_mav.guidance.Guidance`).
    commanded_radius_m : float
        Radius of the planned arcs [m].
    wind_m_s : float
        Wind the plan allowed for [m/s] (added to the airspeed in L1).
    waypoints_without_acceptance : int
        NAV_WAYPOINTs that leave their acceptance radius to ``WP_RADIUS`` (param2 = 0).
    """

    guidance: Guidance
    commanded_radius_m: float
    wind_m_s: float = 0.0
    waypoints_without_acceptance: int = 0
    rtl_circle: bool = False

    def values(self) -> dict[str, float]:
        """By mission field name (:data:`lrta_mav.autopilots.GUIDANCE_FIELDS`); ``rtl_radius_m`` only
        when the plan leads its return onto the RTL circle (:attr:`rtl_circle`)."""
        g = self.guidance
        out = {"navl1_period_s": g.navl1_period_s, "navl1_damping": g.navl1_damping, "wp_radius_m": g.wp_radius_m,
               "roll_limit_deg": g.roll_limit_deg, "airspeed_m_s": g.airspeed_cruise_m_s,
               "yaw2srv_damp": g.yaw2srv_damp, "yaw2srv_int": g.yaw2srv_int, "yaw2srv_slip": g.yaw2srv_slip}
        if self.rtl_circle:
            out["rtl_radius_m"] = g.rtl_radius_m
        return out

    def flown_radius_m(self, g: Guidance | None = None) -> float:
        """Radius ArduPlane flies round the planned arcs with settings ``g`` (default: the planned) [m]."""
        g = g or self.guidance
        v = g.airspeed_cruise_m_s + self.wind_m_s
        return max(flown_radius_m(self.commanded_radius_m, g.l1_distance_m(v)), g.bank_limited_radius_m(v))


def check_guidance(profile: Profile, planned: PlannedGuidance, vehicle: dict[str, float]) -> tuple[bool, str]:
    """Whether a vehicle with parameters ``vehicle`` (its names) flies the plan no wider than planned.

    Returns
    -------
    ok : bool
    text : str
        The values (vehicle vs planned) and, for ArduPilot, the radius it would fly.
    """
    names = profile.guidance_params
    want = planned.values()
    have = {f: vehicle[names[f]] for f in GUIDANCE_FIELDS if f in want and names.get(f) in vehicle}
    vals = ", ".join(f"{names[f]} {have[f]:g}" + ("" if _f32(have[f]) == _f32(want[f]) else f" (planned {want[f]:g})")
                     for f in GUIDANCE_FIELDS if f in have)
    if profile.name == "ardupilot":
        g_veh = replace(planned.guidance, navl1_period_s=have["navl1_period_s"], navl1_damping=have["navl1_damping"],
                        wp_radius_m=have["wp_radius_m"], roll_limit_deg=have["roll_limit_deg"],
                        airspeed_cruise_m_s=have["airspeed_m_s"], yaw2srv_damp=have["yaw2srv_damp"],
                        yaw2srv_int=have["yaw2srv_int"], yaw2srv_slip=have["yaw2srv_slip"])
        r_plan = planned.flown_radius_m()
        r_veh = planned.flown_radius_m(g_veh)
        problems = []
        if planned.guidance.sideslip_control and not g_veh.sideslip_control:
            problems.append("the plan assumes ArduPlane's sideslip controller (YAW2SRV_DAMP, YAW2SRV_INT and "
                            "YAW2SRV_SLIP above 0: coordinated turns); without it the aircraft turns at about "
                            "0.8 of the coordinated rate and cannot follow the planned arcs")
        rtl_want = want.get("rtl_radius_m")
        if rtl_want is not None and _f32(have.get("rtl_radius_m", rtl_want)) != _f32(rtl_want):
            problems.append(f"RTL_RADIUS {have['rtl_radius_m']:g} m: the planned return leads onto a circle of "
                            f"{rtl_want:g} m round home")
        if r_veh > r_plan + RADIUS_TOLERANCE_M:
            problems.append(f"with these settings it would fly the {planned.commanded_radius_m:.1f} m arcs at about "
                            f"{r_veh:.1f} m, wider than the {r_plan:.1f} m planned")
        if planned.waypoints_without_acceptance and have["wp_radius_m"] > want["wp_radius_m"] + 1e-6:
            problems.append(f"WP_RADIUS {have['wp_radius_m']:g} m is larger than the {want['wp_radius_m']:g} m planned "
                            f"for {planned.waypoints_without_acceptance} waypoint(s) without their own acceptance "
                            "radius")
        if problems:
            return False, "; ".join(problems) + f" ({vals})"
        return True, f"{vals}; flown radius {r_veh:.1f} m (planned {r_plan:.1f} m)"
    wider = []
    for f, worse_if_larger in (("navl1_period_s", True), ("navl1_damping", True), ("wp_radius_m", True),
                               ("roll_limit_deg", False), ("airspeed_m_s", True)):
        if f not in have:
            continue
        if (have[f] > want[f] + 1e-6) if worse_if_larger else (have[f] < want[f] - 1e-6):
            wider.append(f"{names[f]} {have[f]:g} (planned {want[f]:g})")
    if wider:
        return False, (f"{profile.label}'s turn radius is not modelled; compared one by one, these would fly wider "
                       f"than planned: {', '.join(wider)} ({vals})")
    return True, vals


def guidance_checker(planned: PlannedGuidance, *, write: bool = False) -> Callable[[VehicleSession], str | None]:
    """A ``check_params`` callback for :func:`lrta_mav.uplink.upload_mission` (see the module docstring).

    With ``write`` the planned values are written first (PARAM_SET, read back, verified). The
    callback returns one line for the upload's history.
    """

    def check(s: VehicleSession) -> str | None:
        prof = s.profile
        names = prof.guidance_params
        if not names:
            return f"params: {prof.label} has no known guidance parameters: check skipped"
        want = planned.values()
        wrote = ""
        if write:
            done = write_params(s, {names[f]: want[f] for f in GUIDANCE_FIELDS if f in names and f in want})
            wrote = "set " + ", ".join(f"{k}={v:g}" for k, v in done.items()) + " (PARAM_SET, read back); "
        have = read_params(s, [names[f] for f in GUIDANCE_FIELDS if f in names and f in want])
        ok, text = check_guidance(prof, planned, have)
        if not ok:
            raise ParameterError(f"{wrote}the vehicle would fly wider than planned: {text}; nothing was uploaded",
                                 step="params: check")
        return f"params: {wrote}{text}: no wider than planned"

    return check


__all__ = ["RADIUS_TOLERANCE_M", "PlannedGuidance", "check_guidance", "guidance_checker", "read_params",
           "write_params"]
