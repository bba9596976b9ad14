"""Loiter calibration flights: steady circles on the real ArduPlane SITL and in the flight model
(issue 12: the turn-rate and loiter-radius terms of ``lrta_mav.sim.config.AircraftParams``).

Each case flies home, take-off to 100 m, ``NAV_LOITER_TURNS`` of ``--turns`` circles round a point
600 m north of home at radius R (negative: counter-clockwise), then RTL, with the autopilot settings
of a mission file (default ``missions/three_targets.yaml``: its sideslip controller and L1 settings)
in still air. On the steady part of the circles (from the second circle on, within 30 % of R) it
measures, for SITL and the model flying the same items: the mean distance from the centre, the mean
bank, the true airspeed, and the air-relative course rate as a fraction of ``g tan(phi) / V``
(least squares).

    python benchmarks/sitl_loiters.py [--radii 74 -74 100 -100 150 -150] [--turns 3]
        [--mission missions/three_targets.yaml] [--speedup 8] [--markdown FILE] [--out FILE.json]

Needs the SITL (``../shared/sitl/arduplane`` or ``LRTA_MAV_SITL``); about a minute of wall time
per case at speed-up 8.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from sitl_dynamics import load_sitl  # noqa: E402

from lrta_mav.geo import LocalFrame  # noqa: E402
from lrta_mav.guidance import GRAVITY_M_S2  # noqa: E402
from lrta_mav.items import (  # noqa: E402
    MAV_CMD_NAV_LOITER_TURNS,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    MAV_FRAME_GLOBAL,
    MissionItem,
)
from lrta_mav.mission import load_mission  # noqa: E402
from lrta_mav.mission.flightmodel import mission_config  # noqa: E402
from lrta_mav.mission.turnradius import mission_guidance  # noqa: E402
from lrta_mav.sim.run import simulate  # noqa: E402
from lrta_mav.sim.telemetry import tlog_bytes  # noqa: E402
from tests.helpers.sitl_flight import fly_sitl  # noqa: E402

HOME = (-35.363261, 149.165230, 584.0, 0.0)  # CMAC, heading north
CENTRE_NORTH_M = 600.0


def loiter_items(radius_m: float, turns: float) -> list[MissionItem]:
    """Home, take-off, NAV_LOITER_TURNS round a point 600 m north (radius sign = direction), RTL."""
    lat, lon = LocalFrame(HOME[0], HOME[1]).to_geodetic(0.0, CENTRE_NORTH_M)
    return [MissionItem(0, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, lat_deg=HOME[0], lon_deg=HOME[1],
                        alt_m=HOME[2], current=1),
            MissionItem(1, MAV_CMD_NAV_TAKEOFF, param1=15.0, lat_deg=HOME[0], lon_deg=HOME[1], alt_m=100.0),
            MissionItem(2, MAV_CMD_NAV_LOITER_TURNS, param1=turns, param3=radius_m, lat_deg=float(lat),
                        lon_deg=float(lon), alt_m=100.0),
            MissionItem(3, MAV_CMD_NAV_RETURN_TO_LAUNCH)]


def circle_metrics(d: dict[str, np.ndarray], radius_m: float) -> dict[str, float]:
    """Steady-circle figures of one log (:func:`sitl_dynamics.load_sitl` arrays), still air."""
    fr = LocalFrame(HOME[0], HOME[1])
    e, n = fr.to_local(d["lat"], d["lon"])
    dist = np.hypot(n - CENTRE_NORTH_M, e)
    ang = np.unwrap(np.arctan2(e, n - CENTRE_NORTH_M))
    on = (d["seq"] == 2) & (np.abs(dist - abs(radius_m)) < 0.3 * abs(radius_m)) & (d["alt"] > 60.0)
    idx = np.where(on)[0]
    if idx.size < 20:
        return {"samples": float(idx.size)}
    swept = np.abs(ang[idx] - ang[idx[0]])
    k = idx[swept >= 2.0 * math.pi]  # from the second circle on
    va = np.maximum(np.hypot(d["vn"], d["ve"]), 1.0)
    chi = np.unwrap(np.arctan2(d["ve"], d["vn"]))
    rate = np.gradient(chi) / np.maximum(np.gradient(d["t"]), 1e-3)  # repeated stamps: no infinities
    law = GRAVITY_M_S2 * np.tan(d["roll"]) / va
    k = k[np.isfinite(rate[k])]
    return {"samples": float(k.size), "radius_flown_m": float(np.mean(dist[k])),
            "bank_deg": float(np.degrees(np.mean(d["roll"][k]))), "tas_m_s": float(np.mean(va[k])),
            "turn_rate_ratio": float(np.sum(rate[k] * law[k]) / np.sum(law[k] ** 2)) if k.size else math.nan}


def run_case(mission: Path, radius_m: float, turns: float, speedup: float) -> dict[str, Any]:
    m = load_mission(mission)
    g = mission_guidance(m)
    items = loiter_items(radius_m, turns)
    cfg = replace(mission_config(m, guidance=g), start_heading_deg=HOME[3], rtl_laps=0.25)
    with tempfile.TemporaryDirectory() as tmp:
        mlog = Path(tmp) / "model.tlog"
        mlog.write_bytes(tlog_bytes(simulate(items, cfg, source=f"loiter {radius_m:g}")))
        model = circle_metrics(load_sitl(mlog), radius_m)
        params = dict(g.params())
        params.pop("NAVL1_XTRACK_I", None)
        params.update({"SIM_WIND_SPD": 0.0, "SIM_WIND_DIR": 0.0, "SIM_WIND_T": 1.0, "SIM_WIND_TURB": 0.0})
        slog = Path(tmp) / "sitl.tlog"
        prov = fly_sitl(items, params, HOME, slog, end_seq=3, speedup=speedup, tail_s=5.0)
        sitl = circle_metrics(load_sitl(slog), radius_m)
    return {"radius_m": radius_m, "turns": turns, "mission": mission.name, "sitl": sitl, "model": model,
            "model_loiter_radius_scale": cfg.aircraft.loiter_radius_scale,
            "model_turn_efficiency": cfg.turn_efficiency,
            "sitl_params_read_back": prov.get("params_read_back", {}), "sitl_completed": prov.get("completed")}


def markdown(cases: list[dict[str, Any]]) -> str:
    lines = ["| R m (sign = direction) | who | radius flown m (/ R) | mean bank deg | TAS m/s | "
             "course rate / (g tan(phi) / V) | samples |", "|---|---|---|---|---|---|---|"]
    for c in cases:
        for who in ("sitl", "model"):
            r = c[who]
            if "radius_flown_m" not in r:
                lines.append(f"| {c['radius_m']:g} | {who} | - | - | - | - | {int(r['samples'])} |")
                continue
            lines.append(f"| {c['radius_m']:g} | {who} | {r['radius_flown_m']:.1f} "
                         f"({r['radius_flown_m'] / abs(c['radius_m']):.3f}) | {r['bank_deg']:+.1f} | "
                         f"{r['tas_m_s']:.2f} | {r['turn_rate_ratio']:.3f} | {int(r['samples'])} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--radii", type=float, nargs="+", default=[74.0, -74.0, 100.0, -100.0, 150.0, -150.0])
    ap.add_argument("--turns", type=float, default=3.0)
    ap.add_argument("--mission", type=Path, default=ROOT / "missions" / "three_targets.yaml")
    ap.add_argument("--speedup", type=float, default=8.0)
    ap.add_argument("--markdown", type=Path)
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    cases = []
    for r in a.radii:
        c = run_case(a.mission, r, a.turns, a.speedup)
        print(json.dumps(c), flush=True)
        cases.append(c)
    text = markdown(cases)
    print(text)
    if a.markdown:
        a.markdown.write_text(text)
    if a.out:
        a.out.write_text(json.dumps(cases, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
