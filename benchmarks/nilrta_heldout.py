#!/usr/bin/env python3
"""NILRTA* with and without its loop seeds on scenarios nobody tuned them on (issue 13's NILRTA* row).

    python benchmarks/nilrta_heldout.py [--seed 60000] [--count 50] [--targets 8] [--step 0.25]

The loop seeds' prefixes (lrta_mav/planner/seed.py) were chosen from series B's own misses
(``paper_scenario(20000 + i, 8, 0.25)``), so series B is not held out for them. This script takes
``paper_scenario(SEED + i, TARGETS, STEP)`` for another block of seeds; ``k*`` is what the exact
IDA* (``astar``) proves within 10 CPU s (scenarios it does not prove are left out of the excess),
then NILRTA* runs without seeds (``seeds=()``: NILRTA* as before) and with the default seeds, each
after a warm-up, in one process. Prints one JSON line per scenario and a summary; CPU time is
``time.process_time`` (compare the two settings only as the ratio of their sums).
"""

from __future__ import annotations

import argparse
import json
import statistics as st
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, prepare  # noqa: E402

SETTINGS = {"before": {"seeds": ()}, "seeds": {}}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--seed", type=int, default=60000)
    ap.add_argument("--count", type=int, default=50)
    ap.add_argument("--targets", type=int, default=8)
    ap.add_argument("--step", type=float, default=0.25)
    ap.add_argument("--exact-limit", type=float, default=10.0, help="IDA*'s CPU limit per scenario [s]")
    a = ap.parse_args(argv)
    for kw in SETTINGS.values():  # kernels, tables
        prepare(paper_scenario(10**6 + a.seed, a.targets, a.step), "nilrta", **kw).run(
            Limits(time_s=5.0, clock=time.process_time))
    rows = []
    for i in range(a.count):
        scn = paper_scenario(a.seed + i, a.targets, a.step)
        r = prepare(scn, "astar").run(Limits(time_s=a.exact_limit, clock=time.process_time))
        row: dict[str, object] = {"seed": a.seed + i, "kstar": r.steps if r.converged else None}
        for name, kw in SETTINGS.items():
            s = prepare(scn, "nilrta", **kw)
            c0 = time.process_time()
            q = s.run(Limits(time_s=60.0, clock=time.process_time))
            row[name] = q.steps
            row[name + "_cpu_s"] = time.process_time() - c0
            row[name + "_visits"] = q.stats.node_visits
        rows.append(row)
        print(json.dumps(row), flush=True)
    proven = [r for r in rows if r["kstar"]]
    print(f"\n{len(proven)}/{len(rows)} proven by IDA* within {a.exact_limit:g} CPU s")
    print("| setting | over k* | at k* | mean visits | mean CPU ms | CPU / before |")
    print("|---|---|---|---|---|---|")
    base = sum(float(r["before_cpu_s"]) for r in rows)  # type: ignore[arg-type]
    for name in SETTINGS:
        exc = st.mean(int(r[name]) / int(r["kstar"]) - 1.0 for r in proven)  # type: ignore[call-overload]
        at = sum(r[name] == r["kstar"] for r in proven)
        cpu = sum(float(r[name + "_cpu_s"]) for r in rows)  # type: ignore[arg-type]
        vis = st.mean(int(r[name + "_visits"]) for r in rows)  # type: ignore[call-overload]
        print(f"| {name} | {100 * exc:.2f} % | {at}/{len(proven)} | {vis:,.0f} | {1000 * cpu / len(rows):.1f} | "
              f"{cpu / base:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
