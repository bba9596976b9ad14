#!/usr/bin/env python3
"""NILRTA* before its seeds, with the loop seeds only, and with the coarse and loop seeds (issue 13's NILRTA* row).

    python benchmarks/nilrta_heldout.py [--blocks 20000,60000,70000] [--count 50] [--targets 8] [--step 0.25]

Each block of seeds ``B`` gives the scenarios ``paper_scenario(B + i, TARGETS, STEP)``, i < COUNT:
20000 is series B (whose misses chose the loop seeds' prefixes), 60000 the block the coarse seed
was tuned on besides series B, 70000 the block nobody looked at before the final setting was fixed.
``k*`` is what the exact IDA* (``astar``) proves within ``--exact-limit`` CPU s (scenarios it does
not prove are left out of the excess). Then NILRTA* runs in each setting of ``SETTINGS``, each
warmed up first, all in one process: the i-th scenario of every block in turn, the settings in
alternating order from scenario to scenario, so the machine's load hits them alike. Prints one JSON
line per scenario and a table per block; CPU time is ``time.process_time`` of ``run`` only (the
protocol of benchmarks/planner_bench.py; ``prepare``'s CPU is shown apart). Compare settings only
as the ratio of their CPU sums, within a block.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics as st
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, prepare  # noqa: E402

#: ``prepare`` keywords of each setting; the first is the base of the CPU ratios.
SETTINGS: dict[str, dict[str, Any]] = {
    "before": {"seeds": ()},  # NILRTA* from its initial path (as plan runs it)
    "loops": {"coarse_trials": 0},  # the loop seeds only (the default of 1aca2ab)
    "default": {},  # the coarse seed, then the loop seeds
}


def run_settings(scn: Any, order: list[str], row: dict[str, Any]) -> None:
    """NILRTA* on ``scn`` in each setting of ``order``; steps, CPU [s] and visits into ``row``."""
    for name in order:
        c0 = time.process_time()
        s = prepare(scn, "nilrta", **SETTINGS[name])
        c1 = time.process_time()
        q = s.run(Limits(time_s=60.0, clock=time.process_time))
        row[name] = q.steps
        row[name + "_cpu_s"] = time.process_time() - c1
        row[name + "_prepare_cpu_s"] = c1 - c0
        row[name + "_visits"] = q.stats.node_visits


def table(rows: list[dict[str, Any]], exact_limit: float) -> list[str]:
    """The summary lines of one block's rows."""
    proven = [r for r in rows if r["kstar"]]
    out = [f"{len(proven)}/{len(rows)} proven by IDA* within {exact_limit:g} CPU s",
           "| setting | over k* | at k* | mean visits | mean CPU ms | CPU / before | prepare CPU ms |",
           "|---|---|---|---|---|---|---|"]
    base = sum(float(r["before_cpu_s"]) for r in rows)
    for name in SETTINGS:
        exc = st.mean(int(r[name]) / int(r["kstar"]) - 1.0 for r in proven) if proven else float("nan")
        at = sum(r[name] == r["kstar"] for r in proven)
        cpu = sum(float(r[name + "_cpu_s"]) for r in rows)
        prep = sum(float(r[name + "_prepare_cpu_s"]) for r in rows)
        vis = st.mean(int(r[name + "_visits"]) for r in rows)
        out.append(f"| {name} | {100 * exc:.2f} % | {at}/{len(proven)} | {vis:,.0f} | {1000 * cpu / len(rows):.1f} | "
                   f"{cpu / base:.2f} | {1000 * prep / len(rows):.1f} |")
    for name in SETTINGS:
        miss = [f"{r['seed']} +{int(r[name]) - int(r['kstar'])}" for r in proven if int(r[name]) > int(r["kstar"])]
        out.append(f"above k* ({name}): {', '.join(miss) or 'none'}")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--blocks", default="20000,60000,70000", help="first seeds of the blocks, comma-separated")
    ap.add_argument("--count", type=int, default=50)
    ap.add_argument("--targets", type=int, default=8)
    ap.add_argument("--step", type=float, default=0.25)
    ap.add_argument("--exact-limit", type=float, default=10.0, help="IDA*'s CPU limit per scenario [s]")
    a = ap.parse_args(argv)
    blocks = [int(b) for b in a.blocks.split(",")]
    for kw in SETTINGS.values():  # kernels, tables
        prepare(paper_scenario(10**6 + blocks[0], a.targets, a.step), "nilrta", **kw).run(
            Limits(time_s=5.0, clock=time.process_time))
    load0 = os.getloadavg()[0]
    rows: dict[int, list[dict[str, Any]]] = {b: [] for b in blocks}
    names = list(SETTINGS)
    for i in range(a.count):
        for j, b in enumerate(blocks):
            scn = paper_scenario(b + i, a.targets, a.step)
            r = prepare(scn, "astar").run(Limits(time_s=a.exact_limit, clock=time.process_time))
            row: dict[str, Any] = {"seed": b + i, "kstar": r.steps if r.converged else None}
            run_settings(scn, names if (i + j) % 2 == 0 else names[::-1], row)
            rows[b].append(row)
            print(json.dumps(row), flush=True)
    print(f"\nload average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end")
    for b in blocks:
        print(f"\n## seeds {b}-{b + a.count - 1}, {a.targets} targets, {a.step:g} rad")
        print("\n".join(table(rows[b], a.exact_limit)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
