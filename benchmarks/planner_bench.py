#!/usr/bin/env python3
"""Planner benchmark on the paper's scenario protocol (issue 13's table), printed and saved.

    python benchmarks/planner_bench.py [--scenarios 50] [--seed 20000] [--time-limit 60]
                                       [--exact-limit 10] [--series A,B,C,D] [--out benchmarks/results/planner]

Protocol: one process, one core; scenarios ``lrta_mav.bench.scenarios.paper_scenario(seed + i, ...)``
(seeds 20000-20049 by default: never used for tuning); every limit and every time is **CPU time**
of this process (``time.process_time``, read by the search through ``Limits.clock``), so a busy
machine does not change the figures. Each setting is warmed up (kernels loaded, the step size's
first-sensing table built) before its runs are timed; that one-off preparation is reported apart.

Series:
  A. 3 targets, dpsi 0.20: LRTA* to proven convergence (--time-limit), NILRTA*, exact IDA* (--exact-limit).
  B. 8 targets, dpsi 0.25: NILRTA*, exact IDA* and LRTA* (--exact-limit each).
  C. node visits per CPU second of the compiled kernels (from A and B's runs).
  D. ``lrta-mav solve scenarios/three_targets.yaml --json`` in a fresh process: CPU of the whole
     process (user + system), cold (empty caches) once, then warm (median of 5).
Writes <out>.md and <out>.json. NILRTA*'s excess is over the proven ``k*`` of the same scenario
(from IDA* or LRTA*), over the scenarios where one is proven.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics as st
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, prepare

REPO = Path(__file__).resolve().parent.parent
PAPER = {
    ("A", "lrta"): "about 8,000,000 visits (10 s)",
    ("A", "nilrta"): "about 150,000 visits (0.3 s)",
    ("B", "lrta"): "5.5 M visits (70 s)",
    ("B", "nilrta"): "200,000 visits (0.5 s)",
}


def cpu_limits(seconds: float) -> Limits:
    return Limits(time_s=seconds, clock=time.process_time)


def series(name: str, n: int, step: float, algorithms: list[str], count: int, seed: int, limit: float,
           exact_limit: float) -> tuple[list[dict], dict]:
    scenarios = [paper_scenario(seed + i, n, step) for i in range(count)]
    t0 = time.process_time()
    warm = prepare(paper_scenario(10**6 + seed, n, step), "nilrta")  # loads kernels, builds the table
    warm.run(cpu_limits(5.0))
    prep = {"setting_prepare_cpu_s": time.process_time() - t0, "first_prepare_s": warm.prepare_s}
    rows = []
    results: dict[str, list] = {}
    for alg in algorithms:
        lim = exact_limit if (alg == "astar" or (name == "B" and alg == "lrta")) else limit
        runs, cpus = [], []
        for scn in scenarios:
            search = prepare(scn, alg)
            c0 = time.process_time()
            r = search.run(cpu_limits(lim))
            cpus.append(time.process_time() - c0)
            runs.append(r)
        results[alg] = runs
        vis = [r.stats.node_visits for r in runs]
        rows.append({
            "series": name, "targets": n, "dpsi": step, "algorithm": alg, "scenarios": count,
            "cpu_limit_s": lim, "converged": sum(r.converged for r in runs),
            "mean_visits": st.mean(vis), "median_visits": st.median(vis), "max_visits": max(vis),
            "mean_visits_to_best": st.mean(r.stats.node_visits_to_best for r in runs),
            "mean_cpu_s": st.mean(cpus), "median_cpu_s": st.median(cpus), "max_cpu_s": max(cpus),
            "mean_length": st.mean(r.length for r in runs),
            "visits_per_cpu_s": sum(vis) / max(sum(cpus), 1e-9),
            "mean_peak_nodes": st.mean(r.stats.peak_nodes for r in runs),
            "max_prepare_s": max(r.stats.prepare_s for r in runs),
            "paper": PAPER.get((name, alg), ""),
            "steps": [r.steps for r in runs], "statuses": [r.status for r in runs],
            "lower_bounds": [r.lower_bound_steps for r in runs],
        })
    # the proven optimum of each scenario, where any exact run proved it
    kstar: list[int | None] = []
    for i in range(count):
        proven = [results[a][i].steps for a in results if a != "nilrta" and results[a][i].converged]
        kstar.append(proven[0] if proven else None)
    for row in rows:
        steps = row["steps"]
        pairs = [(s, k) for s, k in zip(steps, kstar, strict=True) if k]
        row["proven_kstar"] = len(pairs)
        row["mean_excess_over_kstar"] = st.mean(s / k - 1.0 for s, k in pairs) if pairs else None
        row["at_kstar"] = sum(s == k for s, k in pairs)
    for row in rows:
        exc = row["mean_excess_over_kstar"]
        exc_text = "-" if exc is None else f"{100 * exc:.2f} % over k* ({row['at_kstar']}/{row['proven_kstar']} at k*)"
        print(f"{name} N={n} dpsi={step:.2f} {row['algorithm']:6s}: proven {row['converged']}/{count}, mean visits "
              f"{row['mean_visits']:,.0f} (median {row['median_visits']:,.0f}, max {row['max_visits']:,}), "
              f"mean CPU {row['mean_cpu_s'] * 1000:.1f} ms (max {row['max_cpu_s']:.2f} s), "
              f"{row['visits_per_cpu_s'] / 1e6:.2f} M visits/CPU s, length {row['mean_length']:.4f}, {exc_text}"
              f"   [paper: {row['paper']}]", flush=True)
    print(f"{name}: warm-up (kernels + table) {prep['setting_prepare_cpu_s']:.2f} CPU s before timing", flush=True)
    return rows, prep


def _child_cpu(cmd: list[str], env: dict[str, str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, env=env, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def cli_start() -> dict:
    """CPU of `lrta-mav solve scenarios/three_targets.yaml --json`: cold (fresh caches), then warm."""
    exe = str(Path(sys.executable).parent / "lrta-mav")
    scn = str(REPO / "scenarios" / "three_targets.yaml")
    out: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, XDG_CACHE_HOME=str(Path(tmp) / "xdg"))
        env.pop("NUMBA_CACHE_DIR", None)
        env.pop("LRTA_MAV_KERNELS", None)
        out["cold_cpu_s"] = _child_cpu([exe, "solve", scn, "--json"], env)
        warm = [_child_cpu([exe, "solve", scn, "--json"], env) for _ in range(5)]
        out["warm_cpu_s"] = warm
        out["warm_median_cpu_s"] = st.median(warm)
        res = json.loads(subprocess.run([exe, "solve", scn, "--json"], env=env, check=True, capture_output=True,
                                        text=True).stdout)
        out["warm_time_s"] = res["time_s"]
        out["warm_prepare_s"] = res["prepare_s"]
        out["kernels"] = res["kernels"]
        t = subprocess.run([sys.executable, "-c", "import numpy"], env=env, capture_output=True)
        assert t.returncode == 0
        out["python_numpy_cpu_s"] = _child_cpu([sys.executable, "-c", "import numpy"], env)
    print(f"cli: cold {out['cold_cpu_s']:.2f} CPU s (kernels built, table built), warm median "
          f"{out['warm_median_cpu_s']:.3f} CPU s (kernels {out['kernels']}; search time_s {out['warm_time_s']:.4f}, "
          f"prepare_s {out['warm_prepare_s']:.4f}); python + numpy alone {out['python_numpy_cpu_s']:.3f} CPU s",
          flush=True)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--scenarios", type=int, default=50)
    ap.add_argument("--seed", type=int, default=20000)
    ap.add_argument("--time-limit", type=float, default=60.0, help="CPU s per run, LRTA*/NILRTA* in series A")
    ap.add_argument("--exact-limit", type=float, default=10.0, help="CPU s per run, IDA* and series-B LRTA*")
    ap.add_argument("--series", default="A,B,D")
    ap.add_argument("--out", default="benchmarks/results/planner")
    a = ap.parse_args(argv)
    rows: list[dict] = []
    prep: dict = {}
    load_start = os.getloadavg()
    want = set(a.series.split(","))
    if "A" in want:
        r, p = series("A", 3, 0.2, ["lrta", "nilrta", "astar"], a.scenarios, a.seed, a.time_limit, a.exact_limit)
        rows += r
        prep["A"] = p
    if "B" in want:
        r, p = series("B", 8, 0.25, ["nilrta", "astar", "lrta"], a.scenarios, a.seed, a.time_limit, a.exact_limit)
        rows += r
        prep["B"] = p
    cli = cli_start() if "D" in want else {}
    load = f"load average {load_start[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end"
    machine = (f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores (shared with other jobs; "
               f"{load}), Python {platform.python_version()}")
    result = {"command": recorded_command(argv if argv is not None else sys.argv[1:]),
              "machine": machine, "rows": rows, "prepare": prep, "cli": cli}
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(result, indent=1))
    lines = ["# Planner benchmark\n", f"Command: `{result['command']}`  ", f"Machine: {machine}  ",
             "All times and limits are CPU time of one process; each setting warmed up before timing.\n",
             "| series | targets | dpsi | algorithm | proven | mean visits | median | max | to best | "
             "mean CPU ms | max CPU s | M visits/CPU s | mean length | over k* | paper |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        exc = r["mean_excess_over_kstar"]
        exc_t = "-" if exc is None else f"{100 * exc:.2f} % ({r['at_kstar']}/{r['proven_kstar']} at k*)"
        lines.append(f"| {r['series']} | {r['targets']} | {r['dpsi']:.2f} | {r['algorithm']} | "
                     f"{r['converged']}/{r['scenarios']} | {r['mean_visits']:,.0f} | {r['median_visits']:,.0f} | "
                     f"{r['max_visits']:,} | {r['mean_visits_to_best']:,.0f} | {r['mean_cpu_s'] * 1000:.1f} | "
                     f"{r['max_cpu_s']:.2f} | {r['visits_per_cpu_s'] / 1e6:.2f} | {r['mean_length']:.4f} | {exc_t} | "
                     f"{r['paper']} |")
    for k, p in prep.items():
        lines.append(f"\nSeries {k}: warm-up before timing {p['setting_prepare_cpu_s']:.2f} CPU s (kernels, table).")
    if cli:
        lines.append(f"\n`lrta-mav solve scenarios/three_targets.yaml --json`: cold {cli['cold_cpu_s']:.2f} CPU s "
                     f"(fresh caches: kernels and table built), warm median {cli['warm_median_cpu_s']:.3f} CPU s "
                     f"(kernels {cli['kernels']}; search {cli['warm_time_s'] * 1000:.1f} ms, preparation "
                     f"{cli['warm_prepare_s'] * 1000:.1f} ms; Python + numpy alone "
                     f"{cli['python_numpy_cpu_s']:.3f} CPU s).")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return 0



def recorded_command(args: list[str]) -> str:
    """The command line as the results record it: an ``--out`` outside the repository is written
    ``<out>``, so that no machine's path lands in ``benchmarks/results``."""
    shown: list[str] = []
    for i, arg in enumerate(args):
        prev = args[i - 1] if i else ""
        value = arg.split("=", 1)[1] if arg.startswith("--out=") else (arg if prev == "--out" else None)
        if value is not None and Path(value).is_absolute():
            try:
                value = str(Path(value).resolve().relative_to(REPO))
            except ValueError:
                value = "<out>"
            arg = "--out=" + value if arg.startswith("--out=") else value
        shown.append(arg)
    return "python benchmarks/planner_bench.py " + " ".join(shown)

if __name__ == "__main__":
    sys.exit(main())
