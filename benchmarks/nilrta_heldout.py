#!/usr/bin/env python3
"""NILRTA* before its seeds, with the loop seeds only, and with the coarse and loop seeds (issue 13's NILRTA* row).

    python benchmarks/nilrta_heldout.py [--blocks 20000,60000,70000] [--count 50] [--targets 8] [--step 0.25]
        [--settings before,loops,default] [--kstar-cache TMPDIR/nilrta_heldout_kstar] [--kstar-only]

Each block of seeds ``B`` gives the scenarios ``paper_scenario(B + i, TARGETS, STEP)``, i < COUNT:
20000 is series B (whose misses chose the loop seeds' prefixes), 60000 the block the coarse seed
was tuned on besides series B, 70000 the block nobody looked at before the final setting was fixed,
90000 the block the target-order seeds were run on once, with their setting fixed.
``k*`` is what the exact IDA* (``astar``) proves within ``--exact-limit`` CPU s (scenarios it does
not prove are left out of the excess). It is cached per block in ``--kstar-cache`` (one JSON file a
block, seed -> k* or null), so IDA* runs once per scenario (``--kstar-only`` fills the caches and
stops; two such processes on disjoint blocks can run side by side). Then NILRTA* runs in each
setting of ``--settings`` (names of ``SETTINGS``; the first is the base of the CPU ratios), each
warmed up first, all in one process: the i-th scenario of every block in turn, the settings in
alternating order from scenario to scenario, so the machine's load hits them alike. Prints one JSON
line per scenario and a table per block; CPU time is ``time.process_time`` of ``run`` only (the
protocol of benchmarks/planner_bench.py; ``prepare``'s CPU is shown apart). Compare settings only
as the ratio of their CPU sums, within a block.

The target-order settings (``follow*``, ``staged*``: issue 13's target-order seeds, results file's
last section) are built here in Python before ``run`` and passed to it as the initial path and
seed prefixes, before the coarse and loop seeds; their CPU is that Python work (column "of it
order seeds", of which "ranking" scores the visiting orders) plus ``run``'s; the visits shown are
``run``'s only. ``follow0`` is their control: the default through the same path (same steps and
visits as ``default``).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math
import os
import statistics as st
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from lrta_mav.bench.scenarios import paper_scenario  # noqa: E402
from lrta_mav.planner import Limits, prepare  # noqa: E402
from lrta_mav.planner.clock import SearchClock  # noqa: E402
from lrta_mav.planner.hvalue import first_leg_still  # noqa: E402
from lrta_mav.planner.initial import initial_path  # noqa: E402
from lrta_mav.planner.kernels.records import NodeState  # noqa: E402
from lrta_mav.planner.seed import COARSE_NI_TRIALS, COARSE_PREFIX_MOVES, _short_nilrta, seed_prefixes  # noqa: E402
from lrta_mav.planner.tree import child_pose, decode_moves, next_since, sense, turn_allowed  # noqa: E402

#: ``prepare`` keywords of each setting; the first is the base of the CPU ratios. Two keys are the
#: target-order seeds' (:func:`order_seed_moves`, computed here in Python and timed with ``run``):
#: ``order_follow`` (orders greedily followed) and ``order_staged`` (orders, subset sizes).
SETTINGS: dict[str, dict[str, Any]] = {
    "before": {"seeds": ()},  # NILRTA* from its initial path (as plan runs it)
    "loops": {"coarse_trials": 0},  # the loop seeds only (the default of 1aca2ab)
    "default": {},  # the coarse seed, then the loop seeds
    "follow0": {"order_follow": 0},  # control: the default through this path (same steps and visits)
    "follow8": {"order_follow": 8},  # + the best greedy follow path of 8 orders and its prefixes
    "follow40": {"order_follow": 40},  # the same, 40 orders
    "staged": {"order_staged": (2, (2, 3, 4, 5))},  # + subset NILRTA* paths of 2 orders as prefixes
    "staged4": {"order_staged": (4, (2, 3, 4, 5))},  # the same, 4 orders
    "staged6": {"order_staged": (2, (2, 3, 4, 5, 6))},  # 2 orders, subsets of up to 6 targets
    # staged6 in the scenario's own tree: the targets outside the subset marked sensed at the root
    "staged6tree": {"order_staged_tree": (2, (2, 3, 4, 5, 6))},
}
#: The settings run unless ``--settings`` says otherwise (those of the results file's first section).
BASE_SETTINGS = ("before", "loops", "default")
#: Non-improving trials of a staged seed's NILRTA* on its subset of targets.
STAGED_NI_TRIALS = 200


_PERMUTATIONS: dict[int, np.ndarray] = {}


#: CPU [s] of :func:`ranked_orders` since the last :func:`run_settings` (timed apart in the rows: in Python it
#: scores all ``n!`` orders with numpy, about 7 ms at 8 targets, far more than a compiled search for two would).
RANKING_CPU_S = [0.0]


def ranked_orders(scn: Any, tree: Any, count: int) -> list[tuple[int, ...]]:
    """The ``count`` visiting orders of the targets with the shortest open straight-line path from the
    start (all ``n!`` orders scored, ties by order; the table of orders is built once per ``n``)."""
    c0 = time.process_time()
    n = len(scn.targets)
    if n not in _PERMUTATIONS:
        _PERMUTATIONS[n] = np.array(list(itertools.permutations(range(n))), dtype=np.int64).reshape(-1, n)
    p = _PERMUTATIONS[n]
    d0 = np.hypot(tree.tx - scn.start.x, tree.ty - scn.start.y)
    dd = np.hypot(tree.tx[:, None] - tree.tx[None, :], tree.ty[:, None] - tree.ty[None, :])
    cost = d0[p[:, 0]] + dd[p[:, :-1], p[:, 1:]].sum(axis=1)
    out = [tuple(int(i) for i in p[j]) for j in np.argsort(cost, kind="stable")[:count]]
    RANKING_CPU_S[0] += time.process_time() - c0
    return out


def follow_order(scn: Any, tree: Any, heur: Any, order: tuple[int, ...], bound: int) -> str | None:
    """The greedy order-follow branch: at each depth the child that minimises the admissible single-target
    bound ``F`` (the search heuristic's first leg) to the first unsensed target of ``order`` (-1 when
    the child senses it), ties by ``F`` to the next one, then S, L, R; ``None`` past ``bound`` moves."""
    x, y, psi = scn.start.x, scn.start.y, scn.start.heading
    sl = sr = tree.lookback
    known = sense(tree, x, y, math.sin(psi), math.cos(psi))
    moves: list[int] = []
    while known != tree.all_bits:
        if len(moves) >= bound:
            return None
        rest = [i for i in order if not (known >> i) & 1]
        best: Any = None
        for m in (1, 0, 2):
            if not turn_allowed(m, sl, sr, tree.lookback):
                continue
            cx, cy, cp = child_pose(x, y, psi, m, tree)
            sn, cs = math.sin(cp), math.cos(cp)
            k2 = known | sense(tree, cx, cy, sn, cs)
            left = [i for i in rest if not (k2 >> i) & 1]
            key = [first_leg_still(tree, heur, tree.tx[i] - cx, tree.ty[i] - cy, sn, cs) for i in left[:2]]
            if not left or left[0] != rest[0]:
                key = [-1] + key[:1]
            if best is None or key < best[0]:
                best = (key, m, cx, cy, cp, k2)
        _, m, x, y, psi, known = best
        sl, sr = next_since(m, sl, sr, tree.lookback)
        moves.append(m)
    return decode_moves(moves)


def order_seed_moves(scn: Any, kw: dict[str, Any], base: Any) -> tuple[str, tuple[str, ...]]:
    """The target-order seeds of setting ``kw``: the initial path (the shorter of NILRTA*'s own and the best
    greedy follow path) and the prefixes to seed before the loop prefixes. ``base``: a prepared NILRTA* of
    ``scn`` (its tree, heuristic and kernels)."""
    init = initial_path(scn, kernels=base.kernels)
    best = init
    prefixes: list[str] = []
    if "order_follow" in kw:
        for o in ranked_orders(scn, base.tree, int(kw["order_follow"])):
            f = follow_order(scn, base.tree, base.heur, o, len(best) - 1)
            if f is not None and len(f) < len(best):
                best = f
        if best != init:
            prefixes = [best[:d] for d in COARSE_PREFIX_MOVES if d < len(best)]
    if "order_staged" in kw:
        n_orders, sizes = kw["order_staged"]
        for o in ranked_orders(scn, base.tree, int(n_orders)):
            for k in sizes:
                sub = dataclasses.replace(scn, targets=tuple(scn.targets[i] for i in o[:k]), max_depth=None)
                r = prepare(sub, "nilrta", seeds=(), ni_trials=STAGED_NI_TRIALS).run(
                    Limits(time_s=60.0, clock=time.process_time))
                if r.moves and r.moves not in prefixes:
                    prefixes.append(r.moves)
    if "order_staged_tree" in kw:
        n_orders, sizes = kw["order_staged_tree"]
        tree = base.tree
        s0 = scn.start
        sensed0 = sense(tree, s0.x, s0.y, math.sin(s0.heading), math.cos(s0.heading))
        clock = SearchClock(Limits(time_s=60.0, clock=time.process_time), time.process_time())
        for o in ranked_orders(scn, tree, int(n_orders)):
            for k in sizes:
                subset = sum(1 << i for i in o[:k])
                root = NodeState(s0.x, s0.y, s0.heading, int(sensed0 | (tree.all_bits & ~subset)), tree.lookback,
                                 tree.lookback)
                if root.sensed == tree.all_bits:
                    continue
                out = _short_nilrta(base.kernels, scn, tree, base.heur, len(init), clock, STAGED_NI_TRIALS, root)
                if len(out.moves) < len(init) and out.moves not in prefixes:
                    prefixes.append(out.moves)
    return best, tuple(prefixes)


def run_settings(scn: Any, order: list[str], row: dict[str, Any]) -> None:
    """NILRTA* on ``scn`` in each setting of ``order``; steps, CPU [s] and visits into ``row``.

    A target-order setting's CPU is its seeds' (in Python, initial path included) plus ``run``'s; its
    visits are ``run``'s only (the follower's child evaluations are not counted)."""
    for name in order:
        kw = dict(SETTINGS[name])
        extra = 0.0
        if any(k.startswith("order_") for k in kw):
            base = prepare(scn, "nilrta", seeds=())
            RANKING_CPU_S[0] = 0.0
            e0 = time.process_time()
            init, prefixes = order_seed_moves(scn, kw, base)
            extra = time.process_time() - e0
            row[name + "_ranking_cpu_s"] = RANKING_CPU_S[0]
            kw = {"initial_moves": init, "seeds": prefixes + seed_prefixes(scn.step),
                  "coarse_trials": COARSE_NI_TRIALS}
        c0 = time.process_time()
        s = prepare(scn, "nilrta", **kw)
        c1 = time.process_time()
        q = s.run(Limits(time_s=60.0, clock=time.process_time))
        row[name] = q.steps
        row[name + "_cpu_s"] = time.process_time() - c1 + extra
        row[name + "_prepare_cpu_s"] = c1 - c0
        row[name + "_visits"] = q.stats.node_visits
        row[name + "_order_cpu_s"] = extra


def table(rows: list[dict[str, Any]], exact_limit: float, names: list[str]) -> list[str]:
    """The summary lines of one block's rows."""
    proven = [r for r in rows if r["kstar"]]
    out = [f"{len(proven)}/{len(rows)} proven by IDA* within {exact_limit:g} CPU s",
           f"| setting | over k* | at k* | mean visits | mean CPU ms | CPU / {names[0]} | of it order seeds ms "
           "| of those ranking ms | prepare CPU ms |",
           "|---|---|---|---|---|---|---|---|---|"]
    base = sum(float(r[names[0] + "_cpu_s"]) for r in rows)
    for name in names:
        exc = st.mean(int(r[name]) / int(r["kstar"]) - 1.0 for r in proven) if proven else float("nan")
        at = sum(r[name] == r["kstar"] for r in proven)
        cpu = sum(float(r[name + "_cpu_s"]) for r in rows)
        prep = sum(float(r[name + "_prepare_cpu_s"]) for r in rows)
        vis = st.mean(int(r[name + "_visits"]) for r in rows)
        ords = sum(float(r.get(name + "_order_cpu_s", 0.0)) for r in rows)
        rank = sum(float(r.get(name + "_ranking_cpu_s", 0.0)) for r in rows)
        out.append(f"| {name} | {100 * exc:.2f} % | {at}/{len(proven)} | {vis:,.0f} | {1000 * cpu / len(rows):.1f} | "
                   f"{cpu / base:.2f} | {1000 * ords / len(rows):.1f} | {1000 * rank / len(rows):.1f} | "
                   f"{1000 * prep / len(rows):.1f} |")
    for name in names:
        miss = [f"{r['seed']} +{int(r[name]) - int(r['kstar'])}" for r in proven if int(r[name]) > int(r["kstar"])]
        out.append(f"above k* ({name}): {', '.join(miss) or 'none'}")
    return out


def kstar_cache_path(cache_dir: str, block: int, targets: int, step: float, exact_limit: float) -> Path:
    """The JSON file caching one block's ``k*`` (seed -> steps, or null when IDA* did not prove it)."""
    return Path(cache_dir) / f"kstar_{block}_{targets}_{step:g}_{exact_limit:g}.json"


def kstar(scn: Any, seed: int, cache: dict[str, int | None], path: Path | None, exact_limit: float) -> int | None:
    """``k*`` of ``scn``: from ``cache`` (by seed), else what IDA* proves within ``exact_limit`` CPU s (then
    cached, and the cache written to ``path``)."""
    key = str(seed)
    if key not in cache:
        r = prepare(scn, "astar").run(Limits(time_s=exact_limit, clock=time.process_time))
        cache[key] = r.steps if r.converged else None
        if path is not None:
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(cache, indent=0, sort_keys=True))
            os.replace(tmp, path)
    return cache[key]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--blocks", default="20000,60000,70000", help="first seeds of the blocks, comma-separated")
    ap.add_argument("--count", type=int, default=50)
    ap.add_argument("--targets", type=int, default=8)
    ap.add_argument("--step", type=float, default=0.25)
    ap.add_argument("--exact-limit", type=float, default=10.0, help="IDA*'s CPU limit per scenario [s]")
    ap.add_argument("--kstar-cache", default=os.path.join(tempfile.gettempdir(), "nilrta_heldout_kstar"),
                    help="folder of the per-block k* caches (JSON; '' for none): IDA* runs once per scenario")
    ap.add_argument("--settings", default=",".join(BASE_SETTINGS),
                    help=f"settings to run, comma-separated, the first the CPU base (of {', '.join(SETTINGS)})")
    ap.add_argument("--kstar-only", action="store_true", help="only compute (and cache) k*")
    a = ap.parse_args(argv)
    blocks = [int(b) for b in a.blocks.split(",")]
    caches: dict[int, dict[str, int | None]] = {}
    paths: dict[int, Path | None] = {}
    for b in blocks:
        paths[b] = kstar_cache_path(a.kstar_cache, b, a.targets, a.step, a.exact_limit) if a.kstar_cache else None
        pb = paths[b]
        caches[b] = json.loads(pb.read_text()) if pb is not None and pb.exists() else {}
        if pb is not None:
            pb.parent.mkdir(parents=True, exist_ok=True)
    if a.kstar_only:
        for i in range(a.count):
            for b in blocks:
                k = kstar(paper_scenario(b + i, a.targets, a.step), b + i, caches[b], paths[b], a.exact_limit)
                print(json.dumps({"seed": b + i, "kstar": k}), flush=True)
        return 0
    names = a.settings.split(",")
    for name in names:
        if name not in SETTINGS:
            ap.error(f"unknown setting {name!r}")
    warm: dict[str, Any] = {}
    run_settings(paper_scenario(10**6 + blocks[0], a.targets, a.step), names, warm)  # kernels, tables
    load0 = os.getloadavg()[0]
    rows: dict[int, list[dict[str, Any]]] = {b: [] for b in blocks}
    for i in range(a.count):
        for j, b in enumerate(blocks):
            scn = paper_scenario(b + i, a.targets, a.step)
            row: dict[str, Any] = {"seed": b + i, "kstar": kstar(scn, b + i, caches[b], paths[b], a.exact_limit)}
            run_settings(scn, names if (i + j) % 2 == 0 else names[::-1], row)
            rows[b].append(row)
            print(json.dumps(row), flush=True)
    print(f"\nload average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end")
    for b in blocks:
        print(f"\n## seeds {b}-{b + a.count - 1}, {a.targets} targets, {a.step:g} rad")
        print("\n".join(table(rows[b], a.exact_limit, names)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
