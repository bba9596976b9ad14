#!/usr/bin/env python3
"""Two heuristics on the same scenarios, same process, interleaved per scenario (issue 13).

    python benchmarks/compare_heuristics.py --targets 3 --step 0.2 --algorithm lrta --limit 60
    python benchmarks/compare_heuristics.py --targets 8 --step 0.25 --algorithm astar --limit 10
    python benchmarks/compare_heuristics.py --targets 8 --step 0.25 --algorithm nilrta \\
        --kstar-from results-of-an-exact-run.txt

Scenarios ``paper_scenario(seed + i, targets, step)`` (default the held-out seeds 20000-20049 of
``planner_bench.py``). Per scenario one line with each heuristic's status, bounds, node visits and
CPU ms; then per heuristic the proven count, mean / median / max visits and mean CPU. Each
scenario is run with every heuristic before the next scenario, so slow phases of a shared machine
hit both alike; compare CPU only within one run. With ``--kstar-from`` (a previous output of this
script with an exact algorithm), the mean excess over the proven optimum is printed as well.
"""

from __future__ import annotations

import argparse
import re
import statistics as st
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, prepare  # noqa: E402

LINE = re.compile(r"(\S+): (\S) (\d+)\.\.(\d+) ([\d,]+) (\d+)ms")


def kstar_from(path: str) -> dict[int, int]:
    """The proven optimum per seed from a previous output (any heuristic that proved it)."""
    out: dict[int, int] = {}
    for line in Path(path).read_text().splitlines():
        if " | " not in line:
            continue
        seed, *parts = line.split(" | ")
        for p in parts:
            m = LINE.match(p)
            if m and m.group(2) == "P":
                out[int(seed)] = int(m.group(4))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=3)
    ap.add_argument("--step", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=20000)
    ap.add_argument("--scenarios", type=int, default=50)
    ap.add_argument("--limit", type=float, default=60.0, help="CPU s per run")
    ap.add_argument("--heuristics", default="mhp-reach,mhp-pair")
    ap.add_argument("--algorithm", default="lrta")
    ap.add_argument("--kstar-from", default=None)
    a = ap.parse_args()
    heurs = a.heuristics.split(",")
    res: dict[str, list[tuple[bool, int, float, int]]] = {h: [] for h in heurs}
    steps: dict[str, dict[int, int]] = {h: {} for h in heurs}
    for i in range(a.scenarios):
        seed = a.seed + i
        line = [str(seed)]
        for hn in heurs:
            search = prepare(paper_scenario(seed, a.targets, a.step), a.algorithm, heuristic=hn)
            c0 = time.process_time()
            r = search.run(Limits(time_s=a.limit, clock=time.process_time))
            cpu = time.process_time() - c0
            res[hn].append((r.converged, r.stats.node_visits, cpu, r.steps))
            steps[hn][seed] = r.steps
            line.append(f"{hn}: {'P' if r.converged else 'o'} {r.lower_bound_steps}..{r.steps} "
                        f"{r.stats.node_visits:,} {cpu * 1000:.0f}ms")
        print(" | ".join(line), flush=True)
    ks = kstar_from(a.kstar_from) if a.kstar_from else {}
    for hn in heurs:
        v = res[hn]
        text = (f"{a.algorithm} {hn}: proven {sum(x[0] for x in v)}/{len(v)}, "
                f"mean visits {st.mean(x[1] for x in v):,.0f}, "
                f"median {st.median(x[1] for x in v):,.0f}, max {max(x[1] for x in v):,}, "
                f"mean CPU {1000 * st.mean(x[2] for x in v):.1f} ms, mean steps {st.mean(x[3] for x in v):.3f}")
        pairs = [(steps[hn][s], k) for s, k in ks.items() if s in steps[hn]]
        if pairs:
            text += (f", {100 * st.mean(s / k - 1 for s, k in pairs):.2f} % over k* "
                     f"({sum(s == k for s, k in pairs)}/{len(pairs)} at k*)")
        print(text, flush=True)


if __name__ == "__main__":
    main()
