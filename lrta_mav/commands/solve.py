"""``lrta-mav solve``: run the planner on a scenario file (PLANNER.md formats)."""

from __future__ import annotations

import argparse
import json
import math
import sys

NAME = "solve"
HELP = "search a planner scenario (YAML/JSON, turn-radius units) with LRTA*, NILRTA* or exact IDA*"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file (.yaml/.yml/.json), PLANNER.md format")
    p.add_argument("--algorithm", "-a", choices=("lrta", "nilrta", "astar"), default="lrta",
                   help="lrta: LRTA* to convergence (default); nilrta: stop after --ni-trials trials "
                        "without improvement; astar: exact IDA*")
    p.add_argument("--heuristic", default=None,
                   help="initial heuristic: mhp-reach (default), mhp, reach, zero, paper, paper-max "
                        "(the paper's two are not always admissible)")
    p.add_argument("--engine", choices=("compiled", "python"), default="compiled",
                   help="compiled numba loop (default) or the plain-Python reference")
    p.add_argument("--time-limit", type=float, default=None, metavar="S", help="stop after S seconds")
    p.add_argument("--node-limit", type=int, default=None, metavar="N", help="stop after N node visits")
    p.add_argument("--trial-limit", type=int, default=None, metavar="N", help="stop after N trials")
    p.add_argument("--max-nodes", type=int, default=20_000_000, metavar="N",
                   help="cap on tree nodes held in memory (default 20,000,000)")
    p.add_argument("--ni-trials", type=int, default=10_000, metavar="N",
                   help="NILRTA*: trials without improvement before stopping (default 10,000)")
    p.add_argument("--no-pair-bounds", action="store_true",
                   help="LRTA*/NILRTA*: the paper's plain LRTA*, without the exact IDA* bounds that start "
                        "after 1,000,000 node visits")
    p.add_argument("--json", action="store_true", help="print one JSON object (PLANNER.md result format)")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path, footprints and targets")


def _positive(name: str, v: float | int | None) -> None:
    from lrta_mav.errors import InputError

    if v is not None and (not math.isfinite(v) or v <= 0):
        raise InputError("must be positive", field=name, value=v)


def run(args: argparse.Namespace) -> int:
    from lrta_mav.errors import InputError
    from lrta_mav.planner import Limits, load_scenario, solve
    from lrta_mav.planner.heuristics import HEURISTICS, REGISTRY

    for name in ("time_limit", "node_limit", "trial_limit", "max_nodes", "ni_trials"):
        _positive("--" + name.replace("_", "-"), getattr(args, name))
    if args.heuristic is not None and args.heuristic not in HEURISTICS:
        raise InputError(f"unknown heuristic; choose one of {', '.join(HEURISTICS)}", field="--heuristic",
                         value=args.heuristic)
    if args.algorithm == "astar" and args.heuristic is not None and not REGISTRY[args.heuristic].admissible:
        raise InputError("the exact search needs an admissible heuristic", field="--heuristic",
                         value=args.heuristic)
    scenario = load_scenario(args.scenario)
    limits = Limits(time_s=args.time_limit, node_visits=args.node_limit, trials=args.trial_limit,
                    max_nodes=args.max_nodes)
    result = solve(scenario, args.algorithm, limits=limits, heuristic=args.heuristic, engine=args.engine,
                   ni_trials=args.ni_trials, pair_bounds=not args.no_pair_bounds)
    if args.plot:
        from lrta_mav.planner.plot import plot_result

        plot_result(result, args.plot)
    if args.json:
        json.dump(result.to_dict(), sys.stdout)
        sys.stdout.write("\n")
        return 0
    s = result.stats
    proof = "proven optimal" if result.converged else f"not proven optimal ({result.status})"
    print(f"{result.algorithm}: {result.steps} moves, length {result.length:.6g} ({proof})")
    print(f"  lower bound    {result.lower_bound:.6g} ({result.lower_bound_steps} moves); initial path "
          f"{s.initial_steps} moves; depth limit {result.max_depth}")
    print(f"  moves          {result.moves}")
    order = ", ".join(f"T{i}@{result.first_sensed_depth[i]}" for i in result.order)
    print(f"  sensing order  {order}  (target@depth)")
    bound = f", {s.bound_visits:,} of them in exact bounds" if s.bound_visits else ""
    print(f"  work           {s.node_visits:,} node visits{bound} ({s.node_visits_to_best:,} to best), "
          f"{s.trials:,} trials, {s.nodes_created:,} nodes created, peak {s.peak_nodes:,} held")
    print(f"  time           {s.time_s:.3f} s ({s.time_to_best_s:.3f} s to best); heuristic "
          f"{result.heuristic}, engine {result.engine}")
    if args.plot:
        print(f"  plot           {args.plot}")
    return 0
