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
from dataclasses import replace
from pathlib import Path
import numpy as np
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks")); sys.path.insert(0, str(ROOT))
from sitl_model_gap import MISSIONS, WINDS, window, best_margin
from lrta_mav.mission import load_mission, plan_mission
from lrta_mav.mission.schema import MissionWind
from lrta_mav.replay.plan import plan_from_planned
from lrta_mav.replay.analysis import replay
from lrta_mav.telemetry.tlog import read_tlog
keep = Path(sys.argv[1])
rows = []
for mission in MISSIONS:
    for wind in WINDS:
        tag = f"{mission}_tight_w{wind[0]:g}_{wind[1]:g}"
        if not (keep / f"{tag}.sitl.tlog").exists():
            continue
        m0 = load_mission(ROOT / "missions" / f"{mission}.yaml")
        pm = plan_mission(replace(m0, wind=MissionWind(wind[0], wind[1] % 360.0)), turn_radius="tight")
        plan = plan_from_planned(pm, mission)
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
print("SITL smallest margin, new - old replay: min %.2f max %.2f, changed in %d" % (d_sitl.min(), d_sitl.max(), int(np.sum(np.abs(d_sitl) > 0.05))))
for name, g in (("old", old_gap), ("new", new_gap)):
    print(name, "point mass - SITL smallest margin: within 1 m %d/%d, largest |gap| %.2f, RMS %.2f" % (int(np.sum(np.abs(g) <= 1.0)), g.size, np.abs(g).max(), math.sqrt(np.mean(g*g))))
