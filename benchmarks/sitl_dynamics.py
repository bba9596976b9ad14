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
4. *Closed loop*: the model flown on the same waypoints with the defaults, with the fitted parts,
   and with small changes of them, scored against SITL as ``benchmarks/sitl_model_gap.py`` does
   (flights whose smallest margin agrees within 1 m, per-target margin gap RMS, heading and
   position RMS at the same distance flown).

    python benchmarks/sitl_dynamics.py KEEP_DIR [--markdown benchmarks/results/sitl_dynamics.md]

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

from sitl_model_gap import MISSIONS, WINDS, best_margin, window  # noqa: E402

from lrta_mav.formats.wpl import format_wpl, read_wpl  # noqa: E402
from lrta_mav.geo import LocalFrame  # noqa: E402
from lrta_mav.guidance import GRAVITY_M_S2  # noqa: E402
from lrta_mav.items import MAV_CMD_NAV_WAYPOINT, mission_home  # noqa: E402
from lrta_mav.mission import load_mission, plan_mission  # noqa: E402
from lrta_mav.mission.flightmodel import mission_config  # noqa: E402
from lrta_mav.mission.schema import MissionWind  # noqa: E402
from lrta_mav.replay.plan import plan_from_planned  # noqa: E402
from lrta_mav.sim.config import AircraftParams, Wind  # noqa: E402
from lrta_mav.sim.l1 import L1Controller  # noqa: E402
from lrta_mav.sim.run import simulate  # noqa: E402
from lrta_mav.sim.telemetry import tlog_bytes  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

AIRBORNE_M = 60.0  # samples above this height [m] count (take-off and landing left out)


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
            att.append((last, msg.roll, msg.yaw))
        elif kind == "GLOBAL_POSITION_INT":
            gpi.append((msg.time_boot_ms / 1e3, msg.lat / 1e7, msg.lon / 1e7, msg.relative_alt / 1e3,
                        msg.vx / 100.0, msg.vy / 100.0))
        elif last is not None and kind == "NAV_CONTROLLER_OUTPUT":
            nav.append((last, msg.nav_roll))
        elif last is not None:
            cur.append((last, msg.seq))
    a, g, n, c = (np.array(x) for x in (att, gpi, nav, cur))
    t = a[:, 0]
    out = {"t": t, "roll": a[:, 1], "yaw": np.unwrap(a[:, 2]), "nav_roll": np.interp(t, n[:, 0], n[:, 1])}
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


# ------------------------------------------------------------------ 4. closed loop
def plan_cases(keep: Path) -> list[dict[str, Any]]:
    """Plan every kept case with this checkout; SITL's window and margins."""
    out = []
    for mission in MISSIONS:
        for w in WINDS:
            tag = f"{mission}_tight_w{w[0]:g}_{w[1]:g}"
            if not (keep / f"{tag}.sitl.tlog").exists():
                continue
            m0 = load_mission(ROOT / "missions" / f"{mission}.yaml")
            pm = plan_mission(replace(m0, wind=MissionWind(w[0], w[1] % 360.0)), turn_radius="tight")
            items = read_wpl(keep / f"{tag}.waypoints")
            plan = plan_from_planned(pm, mission)
            s_win = window(read_tlog(keep / f"{tag}.sitl.tlog"), plan)
            cfg = replace(mission_config(pm.mission, guidance=pm.guidance), wind=Wind(*w),
                          start_heading_deg=pm.mission.start.heading_deg)
            out.append({"tag": tag, "wind": w, "items": items, "plan": plan, "cfg": cfg, "S": s_win,
                        "same": format_wpl(pm.items) == (keep / f"{tag}.waypoints").read_text(),
                        "sitl": {t.name: best_margin(s_win, t, plan) for t in plan.targets}})
    return out


def closed_loop(cases: list[dict[str, Any]], config: dict[str, float] | None = None,
                against: list[dict[str, float]] | None = None, **aircraft: float) -> dict[str, Any]:
    """Fly every case in the model with ``aircraft`` (and SimConfig ``config``) overrides;
    agreement with SITL's margins, or with ``against`` (per case, another model run's margins)."""
    small, gaps, hd, pos, diverged, margins = [], [], [], [], 0, []
    with tempfile.TemporaryDirectory() as tmp:
        for i, c in enumerate(cases):
            cfg = replace(c["cfg"], aircraft=replace(c["cfg"].aircraft, **aircraft), **(config or {}))
            p = Path(tmp) / f"{c['tag']}.tlog"
            p.write_bytes(tlog_bytes(simulate(c["items"], cfg, source=c["tag"])))
            m_win = window(read_tlog(p), c["plan"])
            mm = {t.name: best_margin(m_win, t, c["plan"]) for t in c["plan"].targets}
            margins.append(mm)
            ref = c["sitl"] if against is None else against[i]
            gaps += [mm[k] - ref[k] for k in mm]
            small.append(min(mm.values()) - min(ref.values()))
            s_win = c["S"]
            at = s_win["s"]
            if abs(m_win["s"][-1] - at[-1]) > 0.1 * at[-1]:
                diverged += 1
            psi = np.interp(at, m_win["s"], np.unwrap(m_win["psi"]))
            dpsi = np.degrees(np.remainder(s_win["psi"] - psi + np.pi, 2 * np.pi) - np.pi)
            hd.append(_rms(dpsi))
            pos.append(_rms(np.hypot(s_win["x"] - np.interp(at, m_win["s"], m_win["x"]),
                                     s_win["y"] - np.interp(at, m_win["s"], m_win["y"]))))
    sm = np.array(small)
    return {"within_1m": int(np.sum(np.abs(sm) <= 1.0)), "within_2_6m": int(np.sum(np.abs(sm) <= 2.6)),
            "flights": len(sm), "small_max": float(np.max(np.abs(sm))), "gap_rms": _rms(np.array(gaps)),
            "heading_rms": float(np.median(hd)), "position_rms": float(np.median(pos)), "diverged": diverged,
            "gap_max": float(np.max(np.abs(gaps))), "margins": margins}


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
    args = ap.parse_args()
    t0 = time.process_time()
    cases = plan_cases(args.keep)
    if not cases:
        print(f"no kept tight flights in {args.keep}", file=sys.stderr)
        return 2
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
    print("\n".join(lines[-9:]), flush=True)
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
    ]
    lines += ["True airspeed in banks (the model's `turn_speed_gain` "
              f"{AircraftParams().turn_speed_gain:g}):", "", *bank_speed(args.keep, cases, logs), ""]
    lines += ["## 4. Closed loop: the model flown on the same waypoints", "",
              "| model setting | smallest margin within 1 m | within 2.6 m | largest gap m | per-target gap RMS m | "
              "heading RMS deg (median) | position RMS m (median) | flights that flew another path |",
              "|---|---|---|---|---|---|---|---|"]
    base: list[dict[str, float]] = []
    for name, kw in settings:
        r = closed_loop(cases, **kw)
        if not kw:
            base = r["margins"]  # the defaults' margins, for part 5
        lines.append(f"| {name} | {r['within_1m']}/{r['flights']} | {r['within_2_6m']}/{r['flights']} | "
                     f"{r['small_max']:.1f} | {r['gap_rms']:.2f} | {r['heading_rms']:.2f} | {r['position_rms']:.1f} | "
                     f"{r['diverged']} |")
        print(lines[-1], flush=True)
    lines += ["", "## 5. The model against itself: how much a margin moves for a change that is not physics",
              "", "| change (defaults otherwise) | smallest margin within 1 m | largest smallest-margin change m | "
              "per-target change RMS / max m |", "|---|---|---|---|"]
    for name, cfg in (("integration step 0.01 s instead of 0.02 s", {"dt_s": 0.01}),
                      ("telemetry (the scored samples) at 50 Hz instead of 10 Hz", {"telemetry_rate_hz": 50.0})):
        r = closed_loop(cases, config=cfg, against=base)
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
