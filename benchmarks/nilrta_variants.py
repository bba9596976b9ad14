#!/usr/bin/env python3
"""NILRTA* settings on series B of ``planner_bench.py`` (issue 13's NILRTA* row), alternating processes.

    python benchmarks/nilrta_variants.py [--variants default,mhp-pair,...] [--rounds 3]
                                         [--kstar benchmarks/results/planner.json]

Series B's protocol (``planner_bench.series``): scenarios ``paper_scenario(20000 + i, 8, 0.25)``,
i < 50, each setting warmed up on ``paper_scenario(10**6 + 20000, 8, 0.25)`` before timing, CPU
time of one process per run (``time.process_time``, also the search's limit: 60 CPU s). Every
setting runs in a fresh process of its own, the settings in turn, ``--rounds`` times, so the
machine's load hits them alike; compare CPU only as ratios within one run. The excess over ``k*``
is over the scenarios whose optimum an exact run of ``--kstar`` (a ``planner_bench.py`` JSON with
series B's IDA* and LRTA* rows) proved, the way ``planner_bench.py`` computes it.

Settings (``VARIANTS``): keyword arguments of :func:`lrta_mav.planner.prepare` for ``nilrta``; the
first of ``--variants`` is the base of the CPU ratios.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics as st
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, PairBounds, prepare  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
SEED, TARGETS, STEP, COUNT = 20000, 8, 0.25, 50
#: Exact bounds from the first visit on, only the "exact remaining depth" kind (nodes within
#: ``exact_within`` moves of the best depth with at most 3 targets left), no pair bounds.
EARLY = PairBounds(depth=-1, after=0)
EARLY20 = PairBounds(depth=-1, after=0, exact_within=20, exact_budget=20_000)
NO_SEEDS: dict[str, Any] = {"seeds": ()}
#: Other loop prefixes (the default seeds, lrta_mav.planner.seed.SEED_PREFIXES, are L/R x 8, 12).
SEEDS_10_14 = ("L" * 10, "L" * 14, "R" * 10, "R" * 14)
SEEDS_12 = ("L" * 12, "R" * 12)
SEEDS_8_12_16 = ("L" * 8, "L" * 12, "L" * 16, "R" * 8, "R" * 12, "R" * 16)
SEEDS_SSS = ("L" * 8, "L" * 12, "R" * 8, "R" * 12, "SSS" + "L" * 12, "SSS" + "R" * 12)
VARIANTS: dict[str, dict[str, Any]] = {
    # today's default: mhp-reach, the coarse seed, then the loop seeds (lrta_mav/planner/seed.py)
    "default": {},
    # the loop seeds only (L/R x 8, 12; 200 non-improving trials each): the default when
    # results/nilrta_variants.md was made (its "default" rows)
    "loops": {"coarse_trials": 0},
    # NILRTA* before the loop seeds (mhp-reach, no seeds), and the settings measured against it then
    "before": {"heuristic": "mhp-reach", **NO_SEEDS},
    "mhp-pair": {"heuristic": "mhp-pair", **NO_SEEDS},
    "ni-15000": {"heuristic": "mhp-reach", "ni_trials": 15_000, **NO_SEEDS},
    "ni-20000": {"heuristic": "mhp-reach", "ni_trials": 20_000, **NO_SEEDS},
    "early-bounds": {"heuristic": "mhp-reach", "pair_bounds": EARLY, **NO_SEEDS},
    "early-bounds-20": {"heuristic": "mhp-reach", "pair_bounds": EARLY20, **NO_SEEDS},
    "mhp-pair+early-bounds": {"heuristic": "mhp-pair", "pair_bounds": EARLY, **NO_SEEDS},
    "mhp-pair+early-bounds-20": {"heuristic": "mhp-pair", "pair_bounds": EARLY20, **NO_SEEDS},
    # mhp-turn without seeds
    "mhp-turn": {"heuristic": "mhp-turn", **NO_SEEDS},
    "mhp-turn+early-bounds": {"heuristic": "mhp-turn", "pair_bounds": EARLY, **NO_SEEDS},
    "mhp-turn+early-bounds-20": {"heuristic": "mhp-turn", "pair_bounds": EARLY20, **NO_SEEDS},
    "mhp-turn+ni-20000": {"heuristic": "mhp-turn", "ni_trials": 20_000, **NO_SEEDS},
    # other seed settings (mhp-reach), and the seeds with mhp-turn
    "seeds-100": {"seed_trials": 100},
    "seeds-300": {"seed_trials": 300},
    "seeds-12": {"seeds": SEEDS_12},
    "seeds-10-14": {"seeds": SEEDS_10_14},
    "seeds-8-12-16": {"seeds": SEEDS_8_12_16},
    "seeds-sss": {"seeds": SEEDS_SSS},
    "mhp-turn+seeds": {"heuristic": "mhp-turn"},
    "mhp-turn+seeds-300": {"heuristic": "mhp-turn", "seed_trials": 300},
    "mhp-turn+seeds-8-12-16": {"heuristic": "mhp-turn", "seeds": SEEDS_8_12_16},
}


def kstar_of(path: Path) -> list[int | None]:
    """Series B's proven optimum per scenario (IDA* or LRTA* converged), as ``planner_bench.py`` takes it."""
    rows = json.loads(path.read_text())["rows"]
    ks: list[int | None] = [None] * COUNT
    for r in rows:
        if r["series"] == "B" and r["algorithm"] in ("astar", "lrta"):
            for i, (steps, status) in enumerate(zip(r["steps"], r["statuses"], strict=True)):
                if status == "converged" and ks[i] is None:
                    ks[i] = steps
    return ks


def run_one(name: str) -> dict[str, Any]:
    """Series B's NILRTA* runs with setting ``name`` in this process."""
    kw = VARIANTS[name]
    warm = prepare(paper_scenario(10**6 + SEED, TARGETS, STEP), "nilrta", **kw)
    warm.run(Limits(time_s=5.0, clock=time.process_time))
    cpus, visits, steps, proven = [], [], [], 0
    for i in range(COUNT):
        search = prepare(paper_scenario(SEED + i, TARGETS, STEP), "nilrta", **kw)
        c0 = time.process_time()
        r = search.run(Limits(time_s=60.0, clock=time.process_time))
        cpus.append(time.process_time() - c0)
        visits.append(r.stats.node_visits)
        steps.append(r.steps)
        proven += r.converged
    return {"cpus": cpus, "visits": visits, "steps": steps, "proven": proven}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--kstar", default=str(REPO / "benchmarks" / "results" / "planner.json"))
    ap.add_argument("--one", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one:
        print(json.dumps(run_one(a.one)))
        return 0
    names = a.variants.split(",")
    for n in names:
        if n not in VARIANTS:
            ap.error(f"unknown variant {n!r}; choose from {', '.join(VARIANTS)}")
    ks = kstar_of(Path(a.kstar))
    load0 = os.getloadavg()[0]
    res: dict[str, list[dict[str, Any]]] = {n: [] for n in names}
    for k in range(a.rounds):
        for n in names:
            out = subprocess.run([sys.executable, __file__, "--one", n], check=True, capture_output=True, text=True)
            res[n].append(json.loads(out.stdout.strip().splitlines()[-1]))
            print(f"round {k + 1} {n}: mean CPU {1000 * st.mean(res[n][-1]['cpus']):.1f} ms", file=sys.stderr,
                  flush=True)
    base = names[0]
    print(f"load average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end; {a.rounds} rounds; "
          f"ratios to {base} within each round")
    print("| setting | proven | mean visits | mean CPU ms (rounds) | CPU / " + base + " | mean length | over k* |")
    print("|---|---|---|---|---|---|---|")
    for n in names:
        runs = res[n]
        first = runs[0]  # the searches are deterministic: visits, lengths and proofs equal in every round
        means = [st.mean(r["cpus"]) for r in runs]
        ratio = st.median(st.mean(r["cpus"]) / st.mean(b["cpus"]) for r, b in zip(runs, res[base], strict=True))
        pairs = [(s, kk) for s, kk in zip(first["steps"], ks, strict=True) if kk]
        exc = st.mean(s / kk - 1.0 for s, kk in pairs)
        at = sum(s == kk for s, kk in pairs)
        print(f"| {n} | {first['proven']}/{COUNT} | {st.mean(first['visits']):,.0f} | "
              f"{' / '.join(f'{1000 * m:.1f}' for m in means)} | {ratio:.2f} | {st.mean(first['steps']):.3f} | "
              f"{100 * exc:.2f} % ({at}/{len(pairs)} at k*) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
