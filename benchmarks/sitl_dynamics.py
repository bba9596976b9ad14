"""The SITL plane's guidance, bank response and turn rate, part by part, against the flight model
(issue 12, part 4: why the model's target margins do not agree with SITL's within 1 m).

Reads the logs ``benchmarks/sitl_flights.py --keep DIR`` kept for the tight example missions
(``NAME_tight_wS_D.sitl.tlog`` with the ``.waypoints`` flown) and measures, on SITL's own telemetry:

1. *Guidance*: the model's L1 law (``lrta_mav.sim.l1``) fed SITL's position, ground velocity and
   current leg, against SITL's ``NAV_CONTROLLER_OUTPUT.nav_roll``, at message offsets -1, 0, +1.
2. *Bank response*: the model's bank laws driven by SITL's recorded bank demands, against SITL's
   ``ATTITUDE.roll``: the default first-order lag and a second-order law with dead time whose
   parameters are fitted on a grid (on every third flight; RMS reported on all).
3. *Turn rate and sideslip*: SITL's air-relative course rate regressed on ``g tan(phi) / V`` per
   side of the turn, and its body heading minus the air course per degree of bank.
2b. *The SITL physics port* (``AircraftParams.dynamics = "sitl_plane"``, ``lrta_mav/sim/sitl_plane.py``)
   driven open loop by the same recorded demands: its roll against SITL's over each flight, and
   its air course 5 s ahead from SITL's state (beside the model's bank lag + turn law driven the
   same way).
4. *Closed loop*: the model flown on the same waypoints with the defaults, with the fitted parts,
   and with small changes of them, both logs scored by ``lrta-mav replay``'s own code
   (``sitl_model_gap.replay_margins``: the window cut at the start and end lines, its ends scored
   at the lines): flights whose smallest margin agrees within 1 m, per-target margin gap RMS; and
   heading and position RMS at the same distance flown (``sitl_model_gap.window``'s samples).

    python benchmarks/sitl_dynamics.py KEEP_DIR [--markdown benchmarks/results/sitl_dynamics.md]
    python benchmarks/sitl_dynamics.py KEEP_DIR --port-only [--markdown FILE]

``--port-only`` runs part 4 for the point mass's defaults and the SITL physics port's settings
alone (:data:`PORT_SETTINGS`: the defaults, and one change at a time; ``--settings K``: the first K),
with the per-flight smallest-margin gaps, also scored on the window's samples alone (without the
edge poses on the lines, how ``replay`` scored before ``window_edges``), and writes that section
only (about 6 CPU s per flight and port setting, and 110 CPU s of planning).

CPU time is printed; the closed-loop part flies 15 flights per setting (about 20 CPU s each).
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from sitl_model_gap import MISSIONS, best_margin, kept_cases, replay_margins, window  # noqa: E402

from lrta_mav.formats.wpl import format_wpl, read_wpl  # noqa: E402
from lrta_mav.geo import LocalFrame  # noqa: E402
from lrta_mav.guidance import GRAVITY_M_S2  # noqa: E402
from lrta_mav.items import MAV_CMD_NAV_WAYPOINT, mission_home  # noqa: E402
from lrta_mav.mission.flightmodel import mission_config  # noqa: E402
from lrta_mav.sim.config import AircraftParams, Wind  # noqa: E402
from lrta_mav.sim.l1 import L1Controller  # noqa: E402
from lrta_mav.sim.run import simulate  # noqa: E402
from lrta_mav.sim.sitl_plane import SitlPlaneParams, SitlPlaneVehicle  # noqa: E402
from lrta_mav.sim.telemetry import tlog_bytes  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

AIRBORNE_M = 60.0  # samples above this height [m] count (take-off and landing left out)
PORT = "SITL physics port (dynamics sitl_plane, 400 Hz)"


def load_sitl(path: Path) -> dict[str, np.ndarray]:
    """SITL's 10 Hz telemetry on the ATTITUDE clock: t [s], roll, yaw [rad], position (lat, lon
    [deg]), height [m], ground velocity N/E [m/s], the nav_roll [deg] of the NAV_CONTROLLER_OUTPUT
    that followed each ATTITUDE, and the current mission item."""
    from pymavlink import mavutil

    m = mavutil.mavlink_connection(str(path))
    att: list[tuple[float, ...]] = []
    gpi: list[tuple[float, ...]] = []
    nav: list[tuple[float, float]] = []
    cur: list[tuple[float, float]] = []
    last = None
    while (msg := m.recv_match(type=["ATTITUDE", "NAV_CONTROLLER_OUTPUT", "GLOBAL_POSITION_INT",
                                      "MISSION_CURRENT"])) is not None:
        kind = msg.get_type()
        if kind == "ATTITUDE":
            last = msg.time_boot_ms / 1e3
            att.append((last, msg.roll, msg.yaw, msg.pitch))
        elif kind == "GLOBAL_POSITION_INT":
            gpi.append((msg.time_boot_ms / 1e3, msg.lat / 1e7, msg.lon / 1e7, msg.relative_alt / 1e3,
                        msg.vx / 100.0, msg.vy / 100.0))
        elif last is not None and kind == "NAV_CONTROLLER_OUTPUT":
            nav.append((last, msg.nav_roll))
        elif last is not None:
            cur.append((last, msg.seq))
    a, g, n, c = (np.array(x) for x in (att, gpi, nav, cur))
    t = a[:, 0]
    out = {"t": t, "roll": a[:, 1], "yaw": np.unwrap(a[:, 2]), "pitch": a[:, 3],
           "nav_roll": np.interp(t, n[:, 0], n[:, 1])}
    for i, k in enumerate(("lat", "lon", "alt", "vn", "ve"), start=1):
        out[k] = np.interp(t, g[:, 0], g[:, i])
    out["seq"] = np.round(np.interp(t, c[:, 0], c[:, 1])).astype(int)
    return out


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a)))) if a.size else math.nan


# ------------------------------------------------------------------ 1. guidance
def guidance_replay(case: dict[str, Any], d: dict[str, np.ndarray]) -> dict[int, float]:
    """RMS [deg] of the model's L1 bank demand on SITL's states minus SITL's nav_roll taken
    ``k`` messages later, for k = -1, 0, +1 (waypoint legs after the start, both ends known)."""
    items = case["items"]
    home = mission_home(items, case["tag"])
    fr = LocalFrame(home.lat_deg, home.lon_deg)
    wp = {it.seq: fr.to_local(it.lat_deg, it.lon_deg) for it in items if it.command == MAV_CMD_NAV_WAYPOINT}
    e, n = fr.to_local(d["lat"], d["lon"])
    l1 = L1Controller(case["cfg"].guidance, case["cfg"].l1_gain)
    lim = case["cfg"].guidance.roll_limit_deg
    lo, hi = min(wp) + 2, max(wp)
    dem = np.full(len(d["t"]), np.nan)
    for k, s in enumerate(d["seq"]):
        if lo <= s <= hi and s - 1 in wp and d["alt"][k] > AIRBORNE_M:
            (ae, an), (be, bn) = wp[s - 1], wp[s]
            acc = l1.waypoint((an, ae), (bn, be), (float(n[k]), float(e[k])), (d["vn"][k], d["ve"][k]),
                              d["yaw"][k], 0.1)
            dem[k] = max(-lim, min(lim, math.degrees(math.atan(acc / GRAVITY_M_S2))))
    out = {}
    for shift in (-1, 0, 1):
        later = np.roll(d["nav_roll"], -shift)
        ok = ~np.isnan(dem)
        ok[:2] = ok[-2:] = False
        out[shift] = _rms((dem - later)[ok])
    return out


# ------------------------------------------------------------------ 2. bank response
def bank_response(t: np.ndarray, demand_deg: np.ndarray, wn: float, zeta: float, delay_s: float,
                  rate_deg_s: float, tau_s: float = 0.0, dt: float = 0.02) -> np.ndarray:
    """The bank [deg] at the times ``t`` of a law driven by ``demand_deg`` (held between samples):
    second order (``wn`` > 0) or first order with time constant ``tau_s``; rate limited, delayed."""
    tt = np.arange(t[0], t[-1], dt)
    idx = np.clip(np.searchsorted(t, tt - delay_s, side="right") - 1, 0, len(t) - 1)
    dd = demand_deg[idx]
    phi = p = 0.0
    out = np.empty(len(tt))
    for k in range(len(tt)):
        if wn > 0:
            p = max(-rate_deg_s, min(rate_deg_s, p + (wn * wn * (dd[k] - phi) - 2.0 * zeta * wn * p) * dt))
        else:
            p = max(-rate_deg_s, min(rate_deg_s, (dd[k] - phi) / max(tau_s, dt)))
        phi += p * dt
        out[k] = phi
    return np.interp(t, tt, out)


def bank_series(d: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """t, SITL's roll [deg], its demand [deg] at the time of the state it was computed from (the
    NAV_CONTROLLER_OUTPUT after the next ATTITUDE: part 1's best offset), airborne mask."""
    t = d["t"]
    return t, np.degrees(d["roll"]), np.interp(t, t - 0.1, d["nav_roll"]), d["alt"] > AIRBORNE_M


def bank_fit(series: list[tuple[np.ndarray, ...]]) -> dict[str, Any]:
    """Grid-fit the second-order law on every third flight; RMS [deg] of each law on all."""
    def rms(fl: list[tuple[np.ndarray, ...]], **kw: float) -> float:
        e = [(bank_response(t, dem, **kw) - r)[air] for t, r, dem, air in fl]
        return _rms(np.concatenate(e))

    fit = series[::3]
    grid = [dict(wn=wn, zeta=z, delay_s=td, rate_deg_s=rr) for wn in (4.0, 5.0, 6.0, 7.0, 8.0)
            for z in (0.3, 0.4, 0.5, 0.6) for td in (0.0, 0.1, 0.15, 0.2, 0.25) for rr in (60.0, 80.0, 100.0)]
    best = min(grid, key=lambda kw: rms(fit, **kw))
    ac = AircraftParams()
    default = dict(wn=0.0, zeta=0.0, delay_s=0.0, rate_deg_s=ac.roll_rate_limit_deg_s, tau_s=ac.roll_time_constant_s)
    first = [dict(default, tau_s=tau, rate_deg_s=rr) for tau in (0.2, 0.3, 0.4, 0.5) for rr in (60.0, 80.0)]
    best_first = min(first, key=lambda kw: rms(fit, **kw))
    return {"second": best, "second_rms": rms(series, **best), "default_rms": rms(series, **default),
            "first": best_first, "first_rms": rms(series, **best_first), "fit_flights": len(fit)}


# ------------------------------------------------------------------ 3. turn rate and sideslip
def turn_rate(logs: list[tuple[dict[str, np.ndarray], tuple[float, float]]]) -> dict[str, float]:
    """Least-squares ratio of SITL's air-relative course rate to ``g tan(phi) / V`` in left and
    right turns, and the sideslip (body heading minus air course) per degree of bank, inside the
    mission (current item past the start, bank beyond 3 deg)."""
    rows = []
    for d, (w_spd, w_from) in logs:
        wn, we = Wind(w_spd, w_from).velocity_ne()
        an, ae = d["vn"] - wn, d["ve"] - we
        va = np.hypot(an, ae)
        chi = np.unwrap(np.arctan2(ae, an))
        k = (d["alt"] > AIRBORNE_M) & (d["seq"] >= 2) & (d["seq"] < d["seq"].max()) & (va > 15.0) \
            & (np.abs(d["roll"]) > math.radians(3.0))
        slip = np.degrees(np.remainder(d["yaw"] - chi + np.pi, 2 * np.pi) - np.pi)
        rows.append(np.c_[np.gradient(chi, d["t"]), GRAVITY_M_S2 * np.tan(d["roll"]) / np.maximum(va, 1.0),
                          np.degrees(d["roll"]), slip][k])
    x = np.concatenate(rows)
    left = x[:, 2] < 0
    out: dict[str, float] = {"samples": float(len(x))}
    for name, k in (("left", left), ("right", ~left)):
        out[f"rate_{name}"] = float(np.sum(x[k, 0] * x[k, 1]) / np.sum(x[k, 1] ** 2))
        out[f"slip_{name}"] = float(-np.sum(x[k, 3] * x[k, 2]) / np.sum(x[k, 2] ** 2))
    return out


def course_drift(logs: list[tuple[dict[str, np.ndarray], tuple[float, float]]], left: float, right: float,
                 horizon: int = 50) -> tuple[float, float]:
    """Mean and RMS [deg] of the air course predicted ``horizon`` samples (10 Hz) ahead by the
    turn law ``scale * g tan(phi) / V`` driven by SITL's own bank and airspeed, minus SITL's air
    course, from every 20th sample inside the mission."""
    errs = []
    for d, (w_spd, w_from) in logs:
        wn, we = Wind(w_spd, w_from).velocity_ne()
        an, ae = d["vn"] - wn, d["ve"] - we
        va = np.maximum(np.hypot(an, ae), 1.0)
        chi = np.unwrap(np.arctan2(ae, an))
        t = d["t"]
        rate = np.where(d["roll"] < 0, left, right) * GRAVITY_M_S2 * np.tan(d["roll"]) / va
        k = (d["alt"] > AIRBORNE_M) & (d["seq"] >= 2) & (d["seq"] < d["seq"].max())
        for s0 in np.where(k)[0][::20]:
            s1 = s0 + horizon
            if s1 < len(t) and k[s1]:
                errs.append(math.degrees(chi[s0] + float(np.sum(rate[s0:s1] * np.diff(t[s0:s1 + 1]))) - chi[s1]))
    e = np.array(errs)
    return float(e.mean()), _rms(e)


# ------------------------------------------------------------------ 2b. the SITL physics port, open loop
def _port_at(case: dict[str, Any], d: dict[str, np.ndarray], k: int) -> SitlPlaneVehicle:
    """The port started at SITL's state of sample ``k``: attitude, ground velocity, height."""
    cfg = case["cfg"]
    g = cfg.guidance
    home = mission_home(case["items"], case["tag"])
    wn, we = Wind(*case["wind"]).velocity_ne()
    ac = cfg.aircraft
    sp = ac.sitl_plane or SitlPlaneParams()
    veh = SitlPlaneVehicle(replace(sp, physics_rate_hz=ac.physics_rate_hz),
                           (g.yaw2srv_damp, g.yaw2srv_int, g.yaw2srv_slip),
                           home.alt_amsl_m if sp.home_amsl_m is None else sp.home_amsl_m, float(d["alt"][k]),
                           float(d["yaw"][k]), ac.airspeed_m_s, (wn, we), cfg.dt_s, tas_per_eas=ac.tas_ratio)
    b = veh.body
    b.set_attitude(float(d["roll"][k]), float(d["pitch"][k]), float(d["yaw"][k]))
    b.vel = [float(d["vn"][k]), float(d["ve"][k]), 0.0]
    return veh


def port_open_loop(case: dict[str, Any], d: dict[str, np.ndarray], horizon: int = 50,
                   every: int = 40, warmup: int = 100) -> dict[str, np.ndarray]:
    """The port driven by SITL's recorded bank demand (``bank_series``) and height: (a) over the
    whole mission from its first sample, roll error [deg] at SITL's samples, with the default
    first-order bank lag's error on the same samples; (b) from every ``every``-th sample, started
    cold at SITL's state, the air course ``horizon`` samples (10 Hz) later minus SITL's [deg], for
    the port and for the model's bank lag + turn law (``turn_efficiency`` of the case) driven by the
    same demands, and for the port also started warm (``warmup`` samples earlier on the recorded
    demands, then set to SITL's attitude, velocity and height at the start); (c) the course change
    over ``horizon`` samples inside the continuous run of (a) minus SITL's, every 20th sample, port
    and model."""
    cfg = case["cfg"]
    t, roll_deg, dem_deg, air = bank_series(d)
    k = air & (d["seq"] >= 2) & (d["seq"] < d["seq"].max())
    idx = np.where(k)[0]
    dt = cfg.dt_s
    wn, we = Wind(*case["wind"]).velocity_ne()

    def fly(k0: int, k1: int, reset_at: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        veh = _port_at(case, d, k0)
        tt = np.arange(t[k0], t[k1] + 1e-9, dt)
        # the demand held between SITL's 10 Hz samples, as the autopilot holds it between navigations
        dd = np.radians(dem_deg[np.clip(np.searchsorted(t, tt, side="right") - 1, 0, len(t) - 1)])
        hh = np.interp(tt, t, d["alt"])
        rl, ch = np.empty(len(tt)), np.empty(len(tt))
        i_reset = int(np.searchsorted(tt, t[reset_at] - 1e-9)) if reset_at is not None else -1
        for i in range(len(tt)):
            if i == i_reset and reset_at is not None:
                # warm start: SITL's attitude, velocity and height; the controllers', servos' and
                # body rates' states stay those of the warm-up on the recorded demands
                w = _port_at(case, d, reset_at).body
                veh.body.dcm, veh.body.vel, veh.body.pos = w.dcm, w.vel, [veh.body.pos[0], veh.body.pos[1], w.pos[2]]
            b = veh.body
            rl[i] = b.euler()[0]
            ch[i] = math.atan2(b.vel[1] - we, b.vel[0] - wn)
            veh.step(float(dd[i]), float(hh[i]), cfg.aircraft.airspeed_m_s)
        return np.interp(t[k0:k1 + 1], tt, np.degrees(rl)), np.interp(t[k0:k1 + 1], tt, np.unwrap(ch))

    k0, k1 = int(idx[0]), int(idx[-1])
    rl, ch_run = fly(k0, k1)
    ac = AircraftParams()
    lag = bank_response(t[k0:k1 + 1], dem_deg[k0:k1 + 1], 0.0, 0.0, 0.0, ac.roll_rate_limit_deg_s,
                        ac.roll_time_constant_s)
    sel = k[k0:k1 + 1]
    roll_err = (rl - roll_deg[k0:k1 + 1])[sel]
    lag_err = (lag - roll_deg[k0:k1 + 1])[sel]
    an, ae = d["vn"] - wn, d["ve"] - we
    chi = np.unwrap(np.arctan2(ae, an))
    eta = cfg.turn_efficiency
    port_c, port_w, model_c = [], [], []
    for s0 in idx[::every]:
        s1 = s0 + horizon
        if s1 >= len(t) or not k[s1]:
            continue
        _, ch = fly(int(s0), int(s1))
        port_c.append(math.degrees(math.remainder(ch[-1] - chi[s1], 2 * math.pi)))
        _, ch = fly(max(k0, int(s0) - warmup), int(s1), reset_at=int(s0))
        port_w.append(math.degrees(math.remainder(ch[-1] - chi[s1], 2 * math.pi)))
        # the model's bank law and turn law from the same start, driven by the same demands
        seg = _lag_from(t[s0:s1 + 1], dem_deg[s0:s1 + 1], roll_deg[s0], ac.roll_time_constant_s,
                        ac.roll_rate_limit_deg_s, dt)
        va = np.maximum(np.hypot(an[s0:s1 + 1], ae[s0:s1 + 1]), 1.0)
        rate = eta * GRAVITY_M_S2 * np.tan(np.radians(seg)) / va
        c1 = chi[s0] + float(np.sum(rate[:-1] * np.diff(t[s0:s1 + 1])))
        model_c.append(math.degrees(c1 - chi[s1]))
    # (c) the same 5 s course changes inside the one continuous run (controller states warmed up)
    va_run = np.maximum(np.hypot(an, ae), 1.0)[k0:k1 + 1]
    rate_run = eta * GRAVITY_M_S2 * np.tan(np.radians(lag)) / va_run
    chi_model = chi[k0] + np.concatenate([[0.0], np.cumsum(rate_run[:-1] * np.diff(t[k0:k1 + 1]))])
    run_p, run_m = [], []
    for s0 in idx[::20]:
        s1 = s0 + horizon
        if s1 > k1 or not k[s1]:
            continue
        i0, i1 = s0 - k0, s1 - k0
        ref = chi[s1] - chi[s0]
        run_p.append(math.degrees(ch_run[i1] - ch_run[i0] - ref))
        run_m.append(math.degrees(chi_model[i1] - chi_model[i0] - ref))
    return {"roll": roll_err, "lag": lag_err, "course_port": np.array(port_c), "course_model": np.array(model_c),
            "course_warm": np.array(port_w),
            "run_port": np.array(run_p), "run_model": np.array(run_m)}


def _lag_from(t: np.ndarray, dem_deg: np.ndarray, phi0_deg: float, tau_s: float, rate_deg_s: float,
              dt: float) -> np.ndarray:
    """The model's first-order bank lag [deg] at the times ``t`` from ``phi0_deg``, demand held."""
    tt = np.arange(t[0], t[-1] + 1e-9, dt)
    dd = dem_deg[np.clip(np.searchsorted(t, tt, side="right") - 1, 0, len(t) - 1)]
    phi = phi0_deg
    out = np.empty(len(tt))
    for i in range(len(tt)):
        out[i] = phi
        phi += max(-rate_deg_s, min(rate_deg_s, (dd[i] - phi) / max(tau_s, dt))) * dt
    return np.interp(t, tt, out)


# ------------------------------------------------------------------ 4. closed loop
def plan_cases(keep: Path) -> list[dict[str, Any]]:
    """Plan every kept case with this checkout; SITL's window and margins (as ``replay`` scores
    them, and over the window's samples alone)."""
    out = []
    for w, tag, pm, plan in kept_cases(keep):
        items = read_wpl(keep / f"{tag}.waypoints")
        s_track = read_tlog(keep / f"{tag}.sitl.tlog")
        s_win = window(s_track, plan)
        cfg = replace(mission_config(pm.mission, guidance=pm.guidance), wind=Wind(*w),
                      start_heading_deg=pm.mission.start.heading_deg)
        out.append({"tag": tag, "wind": w, "items": items, "plan": plan, "cfg": cfg, "S": s_win,
                    "same": format_wpl(pm.items) == (keep / f"{tag}.waypoints").read_text(),
                    "sitl": replay_margins(s_track, plan),
                    "sitl_samples": {t.name: best_margin(s_win, t, plan) for t in plan.targets}})
    return out


def track_distance(px: np.ndarray, py: np.ndarray, qx: np.ndarray, qy: np.ndarray) -> np.ndarray:
    """Distance [m] of every point (px, py) to the polyline (qx, qy): the cross-track of one track
    against another, whatever the along-track timing."""
    ax, ay, bx, by = qx[:-1], qy[:-1], qx[1:], qy[1:]
    dx, dy = bx - ax, by - ay
    ll = np.maximum(dx * dx + dy * dy, 1e-12)
    out = np.empty(len(px))
    for i in range(len(px)):
        u = np.clip(((px[i] - ax) * dx + (py[i] - ay) * dy) / ll, 0.0, 1.0)
        out[i] = float(np.min(np.hypot(ax + u * dx - px[i], ay + u * dy - py[i])))
    return out


def closed_loop(cases: list[dict[str, Any]], config: dict[str, float] | None = None,
                against: list[dict[str, float]] | None = None, **aircraft: Any) -> dict[str, Any]:
    """Fly every case in the model with ``aircraft`` (and SimConfig ``config``) overrides;
    agreement with SITL's margins, or with ``against`` (per case, another model run's margins),
    both as ``replay`` scores them; ``*_samples``: the same over the window's samples alone."""
    small, gaps, hd, pos, diverged, margins, other = [], [], [], [], 0, [], []
    small_samples: list[float] = []  # the same over both windows' samples alone (no edge poses)
    gaps_samples: list[float] = []
    same_path: list[float] = []
    xt: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, c in enumerate(cases):
            cfg = replace(c["cfg"], aircraft=replace(c["cfg"].aircraft, **aircraft), **(config or {}))
            p = Path(tmp) / f"{c['tag']}.tlog"
            p.write_bytes(tlog_bytes(simulate(c["items"], cfg, source=c["tag"])))
            m_track = read_tlog(p)
            m_win = window(m_track, c["plan"])
            mm = replay_margins(m_track, c["plan"])
            margins.append(mm)
            if against is None:
                ms = {t.name: best_margin(m_win, t, c["plan"]) for t in c["plan"].targets}
                gaps_samples += [ms[k] - c["sitl_samples"][k] for k in ms]
                small_samples.append(min(ms.values()) - min(c["sitl_samples"].values()))
            ref = c["sitl"] if against is None else against[i]
            gaps += [mm[k] - ref[k] for k in mm]
            case_gaps = [mm[k] - ref[k] for k in mm]
            small.append(min(mm.values()) - min(ref.values()))
            s_win = c["S"]
            at = s_win["s"]
            if abs(m_win["s"][-1] - at[-1]) > 0.1 * at[-1]:
                diverged += 1
                other.append(f"{c['tag']} ({m_win['s'][-1]:.0f} m flown in the window, SITL {at[-1]:.0f} m)")
            else:
                same_path += case_gaps
            psi = np.interp(at, m_win["s"], np.unwrap(m_win["psi"]))
            dpsi = np.degrees(np.remainder(s_win["psi"] - psi + np.pi, 2 * np.pi) - np.pi)
            hd.append(_rms(dpsi))
            pos.append(_rms(np.hypot(s_win["x"] - np.interp(at, m_win["s"], m_win["x"]),
                                     s_win["y"] - np.interp(at, m_win["s"], m_win["y"]))))
            xt.append(_rms(track_distance(s_win["x"], s_win["y"], m_win["x"], m_win["y"])))
    sm = np.array(small)
    return {"within_1m": int(np.sum(np.abs(sm) <= 1.0)), "within_2_6m": int(np.sum(np.abs(sm) <= 2.6)),
            "flights": len(sm), "small_max": float(np.max(np.abs(sm))), "gap_rms": _rms(np.array(gaps)),
            "heading_rms": float(np.median(hd)), "position_rms": float(np.median(pos)), "diverged": diverged,
            "gap_max": float(np.max(np.abs(gaps))), "margins": margins, "other": other,
            "gap_rms_same_path": _rms(np.array(same_path)), "xtrack_rms": float(np.median(xt)),
            "small": [float(x) for x in sm], "small_rms": _rms(sm), "small_samples": small_samples,
            "within_1m_samples": int(np.sum(np.abs(np.array(small_samples)) <= 1.0)),
            "small_max_samples": float(np.max(np.abs(small_samples))) if small_samples else math.nan,
            "small_rms_samples": _rms(np.array(small_samples)),
            "gap_rms_samples": _rms(np.array(gaps_samples))}


#: The port's settings for ``--port-only``: (name, AircraftParams overrides); the first is the default.
PORT_SETTINGS: list[tuple[str, dict[str, Any]]] = [
    ("port: SIM_Plane's aerodynamics on the equivalent airspeed, TECS pitch/throttle at 10 Hz, AP_Airspeed read at "
     "10 Hz and filtered (the defaults)",
     {"dynamics": "sitl_plane"}),
    ("port as before h23: SIM_Plane's aerodynamics on the true airspeed",
     {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(aero_speed_eas=False)}),
    ("port as before this change (port20): TECS pitch/throttle and the airspeed every 50 Hz loop",
     {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(tecs_rate_hz=0.0, airspeed_rate_hz=0.0)}),
    ("port: TECS pitch/throttle at 10 Hz only (airspeed every loop, unfiltered)",
     {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(airspeed_rate_hz=0.0)}),
    ("port: AP_Airspeed at 10 Hz and filtered only (TECS pitch/throttle every loop)",
     {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(tecs_rate_hz=0.0)}),
    ("port defaults without the INS filters",
     {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(ins_filter_hz=0.0)}),
]


#: The point mass's row of ``--port-only`` (the default flight model), beside the port's.
POINT_MASS = ("point mass (the default flight model)", {})


def port_section(cases: list[dict[str, Any]], n_settings: int | None = None) -> list[str]:
    """Part 4 for the point mass's defaults and :data:`PORT_SETTINGS` (the first ``n_settings``):
    the summary row and the per-flight smallest-margin gaps [m] (model minus SITL) of each, as
    ``replay`` scores both logs and, in brackets, over the window's samples alone."""
    lines = ["| setting | smallest margin within 1 m | within 2.6 m | largest gap m | RMS of the smallest-margin "
             "gaps m | per-target gap RMS m | samples alone: within 1 m / largest gap m / RMS m | "
             "heading RMS deg (median) | position RMS m (median) | cross-track to SITL's track RMS m (median) | "
             "flights that flew another path | CPU s |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    gaps: list[list[float]] = []
    alone: list[list[float]] = []
    settings = [POINT_MASS, *PORT_SETTINGS[:n_settings]]
    for name, kw in settings:
        t1 = time.process_time()
        r = closed_loop(cases, **kw)
        lines.append(f"| {name} | {r['within_1m']}/{r['flights']} | {r['within_2_6m']}/{r['flights']} | "
                     f"{r['small_max']:.2f} | {r['small_rms']:.2f} | {r['gap_rms']:.2f} | "
                     f"{r['within_1m_samples']}/{r['flights']} / {r['small_max_samples']:.2f} / "
                     f"{r['small_rms_samples']:.2f} | {r['heading_rms']:.2f} | {r['position_rms']:.2f} | "
                     f"{r['xtrack_rms']:.2f} | {r['diverged']} | {time.process_time() - t1:.0f} |")
        print(lines[-1], flush=True)
        gaps.append(r["small"])
        alone.append(r["small_samples"])
    lines += ["", "Smallest-margin gap per flight (model minus SITL, m, both as `replay` scores them), settings in "
              "the order above; in brackets over both windows' samples alone:", "",
              "| flight | SITL's smallest margin m | " + " | ".join(str(i + 1) for i in range(len(settings))) + " |",
              "|---|---|" + "---|" * len(settings)]
    for i, c in enumerate(cases):
        cells = [f"{g[i]:+.2f} ({d[i]:+.2f})" for g, d in zip(gaps, alone, strict=True)]
        lines.append(f"| {c['tag']} | {min(c['sitl'].values()):.2f} | " + " | ".join(cells) + " |")
    return lines


def bank_speed(keep: Path, cases: list[dict[str, Any]], sitl_logs: list[dict[str, np.ndarray]]) -> list[str]:
    """Mean true airspeed [m/s] (ground velocity minus the set wind) wings level (< 5 deg) and
    beyond 40 deg of bank inside the mission, SITL (``sitl_logs``, one per case) against the
    model's kept log, per mission."""
    rows = ["| mission | SITL level / beyond 40 deg m/s | rise | model level / beyond 40 deg m/s | rise |",
            "|---|---|---|---|---|"]
    for mission in MISSIONS:
        cells = []
        for who in ("sitl", "model"):
            lv, hb = [], []
            for c, sitl in zip(cases, sitl_logs, strict=True):
                if not c["tag"].startswith(mission) or not (keep / f"{c['tag']}.{who}.tlog").exists():
                    continue
                d = sitl if who == "sitl" else load_sitl(keep / f"{c['tag']}.model.tlog")
                wn, we = Wind(*c["wind"]).velocity_ne()
                va = np.hypot(d["vn"] - wn, d["ve"] - we)
                r = np.degrees(np.abs(d["roll"]))
                k = (d["alt"] > AIRBORNE_M) & (d["seq"] >= 2) & (d["seq"] < d["seq"].max())
                lv.append(va[k & (r < 5.0)])
                hb.append(va[k & (r > 40.0)])
            a, b = float(np.mean(np.concatenate(lv))), float(np.mean(np.concatenate(hb)))
            cells.append(f"{a:.2f} / {b:.2f} | {100 * (b / a - 1):+.1f} %")
        rows.append(f"| {mission} | " + " | ".join(cells) + " |")
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("keep", type=Path, help="the folder benchmarks/sitl_flights.py --keep wrote")
    ap.add_argument("--markdown", type=Path)
    ap.add_argument("--port-only", action="store_true",
                    help="part 4 for the point mass's defaults and the SITL physics port's settings only")
    ap.add_argument("--settings", type=int, default=None, metavar="K",
                    help="with --port-only: the first K of the port's settings only (the defaults first)")
    args = ap.parse_args()
    t0 = time.process_time()
    cases = plan_cases(args.keep)
    if not cases:
        print(f"no kept tight flights in {args.keep}", file=sys.stderr)
        return 2
    if args.port_only:
        lines = [f"Logs: {len(cases)} kept tight flights; waypoints as flown in "
                 f"{sum(c['same'] for c in cases)} of {len(cases)}.", "", *port_section(cases, args.settings), "",
                 f"CPU time: {time.process_time() - t0:.0f} s."]
        if args.markdown:
            args.markdown.write_text("\n".join(lines) + "\n")
        return 0
    logs = [load_sitl(args.keep / f"{c['tag']}.sitl.tlog") for c in cases]
    lines = [f"Logs: {len(cases)} kept tight flights; waypoints as flown in "
             f"{sum(c['same'] for c in cases)} of {len(cases)}.", "",
             "## 1. Guidance: the model's L1 law on SITL's states against SITL's nav_roll", "",
             "| flight | RMS deg, nav_roll one message earlier | same message | one message later |",
             "|---|---|---|---|"]
    g_all = {-1: [], 0: [], 1: []}
    for c, d in zip(cases, logs, strict=True):
        g = guidance_replay(c, d)
        for k, v in g.items():
            g_all[k].append(v)
        lines.append(f"| {c['tag']} | {g[-1]:.2f} | {g[0]:.2f} | {g[1]:.2f} |")
    lines += ["", "Median RMS: " + ", ".join(f"{k:+d}: {np.median(v):.2f} deg" for k, v in g_all.items()), ""]
    print("\n".join(lines), flush=True)
    b = bank_fit([bank_series(d) for d in logs])
    s2, f1 = b["second"], b["first"]
    lines += ["## 2. Bank response to SITL's recorded demands", "",
              f"- default first-order lag ({AircraftParams().roll_time_constant_s} s, "
              f"{AircraftParams().roll_rate_limit_deg_s:g} deg/s): roll RMS {b['default_rms']:.2f} deg",
              f"- best first-order lag ({f1['tau_s']} s, {f1['rate_deg_s']:g} deg/s): {b['first_rms']:.2f} deg",
              f"- second order w = {s2['wn']:g} rad/s, zeta = {s2['zeta']:g}, dead time {s2['delay_s']:g} s, "
              f"{s2['rate_deg_s']:g} deg/s: {b['second_rms']:.2f} deg",
              f"(fitted on {b['fit_flights']} flights, RMS on all {len(logs)}, airborne samples)", ""]
    print("\n".join(lines[-8:]), flush=True)
    ol = [port_open_loop(c, d) for c, d in zip(cases, logs, strict=True)]
    cat = {key: np.concatenate([o[key] for o in ol]) for key in ol[0]}
    lines += ["## 2b. The SITL physics port driven by SITL's recorded demands (open loop)", "",
              "`AircraftParams(dynamics=\"sitl_plane\")` (lrta_mav/sim/sitl_plane.py: SIM_Plane's forces and moments, "
              "ArduPlane's roll / pitch / yaw loops with plane.parm's gains and the flights' YAW2SRV_*, "
              f"{AircraftParams().physics_rate_hz:g} Hz rigid body), fed the nav_roll of part 2 and SITL's height, "
              "inside the mission (current item past the start):", "",
              "| quantity | port | model (bank lag, turn law) driven the same way |", "|---|---|---|",
              f"| roll RMS deg, one continuous run per flight | {_rms(cat['roll']):.2f} | {_rms(cat['lag']):.2f} |",
              f"| air course 5 s ahead RMS deg, started cold at SITL's state ({len(cat['course_port'])} starts) | "
              f"{_rms(cat['course_port']):.2f} (mean {np.mean(cat['course_port']):+.2f}) | "
              f"{_rms(cat['course_model']):.2f} (mean {np.mean(cat['course_model']):+.2f}) |",
              f"| the same, the port started warm (10 s on the recorded demands, then set to SITL's attitude, "
              f"velocity and height) | {_rms(cat['course_warm']):.2f} (mean {np.mean(cat['course_warm']):+.2f}) | |",
              f"| course change over 5 s inside the continuous run, RMS deg ({len(cat['run_port'])} windows) | "
              f"{_rms(cat['run_port']):.2f} (mean {np.mean(cat['run_port']):+.2f}) | "
              f"{_rms(cat['run_model']):.2f} (mean {np.mean(cat['run_model']):+.2f}) |", "",
              "Started cold, the port's integrators (the yaw loop's holds the rudder in a turn), servo positions and "
              "body rates are at their level-flight values, not SITL's; the continuous run has them warmed up.", ""]
    print("\n".join(lines[-13:]), flush=True)
    tr = turn_rate([(d, c["wind"]) for d, c in zip(logs, cases, strict=True)])
    lines += ["## 3. Turn rate and sideslip", "",
              f"Air-relative course rate / (g tan(phi) / V): left turns {tr['rate_left']:.3f}, right turns "
              f"{tr['rate_right']:.3f} (model: {AircraftParams().turn_efficiency_coordinated:g} both ways). "
              f"Nose outside the turn per degree of bank: left {tr['slip_left']:.3f}, right "
              f"{tr['slip_right']:.3f} (model {AircraftParams().sideslip_per_roll:g}). "
              f"{int(tr['samples'])} samples.", ""]
    tl = [(d, c["wind"]) for d, c in zip(logs, cases, strict=True)]
    eta = AircraftParams().turn_efficiency_coordinated
    d_model, d_fit = course_drift(tl, eta, eta), course_drift(tl, tr["rate_left"], tr["rate_right"])
    lines += [f"The turn law driven by SITL's own bank and airspeed, integrated 5 s ahead from SITL's air course: "
              f"off by {d_model[0]:+.2f} deg mean, {d_model[1]:.2f} deg RMS with the model's factor, "
              f"{d_fit[0]:+.2f} / {d_fit[1]:.2f} deg with the fitted left/right factors (a first-order lag of "
              "the turn rate behind the bank makes it worse: docs/FLIGHT_MODEL.md).", ""]
    print("\n".join(lines[-6:]), flush=True)
    fitted = {"roll_natural_freq_rad_s": s2["wn"], "roll_damping": s2["zeta"], "roll_delay_s": s2["delay_s"],
              "roll_rate_limit_deg_s": s2["rate_deg_s"]}
    turn = {"turn_rate_scale_left": round(tr["rate_left"], 3), "turn_rate_scale_right": round(tr["rate_right"], 3),
            "sideslip_per_roll": round((tr["slip_left"] + tr["slip_right"]) / 2, 3)}
    settings: list[tuple[str, dict[str, float]]] = [
        ("defaults", {}),
        ("fitted bank law", fitted),
        ("fitted bank law + turn rate + sideslip", {**fitted, **turn}),
        ("fitted turn rate + sideslip, default bank law", turn),
        ("fitted bank law, dead time 0.1 s", {**fitted, "roll_delay_s": 0.1}),
        ("defaults, turn rate x 0.97", {"turn_rate_scale_left": 0.97, "turn_rate_scale_right": 0.97}),
        ("defaults, turn rate x 1.03", {"turn_rate_scale_left": 1.03, "turn_rate_scale_right": 1.03}),
        ("turn speed gain 0.03 (SITL's rise in banks)", {"turn_speed_gain": 0.03}),
        ("turn speed gain 0.03 + fitted turn rate", {"turn_speed_gain": 0.03,
                                                     "turn_rate_scale_left": turn["turn_rate_scale_left"],
                                                     "turn_rate_scale_right": turn["turn_rate_scale_right"]}),
        (PORT, {"dynamics": "sitl_plane"}),
        # the airspeed the port's controllers read (speed scaler, yaw loop) from the ISA EAS-to-TAS
        # ratio at the site (1.034) instead of the 1.073 the SITL autopilot read: a sensitivity check
        ("SITL physics port, controllers reading the ISA airspeed", {"dynamics": "sitl_plane", "tas_ratio": 1.0337}),
    ]
    lines += ["True airspeed in banks (the model's `turn_speed_gain` "
              f"{AircraftParams().turn_speed_gain:g}):", "", *bank_speed(args.keep, cases, logs), ""]
    lines += ["## 4. Closed loop: the model flown on the same waypoints", "",
              "| model setting | smallest margin within 1 m | within 2.6 m | largest gap m | per-target gap RMS m | "
              "the same without the flights on another path | "
              "heading RMS deg (median) | position RMS m (median) | cross-track to SITL's track RMS m (median) | "
              "flights that flew another path |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    base: list[dict[str, float]] = []
    port: list[dict[str, float]] = []
    notes = []
    for name, kw in settings:
        t1 = time.process_time()
        r = closed_loop(cases, **kw)
        if not kw:
            base = r["margins"]  # the defaults' margins, for part 5
        if name == PORT:
            port = r["margins"]
            notes.append(f"{PORT}: {time.process_time() - t1:.0f} CPU s for the {len(cases)} flights; smallest-margin "
                         "gaps m: " + ", ".join(f"{c['tag']} {x:+.1f}" for c, x in zip(cases, r["small"], strict=True)))
        if r["other"]:
            notes.append(f"{name}: another path in " + "; ".join(r["other"]))
        lines.append(f"| {name} | {r['within_1m']}/{r['flights']} | {r['within_2_6m']}/{r['flights']} | "
                     f"{r['small_max']:.1f} | {r['gap_rms']:.2f} | {r['gap_rms_same_path']:.2f} | "
                     f"{r['heading_rms']:.2f} | {r['position_rms']:.1f} | {r['xtrack_rms']:.2f} | "
                     f"{r['diverged']} |")
        print(lines[-1], flush=True)
    lines += ["", *[f"- {n}" for n in notes]]
    lines += ["", "## 5. The model against itself: how much a margin moves for a change that is not physics",
              "", "| change (defaults otherwise) | smallest margin within 1 m | largest smallest-margin change m | "
              "per-target change RMS / max m |", "|---|---|---|---|"]
    for name, cfg, ac_kw, ref in (
            ("integration step 0.01 s instead of 0.02 s", {"dt_s": 0.01}, {}, base),
            ("telemetry (the scored samples) at 50 Hz instead of 10 Hz", {"telemetry_rate_hz": 50.0}, {}, base),
            ("SITL physics port: rigid body at 1200 Hz (SITL's rate) instead of 400 Hz", {},
             {"dynamics": "sitl_plane", "physics_rate_hz": 1200.0}, port)):
        r = closed_loop(cases, config=cfg, against=ref, **ac_kw)
        lines.append(f"| {name} | {r['within_1m']}/{r['flights']} | {r['small_max']:.1f} | "
                     f"{r['gap_rms']:.2f} / {r['gap_max']:.1f} |")
        print(lines[-1], flush=True)
    lines += ["", f"CPU time: {time.process_time() - t0:.0f} s."]
    text = "\n".join(lines) + "\n"
    if args.markdown:
        args.markdown.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
