#!/usr/bin/env python3
"""Planner benchmark on the paper's scenario protocol (issue 2's figures), printed and saved.

    python benchmarks/planner_bench.py [--scenarios 50] [--seed 20000] [--time-limit 60]
                                       [--exact-limit 10] [--out benchmarks/results/planner]

Series (docs/PLANNER.md "The paper's experiment"; scenarios from lrta_mav.bench.scenarios):
  A. 3 targets, dpsi 0.20: LRTA* to proven convergence, NILRTA* (10,000 non-improving trials), exact IDA*.
  B. 8 targets, dpsi 0.25: the same, IDA* and LRTA* with a --exact-limit per scenario.
  C. node visits per second of the compiled LRTA* loop (one core).
  D. cold start: `lrta-mav solve` in a fresh process with empty numba and table caches, then again.
Writes <out>.md and <out>.json. Runs on one core (no pool), so the figures are per core.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics as st
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, solve

PAPER = {
    ("A", "lrta"): "about 8,000,000 visits (10 s)",
    ("A", "nilrta"): "about 150,000 visits (0.3 s)",
    ("B", "lrta"): "5.5 M visits (70 s)",
    ("B", "nilrta"): "200,000 visits (0.5 s)",
}


def series(name: str, n: int, step: float, algorithms: list[str], count: int, seed: int, limit: float,
           exact_limit: float) -> list[dict]:
    rows = []
    scenarios = [paper_scenario(seed + i, n, step) for i in range(count)]
    solve(scenarios[0], "nilrta")  # compile / load caches outside the timings
    for alg in algorithms:
        lim = exact_limit if (alg == "astar" or (name == "B" and alg == "lrta")) else limit
        runs = []
        for scn in scenarios:
            r = solve(scn, alg, limits=Limits(time_s=lim))
            runs.append(r)
        vis = [r.stats.node_visits for r in runs]
        tms = [r.stats.time_s for r in runs]
        row = {
            "series": name, "targets": n, "dpsi": step, "algorithm": alg, "scenarios": count,
            "time_limit_s": lim,
            "converged": sum(r.converged for r in runs),
            "mean_visits": st.mean(vis), "median_visits": st.median(vis), "max_visits": max(vis),
            "mean_visits_to_best": st.mean(r.stats.node_visits_to_best for r in runs),
            "mean_time_s": st.mean(tms), "median_time_s": st.median(tms), "max_time_s": max(tms),
            "mean_length": st.mean(r.length for r in runs),
            "visits_per_s": sum(vis) / max(sum(tms), 1e-9),
            "mean_peak_nodes": st.mean(r.stats.peak_nodes for r in runs),
            "paper": PAPER.get((name, alg), ""),
            "steps": [r.steps for r in runs],
        }
        rows.append(row)
        print(f"{name} N={n} dpsi={step:.2f} {alg:6s}: converged {row['converged']}/{count}, mean visits "
              f"{row['mean_visits']:,.0f} (median {row['median_visits']:,.0f}, max {row['max_visits']:,}), "
              f"to best {row['mean_visits_to_best']:,.0f}, mean {row['mean_time_s'] * 1000:.1f} ms "
              f"(max {row['max_time_s']:.2f} s), {row['visits_per_s'] / 1e6:.2f} M visits/s, mean length "
              f"{row['mean_length']:.4f}   [paper: {row['paper']}]", flush=True)
    return rows


def cold_start() -> dict:
    """Time `lrta-mav solve` with fresh numba and table caches, then again with them warm."""
    exe = str(Path(sys.executable).parent / "lrta-mav")
    scn = {"turn_radius": 1.0, "step": 0.2, "footprint": {"length": 1.2, "width": 0.5},
           "start": {"x": 0.3, "y": -0.5, "heading": 1.2}, "targets": [[0.1, 0.4], [1.2, 0.9], [-0.3, 1.5]]}
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "s.json"
        p.write_text(json.dumps(scn))
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"), XDG_CACHE_HOME=str(Path(tmp) / "xdg"))
        for label in ("first", "second", "third"):
            t0 = time.perf_counter()
            subprocess.run([exe, "solve", str(p), "--json"], env=env, check=True, capture_output=True)
            out[label + "_s"] = time.perf_counter() - t0
    print(f"cold start: first solve {out['first_s']:.2f} s, second {out['second_s']:.2f} s, third "
          f"{out['third_s']:.2f} s (fresh numba + table caches before the first)", flush=True)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", type=int, default=50)
    ap.add_argument("--seed", type=int, default=20000)
    ap.add_argument("--time-limit", type=float, default=60.0, help="per run, LRTA*/NILRTA* in series A")
    ap.add_argument("--exact-limit", type=float, default=10.0, help="per run, IDA* and series-B LRTA*")
    ap.add_argument("--series", default="A,B,D")
    ap.add_argument("--out", default="benchmarks/results/planner")
    a = ap.parse_args(argv)
    rows: list[dict] = []
    want = set(a.series.split(","))
    if "A" in want:
        rows += series("A", 3, 0.2, ["lrta", "nilrta", "astar"], a.scenarios, a.seed, a.time_limit, a.exact_limit)
    if "B" in want:
        rows += series("B", 8, 0.25, ["nilrta", "astar", "lrta"], a.scenarios, a.seed, a.time_limit,
                       a.exact_limit)
    cold = cold_start() if "D" in want else {}
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    result = {"command": "python benchmarks/planner_bench.py " + " ".join(argv or sys.argv[1:]),
              "machine": machine, "rows": rows, "cold_start": cold}
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(result, indent=1))
    lines = [f"# Planner benchmark\n", f"Command: `{result['command']}`  ", f"Machine: {machine}\n",
             "| series | targets | dpsi | algorithm | converged | mean visits | median | max | to best | "
             "mean time ms | max time s | M visits/s | mean length | paper |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['series']} | {r['targets']} | {r['dpsi']:.2f} | {r['algorithm']} | "
                     f"{r['converged']}/{r['scenarios']} | {r['mean_visits']:,.0f} | {r['median_visits']:,.0f} | "
                     f"{r['max_visits']:,} | {r['mean_visits_to_best']:,.0f} | {r['mean_time_s'] * 1000:.1f} | "
                     f"{r['max_time_s']:.2f} | {r['visits_per_s'] / 1e6:.2f} | {r['mean_length']:.4f} | {r['paper']} |")
    if cold:
        lines.append(f"\nCold start (`lrta-mav solve`, fresh caches): first {cold['first_s']:.2f} s, second "
                     f"{cold['second_s']:.2f} s, third {cold['third_s']:.2f} s.")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
