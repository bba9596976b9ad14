"""Fly every recorded ArduPlane SITL mission in the flight model and compare arc by arc.

Usage (from the repository root; the recordings sit beside the checkout)::

    python benchmarks/calibrate_flight_model.py ../shared/sitl_recordings [--markdown docs/FLIGHT_MODEL.md]
        [--dynamics sitl_plane]

For each recording (``flights/arc_*`` and ``calibration/{circ,turns,wind5}_*``) the mission is
read from its ``.waypoints``, the parameters ArduPlane reported (ROLL_LIMIT_DEG, WP_RADIUS,
NAVL1_*, wind) from its ``.json``, and ArduPlane's measured per-arc metrics from
``arc_results.json`` / ``calibration/calib_results.json``. The model's track is measured with
the same code (``lrta_mav.telemetry.arcs``). Prints one row per arc and a summary; with
``--markdown FILE`` it also replaces the table between the ``calibration-table`` markers in FILE.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from lrta_mav.formats.wpl import read_wpl
from lrta_mav.fsutil import write_atomic
from lrta_mav.sim.calibration import RECORDED_TAS_M_S, ArcComparison, compare_flight
from lrta_mav.sim.config import AircraftParams, SimConfig

START = "<!-- calibration-table:start -->"
END = "<!-- calibration-table:end -->"


def run(root: Path, dynamics: str = "point_mass") -> list[ArcComparison]:
    out: list[ArcComparison] = []
    base = SimConfig(aircraft=AircraftParams(dynamics=dynamics))
    for results, sub in (("arc_results.json", "flights"), ("calibration/calib_results.json", "calibration")):
        for ref in json.loads((root / results).read_text()):
            name = ref["flight"]
            items = read_wpl(root / sub / f"{name}.waypoints")
            meta = json.loads((root / sub / f"{name}.json").read_text())
            out += compare_flight(items, meta, ref["arcs"], name, base)
    return out


def table(rows: list[ArcComparison]) -> list[str]:
    lines = ["| flight | kind | arc deg | R m | spacing | NAVL1_PERIOD | WP_RADIUS | wind m/s | "
             "ArduPlane mean radius m | model mean radius m | error | ArduPlane turn deg | model turn deg | "
             "ArduPlane cut | model cut | ok |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in rows:
        r = c.reference
        err = "" if math.isnan(c.radius_error) else f"{100 * c.radius_error:+.1f} %"
        ref_r = f"{c.ref_mean_radius_m:.1f}" + ("*" if c.ref_cut else "")
        mod_r = f"{c.model.mean_radius_m:.1f}" + ("*" if c.model.cut else "")
        lines.append(
            f"| {c.flight} | {c.kind} | {c.model.spec.arc_deg:.0f} | {c.model.spec.radius_m:.1f} | "
            f"{c.model.spec.spacing_deg:.0f} | {c.params['NAVL1_PERIOD']:.0f} | {c.params['WP_RADIUS']:.0f} | "
            f"{c.params.get('SIM_WIND_SPD', 0.0):.0f} | {ref_r} | {mod_r} | {err} | {r['turn_deg']:.0f} | "
            f"{c.model.turn_deg:.0f} | {'yes' if c.ref_cut else 'no'} | {'yes' if c.model.cut else 'no'} | "
            f"{'yes' if c.ok else 'NO'} |")
    return lines


def summary(rows: list[ArcComparison], seconds: float) -> list[str]:
    flown = [c for c in rows if not c.ref_cut]
    cut = [c for c in rows if c.ref_cut]
    errs = [abs(c.radius_error) for c in flown]
    within = sum(1 for c in flown if not c.model.cut and abs(c.radius_error) <= 0.10)
    return [
        f"- arcs compared: {len(rows)} in {len({c.flight for c in rows})} recordings "
        f"(model TAS {RECORDED_TAS_M_S} m/s, {seconds:.1f} s to fly them all)",
        f"- arcs ArduPlane flew: {len(flown)}; model mean radius within 10 %: {within}/{len(flown)}; "
        f"|error| mean {100 * sum(errs) / len(errs):.1f} %, max {100 * max(errs):.1f} %",
        f"- arcs ArduPlane cut: {len(cut)}; cut by the model too: {sum(1 for c in cut if c.model.cut)}/{len(cut)}",
        f"- model arcs cut that ArduPlane flew: {sum(1 for c in flown if c.model.cut)}",
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recordings", type=Path, help="the sitl_recordings folder")
    ap.add_argument("--markdown", type=Path, help="file whose calibration table to replace")
    ap.add_argument("--dynamics", choices=("point_mass", "sitl_plane"), default="point_mass",
                    help="the flight model's vehicle (AircraftParams.dynamics; the table in docs/FLIGHT_MODEL.md "
                         "is the default's)")
    a = ap.parse_args(argv)
    t = time.perf_counter()
    rows = run(a.recordings, a.dynamics)
    secs = time.perf_counter() - t
    lines = table(rows)
    summ = summary(rows, secs)
    print("\n".join(lines))
    print()
    print("\n".join(summ))
    if a.markdown:
        text = a.markdown.read_text()
        if START not in text or END not in text:
            print(f"{a.markdown}: markers {START} / {END} not found", file=sys.stderr)
            return 2
        head, rest = text.split(START, 1)
        _, tail = rest.split(END, 1)
        body = "\n".join(["", *summ, "", *lines, ""])
        write_atomic(a.markdown, head + START + "\n" + body + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
