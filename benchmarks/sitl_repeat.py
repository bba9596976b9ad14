#!/usr/bin/env python3
"""How well real ArduPlane SITL reproduces itself: two SITL flights of the same waypoints, scored
alike (issue 12 part 4's noise floor).

    python benchmarks/sitl_repeat.py KEEP_A KEEP_B [--port [true_airspeed]]

KEEP_A and KEEP_B each hold the kept flights of one ``benchmarks/sitl_flights.py --keep`` run
(NAME.sitl.tlog, NAME.waypoints). For every flight kept in both: the ``.waypoints`` must be the
same bytes (else the flight is left out, saying so), and both SITL logs are scored by ``replay``'s
own code against this checkout's plan (``sitl_model_gap.replay_margins``). Prints each flight's
smallest target margin [m] in A and B, then how many of the flights agree within 1 m, the largest
gap and the RMS of the gaps, for the smallest margins and for every target's margin. These are
what a flight model can be expected to match at best, as the SITL physics port's and the point
mass's gaps are measured against one such run (``benchmarks/sitl_dynamics.py``).

``--port`` also flies the SITL physics port (``dynamics="sitl_plane"``, its defaults) on each
flight's kept waypoints, scores it the same way and prints its gaps against A, against B and
against the mean of A and B (per target: the mean of the two runs' margins), smallest margins and
every target. ``--port true_airspeed`` flies the port with SIM_Plane's aerodynamics on the true
airspeed instead (``SitlPlaneParams(aero_speed_eas=False)``, the port before branch h23).
"""

from __future__ import annotations

import math
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))
from sitl_model_gap import kept_cases, replay_margins  # noqa: E402

from lrta_mav.formats.wpl import read_wpl  # noqa: E402
from lrta_mav.mission.flightmodel import mission_config  # noqa: E402
from lrta_mav.sim.config import Wind  # noqa: E402
from lrta_mav.sim.run import simulate  # noqa: E402
from lrta_mav.sim.sitl_plane import SitlPlaneParams  # noqa: E402
from lrta_mav.sim.telemetry import tlog_bytes  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

#: ``--port`` variants: AircraftParams overrides
PORT_VARIANTS = {"default": {"dynamics": "sitl_plane"},
                 "true_airspeed": {"dynamics": "sitl_plane", "sitl_plane": SitlPlaneParams(aero_speed_eas=False)}}


def port_margins(keep: Path, tag: str, wind: tuple[float, float], pm: object, plan: object,
                 overrides: dict[str, object]) -> dict[str, float]:
    """The port's target margins [m] on ``keep``'s waypoints of ``tag``, as ``replay`` scores them."""
    items = read_wpl(keep / f"{tag}.waypoints")
    cfg = replace(mission_config(pm.mission, guidance=pm.guidance), wind=Wind(*wind),  # type: ignore[attr-defined]
                  start_heading_deg=pm.mission.start.heading_deg)  # type: ignore[attr-defined]
    cfg = replace(cfg, aircraft=replace(cfg.aircraft, **overrides))
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / f"{tag}.tlog"
        p.write_bytes(tlog_bytes(simulate(items, cfg, source=tag)))
        return replay_margins(read_tlog(p), plan)


def summary(name: str, gaps: np.ndarray) -> str:
    """``name``: within 1 m, largest |gap| and RMS of ``gaps`` [m]."""
    return (f"{name}: within 1 m {int(np.sum(np.abs(gaps) <= 1.0))}/{gaps.size}, largest |gap| "
            f"{np.abs(gaps).max():.2f} m, RMS {math.sqrt(float(np.mean(gaps * gaps))):.2f} m")


def main(argv: list[str]) -> int:
    variant = None
    if "--port" in argv:
        i = argv.index("--port")
        rest = argv[i + 1:i + 2]
        variant = rest[0] if rest and rest[0] in PORT_VARIANTS else "default"
        argv = argv[:i] + argv[i + 1 + (1 if rest and rest[0] in PORT_VARIANTS else 0):]
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    keep_a, keep_b = (Path(a) for a in argv)
    smallest, every = [], []
    port: dict[str, list[float]] = {k: [] for k in ("sa", "sb", "sm", "ea", "eb", "em")}
    for wind, tag, pm, plan in kept_cases(keep_a):
        wa, wb = keep_a / f"{tag}.waypoints", keep_b / f"{tag}.waypoints"
        if not (keep_b / f"{tag}.sitl.tlog").exists():
            print(f"{tag}: not in {keep_b}, left out")
            continue
        if wa.read_bytes() != wb.read_bytes():
            print(f"{tag}: the two runs flew different waypoints, left out")
            continue
        ma = replay_margins(read_tlog(keep_a / f"{tag}.sitl.tlog"), plan)
        mb = replay_margins(read_tlog(keep_b / f"{tag}.sitl.tlog"), plan)
        smallest.append(min(mb.values()) - min(ma.values()))
        every.extend(mb[k] - ma[k] for k in ma if k in mb)
        print(f"{tag}: smallest margin A {min(ma.values()):+.2f} m, B {min(mb.values()):+.2f} m; "
              f"per target B - A {', '.join(f'{k} {mb[k] - ma[k]:+.2f}' for k in ma if k in mb)}",
              flush=True)
        if variant is not None:
            mp = port_margins(keep_a, tag, wind, pm, plan, PORT_VARIANTS[variant])
            mm = {k: 0.5 * (ma[k] + mb[k]) for k in ma if k in mb}
            for key, ref in (("a", ma), ("b", mb), ("m", mm)):
                port["s" + key].append(min(mp.values()) - min(ref.values()))
                port["e" + key].extend(mp[k] - ref[k] for k in ref if k in mp)
            print(f"  port ({variant}): smallest {min(mp.values()):+.2f} m, minus A {port['sa'][-1]:+.2f}, "
                  f"minus B {port['sb'][-1]:+.2f}, minus the mean {port['sm'][-1]:+.2f}", flush=True)
    if not smallest:
        print("no flight kept in both folders", file=sys.stderr)
        return 1
    print(f"flights {len(smallest)}")
    print(summary("SITL B - SITL A, smallest margin", np.array(smallest)))
    print(summary("SITL B - SITL A, every target", np.array(every)))
    if variant is not None:
        for key, name in (("a", "SITL A"), ("b", "SITL B"), ("m", "the mean of A and B")):
            print(summary(f"port ({variant}) - {name}, smallest margin", np.array(port["s" + key])))
            print(summary(f"port ({variant}) - {name}, every target", np.array(port["e" + key])))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
