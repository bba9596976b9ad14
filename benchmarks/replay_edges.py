#!/usr/bin/env python3
"""What scoring the planned window's ends at the lines changes in ``replay`` (issue 12 part 4).

    python benchmarks/replay_edges.py KEEP_DIR

KEEP_DIR holds the kept SITL flights of ``benchmarks/sitl_flights.py --keep`` (NAME.sitl.tlog and
NAME.model.tlog, the point mass on the same ``.waypoints``). For each flight: the smallest target
margin [m] over the window's samples alone (``sitl_model_gap.window``, how ``replay`` scored before
``window_edges``) and as ``replay`` scores now (with the poses at the start and end lines), for
SITL and for the point mass; then how many point-mass smallest margins are within 1 m of SITL's.
"""

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))
from sitl_model_gap import MISSIONS, WINDS, best_margin, kept_plan, window  # noqa: E402

from lrta_mav.replay.analysis import replay  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

keep = Path(sys.argv[1])
rows = []
for mission in MISSIONS:
    for wind in WINDS:
        kept = kept_plan(keep, mission, wind)
        if kept is None:
            continue
        tag, _pm, plan = kept
        out = {"tag": tag}
        for who in ("sitl", "model"):
            tr = read_tlog(keep / f"{tag}.{who}.tlog")
            old = min(best_margin(window(tr, plan), t, plan) for t in plan.targets)
            new = min(r.margin_m for r in replay(tr, plan).targets)
            out[who] = (old, new)
        rows.append(out)
        print(tag, {k: tuple(round(v, 2) for v in out[k]) for k in ("sitl", "model")}, flush=True)
old_gap = np.array([r["model"][0] - r["sitl"][0] for r in rows])
new_gap = np.array([r["model"][1] - r["sitl"][1] for r in rows])
d_sitl = np.array([r["sitl"][1] - r["sitl"][0] for r in rows])
print("flights", len(rows))
changed = int(np.sum(np.abs(d_sitl) > 0.05))
print(f"SITL smallest margin, new - old replay: min {d_sitl.min():.2f} max {d_sitl.max():.2f}, changed in {changed}")
for name, g in (("old", old_gap), ("new", new_gap)):
    print(name, f"point mass - SITL smallest margin: within 1 m {int(np.sum(np.abs(g) <= 1.0))}/{g.size}, "
          f"largest |gap| {np.abs(g).max():.2f}, RMS {math.sqrt(np.mean(g * g)):.2f}")
