#!/usr/bin/env python3
"""How weak the default heuristic is on 8 targets, and what exact pair / triple bounds would add (issue 13).

    python benchmarks/bound_gap.py [--seeds 30003,30007,30009] [--targets 8] [--step 0.25]
                                   [--f-max 38] [--nodes 120] [--budget 2000000] [--policies 10]
                                   [--free-pair 120]

For each scenario (``lrta_mav.bench.scenarios.paper_scenario(seed, targets, step)``; the default
seeds are tuning seeds, not the held-out 20000-20049 of ``planner_bench.py``):

- at the root: the default heuristic ``h`` (``mhp-reach``), the exact number of moves the hardest
  PAIR of targets needs (``pair_bound``, IDA* per pair), and that of the hardest TRIPLE
  (``subset_bound`` over every triple);
- at random nodes whose ``g + h < --f-max`` (the nodes a proof of ``k* >= f-max`` must expand;
  drawn by random walks of 5 to 29 allowed moves): the mean of ``h`` and the mean gain of the
  exact pair and triple bounds over it, by the number of targets left.

With ``--policies S``: LRTA* on the same scenarios for S CPU seconds under each ``PairBounds``
setting of :data:`POLICIES` (when and where LRTA* raises node values to exact IDA* bounds),
printing the proofs, the lower bound reached and the node visits.

With ``--free-pair S``: LRTA* for S CPU seconds with the default settings, then with the exact
pair bound at every node it reaches (``PairBounds(depth=200, after=0, budget=10**9)``), printing
the node visits of the search itself apart from those of the bounds' IDA*: what the search would
cost if the pair bound were free (as a table lookup would nearly be).

A pair bound is what a tabulated exact two-target cost combined by ``max`` could give at best;
the gains say how much a per-node pair or triple bound would tighten the search. Every bound here
is an exact IDA* result (or a lower bound reached within ``--budget`` visits), so all are
admissible. CPU time is printed per scenario.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from anywhere: tests.helpers

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, PairBounds  # noqa: E402
from lrta_mav.planner import prepare as prepare_search  # noqa: E402
from lrta_mav.planner.heuristics import prepare  # noqa: E402
from lrta_mav.planner.hvalue import h_value  # noqa: E402
from lrta_mav.planner.kernels import load  # noqa: E402
from lrta_mav.planner.kernels.records import NodeState, ida_scratch, trig_memo  # noqa: E402
from lrta_mav.planner.tree import tree_params  # noqa: E402
from tests.helpers.planner import random_node  # noqa: E402

#: ``PairBounds`` settings tried; "default" is ``PairBounds()``: NILRTA*'s default, and LRTA*'s before
#: ``LRTA_PAIR_BOUNDS`` (``cull_first``: same bounds, fewer visits) became LRTA*'s
#: (benchmarks/results/lrta_series_a.md).
POLICIES = {
    "default": PairBounds(),
    "pairs from the first visit": PairBounds(after=0),
    "exact with 4 left": PairBounds(exact_left=4),
    "pairs to depth 6, 1 M budget": PairBounds(depth=6, budget=1_000_000),
    "exact with 4 left, 1 M budget": PairBounds(exact_left=4, exact_budget=1_000_000),
    "exact within 20 of best": PairBounds(exact_within=20),
    "exact with 5 left, within 20, 1 M": PairBounds(exact_left=5, exact_within=20, exact_budget=1_000_000),
    "pairs to depth 10, 3 k budget": PairBounds(depth=10, budget=3_000, after=0),
    "pairs to depth 14, 2 k budget": PairBounds(depth=14, budget=2_000, after=0),
    "exact budget 1 M": PairBounds(exact_budget=1_000_000),
    "exact within 30 of best, 1 M": PairBounds(exact_within=30, exact_budget=1_000_000),
    "from 100 k visits, exact within 30, 1 M": PairBounds(after=100_000, exact_within=30, exact_budget=1_000_000),
}


#: The exact pair bound at every node LRTA* reaches, whatever it costs.
FREE_PAIR = PairBounds(depth=200, after=0, budget=10**9)


def bounds(k, node: NodeState, g, hd, budget: int) -> tuple[int, int, int]:  # type: ignore[no-untyped-def]
    """``(h, hardest pair, hardest triple)`` at ``node`` [moves]."""
    left = g.all_bits & ~node.sensed
    h = h_value(g, hd, node.x, node.y, math.sin(node.psi), math.cos(node.psi), left)
    sc = ida_scratch(96)
    memo = trig_memo(g.dpsi)
    pair, _ = k.pair_bound(node, left, 0, 80, budget, sc, g, hd, memo)
    triple = pair
    idx = [i for i in range(g.tx.shape[0]) if (left >> i) & 1]
    for tri in itertools.combinations(idx, 3):
        r, _ = k.subset_bound(node, sum(1 << i for i in tri), triple, 80, budget, sc, g, hd, memo)
        triple = max(triple, r)
    return int(h), int(pair), int(triple)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="30003,30007,30009")
    ap.add_argument("--targets", type=int, default=8)
    ap.add_argument("--step", type=float, default=0.25)
    ap.add_argument("--f-max", type=int, default=38)
    ap.add_argument("--nodes", type=int, default=120)
    ap.add_argument("--budget", type=int, default=2_000_000)
    ap.add_argument("--policies", type=float, default=0.0, metavar="S")
    ap.add_argument("--free-pair", type=float, default=0.0, metavar="S")
    a = ap.parse_args()
    k = load()
    seeds = [int(s) for s in a.seeds.split(",")]
    if a.free_pair > 0:
        for seed in seeds:
            for name, pb in (("default", PairBounds()), ("pair bound at every node", FREE_PAIR)):
                scn = paper_scenario(seed, a.targets, a.step)
                r = prepare_search(scn, "lrta", pair_bounds=pb).run(Limits(time_s=a.free_pair, clock=time.process_time))
                st = r.stats
                print(f"{seed} {name}: {'proven' if r.converged else 'open'} {r.lower_bound_steps}..{r.steps}, "
                      f"{st.node_visits:,} visits = search {st.node_visits - st.bound_visits:,} "
                      f"+ bounds {st.bound_visits:,}", flush=True)
        return
    if a.policies > 0:
        for name, pb in POLICIES.items():
            out = []
            for seed in seeds:
                scn = paper_scenario(seed, a.targets, a.step)
                r = prepare_search(scn, "lrta", pair_bounds=pb).run(Limits(time_s=a.policies, clock=time.process_time))
                out.append(f"{seed}: {'proven' if r.converged else 'open'} {r.lower_bound_steps}..{r.steps} "
                           f"{r.stats.node_visits / 1e6:.0f} M visits")
            print(f"{name}: " + "; ".join(out), flush=True)
        return
    for seed in seeds:
        c0 = time.process_time()
        scn = paper_scenario(seed, a.targets, a.step)
        g = tree_params(scn)
        hd = prepare(scn)
        root = random_node(scn, np.random.default_rng(0), 0)
        h, p, t = bounds(k, root, g, hd, a.budget)
        print(f"seed {seed}: root h {h}, hardest pair {p}, hardest triple {t}")
        rng = np.random.default_rng(seed)
        by_left: dict[int, list[tuple[int, int, int]]] = {}
        draws = 0
        while sum(map(len, by_left.values())) < a.nodes and draws < 200 * a.nodes:
            draws += 1
            d = int(rng.integers(5, 30))
            n = random_node(scn, rng, d)
            left = g.all_bits & ~n.sensed
            if left == 0 or d + h_value(g, hd, n.x, n.y, math.sin(n.psi), math.cos(n.psi), left) >= a.f_max:
                continue
            by_left.setdefault(bin(left).count("1"), []).append(bounds(k, n, g, hd, a.budget))
        for cnt in sorted(by_left):
            v = np.array(by_left[cnt])
            print(f"  {len(v)} nodes with g + h < {a.f_max}, {cnt} targets left: mean h {v[:, 0].mean():.1f}, "
                  f"exact pair +{np.mean(v[:, 1] - v[:, 0]):.1f}, exact triple +{np.mean(v[:, 2] - v[:, 0]):.1f} "
                  f"(pair above h at {np.mean(v[:, 1] > v[:, 0]):.0%})")
        print(f"  ({time.process_time() - c0:.1f} CPU s)")


if __name__ == "__main__":
    main()
