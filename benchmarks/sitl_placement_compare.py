"""SITL flights of two placements side by side: the waypoints placed against the point mass and
against the SITL plane port (``plan --check-dynamics``), from ``benchmarks/sitl_flights.py --out``
files of the same missions and winds.

    python benchmarks/sitl_placement_compare.py --point-mass A.json [B.json ...] --port P.json

Prints a markdown table per flight (R, plan CPU s and flight-model flights, the placement model's
own cross-track, and SITL's cross-track max / RMS against 0.1 R, targets seen, smallest margin,
flown / planned length, start heading) and the counts: cross-track max within 0.1 R, every target
seen, flown length within 5 % of planned, start heading within 5 deg.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from lrta_mav.mission.pipeline import TRACK_TOLERANCE_R as XTRACK_R  # cross-track within 0.1 R

#: Issue 12's other bounds: length within this fraction, start heading within this [deg].
LENGTH_FRACTION = 0.05
HEADING_DEG = 5.0


def _key(c: dict[str, Any]) -> tuple[str, float, float]:
    w = c["wind"]
    return c["mission"], float(w["speed_m_s"]), float(w["from_deg"])


def _ok(c: dict[str, Any]) -> dict[str, bool]:
    s = c["sitl"]
    h = s["start_heading_error_deg"]
    return {"xtrack": s["xtrack_max_m"] <= XTRACK_R * c["R_m"], "seen": s["seen"] == s["targets"],
            "length": abs(s["flown_m"] / s["planned_m"] - 1.0) <= LENGTH_FRACTION,
            "heading": h is not None and abs(h) <= HEADING_DEG}


def row(label: str, c: dict[str, Any]) -> str:
    w = c["wind"]
    s = c["sitl"]
    own = c.get("port" if c.get("check_dynamics") == "sitl_plane" else "model", {})
    mark = "" if s["xtrack_max_m"] <= XTRACK_R * c["R_m"] else " **over**"
    return (f"| {c['mission']} | {w['speed_m_s']:g}@{w['from_deg']:g} | {label} | {c['R_m']:.1f} "
            f"({c['R_m'] / c['bank_limited_radius_m']:.2f}) | "
            f"{c.get('plan_cpu_s', '-')} / {c.get('plan_flights', '-')} | "
            f"{own.get('xtrack_max_m', float('nan')):.1f} / {own.get('xtrack_rms_m', float('nan')):.1f} | "
            f"{s['xtrack_max_m']:.1f}{mark} / {s['xtrack_rms_m']:.1f} ({XTRACK_R * c['R_m']:.1f}) | "
            f"{s['seen']}/{s['targets']} | {s['smallest_margin_m']:+.1f} | {s['flown_m']:.0f} / {s['planned_m']:.0f} | "
            f"{s['start_heading_error_deg']} |")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--point-mass", nargs="+", type=Path, required=True, help="runs of the point-mass placement")
    ap.add_argument("--port", nargs="+", type=Path, required=True, help="runs of the port placement")
    args = ap.parse_args()
    sets: list[tuple[str, dict[tuple[str, float, float], dict[str, Any]]]] = []
    for i, p in enumerate(args.point_mass):
        sets.append((f"point mass {'ABCDEF'[i]}", {_key(c): c for c in json.loads(p.read_text()) if "sitl" in c}))
    for i, p in enumerate(args.port):
        sets.append((f"port {'PQRS'[i]}", {_key(c): c for c in json.loads(p.read_text()) if "sitl" in c}))
    keys = sorted({k for _n, s in sets for k in s}, key=lambda k: (["three_targets", "eight_targets",
                                                                     "camera_survey"].index(k[0])
                                                                    if k[0] in ("three_targets", "eight_targets",
                                                                                "camera_survey") else 9, k[1], k[2]))
    print("| mission | wind | placement | R m (x bank radius) | plan CPU s / model flights | placement model's "
          "xtrack max / RMS m | SITL xtrack max / RMS m (0.1 R) | seen | smallest margin m | flown / planned m | "
          "start heading deg |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for k in keys:
        for name, s in sets:
            if k in s:
                print(row(name, s[k]))
    print()
    print("| placement | flights | SITL xtrack max within 0.1 R | every target seen | length within 5 % | "
          "start heading within 5 deg | SITL xtrack RMS mean m | smallest margin min / mean m | R > 1.5 x | "
          "plan CPU s total (max) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, s in sets:
        cs = list(s.values())
        ok = [_ok(c) for c in cs]
        n = len(cs)
        margins = [c["sitl"]["smallest_margin_m"] for c in cs]
        cpu = [c["plan_cpu_s"] for c in cs if c.get("plan_cpu_s") is not None]
        wider = sum(c["R_m"] / c["bank_limited_radius_m"] > 1.505 for c in cs)
        print(f"| {name} | {n} | {sum(o['xtrack'] for o in ok)}/{n} | {sum(o['seen'] for o in ok)}/{n} | "
              f"{sum(o['length'] for o in ok)}/{n} | {sum(o['heading'] for o in ok)}/{n} | "
              f"{sum(c['sitl']['xtrack_rms_m'] for c in cs) / n:.2f} | {min(margins):+.1f} / "
              f"{sum(margins) / n:+.1f} | {wider}/{n} | "
              + (f"{sum(cpu):.0f} ({max(cpu):.0f})" if cpu else "-") + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
