#!/usr/bin/env python3
"""What scoring the planned window's ends at the lines changes in ``replay`` (issue 12 part 4).

    python benchmarks/replay_edges.py KEEP_DIR

KEEP_DIR holds the kept SITL flights of ``benchmarks/sitl_flights.py --keep`` (NAME.sitl.tlog and
NAME.model.tlog, the point mass on the same ``.waypoints``). For each flight: the smallest target
margin [m] over the window's samples alone (``sitl_model_gap.window``: replay's window, cut at the
start and end lines, without ``window_edges``' poses on the lines) and as ``replay`` scores it
(``sitl_model_gap.replay_margins``: with those poses), for SITL and for the point mass; then how
many point-mass smallest margins are within 1 m of SITL's.
"""

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))
from sitl_model_gap import best_margin, kept_cases, replay_margins, window  # noqa: E402

from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

keep = Path(sys.argv[1])
rows = []
for _wind, tag, _pm, plan in kept_cases(keep):
    out = {"tag": tag}
    for who in ("sitl", "model"):
        tr = read_tlog(keep / f"{tag}.{who}.tlog")
        old = min(best_margin(window(tr, plan), t, plan) for t in plan.targets)
        new = min(replay_margins(tr, plan).values())
        out[who] = (old, new)
    rows.append(out)
    print(tag, {k: tuple(round(v, 2) for v in out[k]) for k in ("sitl", "model")}, flush=True)
old_gap = np.array([r["model"][0] - r["sitl"][0] for r in rows])
new_gap = np.array([r["model"][1] - r["sitl"][1] for r in rows])
d_sitl = np.array([r["sitl"][1] - r["sitl"][0] for r in rows])
print("flights", len(rows))
changed = int(np.sum(np.abs(d_sitl) > 0.05))
print(f"SITL smallest margin, replay - samples alone: min {d_sitl.min():.2f} max {d_sitl.max():.2f}, "
      f"changed in {changed}")
for name, g in (("samples alone:", old_gap), ("replay:", new_gap)):
    print(name, f"point mass - SITL smallest margin: within 1 m {int(np.sum(np.abs(g) <= 1.0))}/{g.size}, "
          f"largest |gap| {np.abs(g).max():.2f}, RMS {math.sqrt(np.mean(g * g)):.2f}")
