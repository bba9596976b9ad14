#!/usr/bin/env python3
"""How well real ArduPlane SITL reproduces itself: two SITL flights of the same waypoints, scored
alike (issue 12 part 4's noise floor).

    python benchmarks/sitl_repeat.py KEEP_A KEEP_B

KEEP_A and KEEP_B each hold the kept flights of one ``benchmarks/sitl_flights.py --keep`` run
(NAME.sitl.tlog, NAME.waypoints). For every flight kept in both: the ``.waypoints`` must be the
same bytes (else the flight is left out, saying so), and both SITL logs are scored by ``replay``'s
own code against this checkout's plan (``sitl_model_gap.replay_margins``). Prints each flight's
smallest target margin [m] in A and B, then how many of the flights agree within 1 m, the largest
gap and the RMS of the gaps, for the smallest margins and for every target's margin. These are
what a flight model can be expected to match at best, as the SITL physics port's and the point
mass's gaps are measured against one such run (``benchmarks/sitl_dynamics.py``).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))
from sitl_model_gap import kept_cases, replay_margins  # noqa: E402

from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402


def summary(name: str, gaps: np.ndarray) -> str:
    """``name``: within 1 m, largest |gap| and RMS of ``gaps`` [m]."""
    return (f"{name}: within 1 m {int(np.sum(np.abs(gaps) <= 1.0))}/{gaps.size}, largest |gap| "
            f"{np.abs(gaps).max():.2f} m, RMS {math.sqrt(float(np.mean(gaps * gaps))):.2f} m")


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    keep_a, keep_b = (Path(a) for a in argv)
    smallest, every = [], []
    for _wind, tag, _pm, plan in kept_cases(keep_a):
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
    if not smallest:
        print("no flight kept in both folders", file=sys.stderr)
        return 1
    print(f"flights {len(smallest)}")
    print(summary("SITL B - SITL A, smallest margin", np.array(smallest)))
    print(summary("SITL B - SITL A, every target", np.array(every)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
