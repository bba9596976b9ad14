"""``lrta-mav solve``: run the planner on a scenario file (formats in docs/PLANNER.md)."""

from __future__ import annotations

import argparse
import json
import sys

NAME = "solve"
HELP = "search a planner scenario (YAML/JSON, turn-radius units) with LRTA*, NILRTA* or exact IDA*"
DESCRIPTION = (
    "Search the tree of a planner scenario (docs/PLANNER.md: frame, units, tree, sensing, heuristics, "
    "scenario and result formats) for the shortest branch that senses every target. Example files: "
    "scenarios/*.yaml. The one-off preparation (loading or compiling the kernels, building the "
    "heuristic's tables) runs before the search clock starts; --time-limit counts the search only, "
    "and is honoured within 0.25 s plus 5 %.")

ALGORITHMS = ("lrta", "nilrta", "astar")
ENGINES = ("compiled", "python")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file (.yaml/.yml/.json), format in docs/PLANNER.md")
    p.add_argument("--algorithm", "-a", default="lrta", metavar="{lrta,nilrta,astar}",
                   help="lrta: LRTA* to convergence (default); nilrta: stop after --ni-trials trials "
                        "without improvement; astar: exact IDA*")
    p.add_argument("--heuristic", default=None, metavar="NAME",
                   help="initial heuristic: mhp-turn (default of lrta and astar), mhp-reach (default of nilrta), "
                        "mhp-pair, mhp, reach, zero, paper, paper-max "
                        "(the paper's two are not admissible: their LRTA* stop is reported as paper_converged)")
    p.add_argument("--engine", default="compiled", metavar="{compiled,python}",
                   help="compiled kernels (default) or the plain-Python reference")
    p.add_argument("--time-limit", default=None, metavar="S", help="stop the search after S seconds")
    p.add_argument("--node-limit", default=None, metavar="N", help="stop after N node visits")
    p.add_argument("--trial-limit", default=None, metavar="N", help="stop after N trials")
    p.add_argument("--max-nodes", default="20000000", metavar="N",
                   help="cap on tree nodes held in memory (default 20000000, about 0.8 GB)")
    p.add_argument("--on-max-nodes", default="prune", metavar="{prune,stop}",
                   help="LRTA*/NILRTA* at the cap: prune (default: drop the deep part of the learned tree and "
                        "go on) or stop (status stopped:memory)")
    p.add_argument("--ni-trials", default="10000", metavar="N",
                   help="NILRTA*: trials without improvement before stopping (default 10000)")
    p.add_argument("--no-pair-bounds", action="store_true",
                   help="LRTA*/NILRTA*: the paper's plain LRTA*, without the exact IDA* bounds that start "
                        "after 1,000,000 node visits")
    p.add_argument("--no-incumbent", action="store_true",
                   help="astar: IDA* from the built-in initial path alone (default: NILRTA* runs first, within "
                        "the same limits, and IDA* starts from its path: the upper bound it proves or improves, "
                        "and the answer if it is stopped)")
    p.add_argument("--json", action="store_true", help="print one JSON object (the result format of docs/PLANNER.md)")
    p.add_argument("--out", "-o", default=None, metavar="FILE.json",
                   help="also write the JSON result to this file (atomically)")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path, footprints and targets")


def run(args: argparse.Namespace) -> int:
    from lrta_mav.commands.optvalues import choice, count, number
    from lrta_mav.errors import InputError
    from lrta_mav.fsutil import check_output_path
    from lrta_mav.planner.heuristics import HEURISTICS, REGISTRY

    algorithm = choice(args.algorithm, "--algorithm", ALGORITHMS)
    engine = choice(args.engine, "--engine", ENGINES)
    heuristic = choice(args.heuristic, "--heuristic", HEURISTICS)
    time_limit = number(args.time_limit, "--time-limit", 0.0, 1e7, low_open=True, unit="s")
    node_limit = count(args.node_limit, "--node-limit")
    trial_limit = count(args.trial_limit, "--trial-limit")
    max_nodes = count(args.max_nodes, "--max-nodes", 3, 2_000_000_000)
    on_max_nodes = choice(args.on_max_nodes, "--on-max-nodes", ("prune", "stop"))
    ni_trials = count(args.ni_trials, "--ni-trials")
    if algorithm == "astar" and heuristic is not None and not REGISTRY[heuristic].admissible:
        raise InputError("the exact search needs an admissible heuristic", field="--heuristic", value=heuristic)
    for path, option in ((args.plot, "--plot"), (args.out, "--out")):
        if path is not None:
            check_output_path(path, field=option)

    from lrta_mav.planner import Limits, load_scenario, prepare

    scenario = load_scenario(args.scenario)
    assert algorithm is not None and engine is not None and max_nodes is not None and ni_trials is not None
    search = prepare(scenario, algorithm, heuristic=heuristic, engine=engine, ni_trials=ni_trials,
                     pair_bounds=not args.no_pair_bounds, incumbent=not args.no_incumbent)
    assert on_max_nodes is not None
    result = search.run(Limits(time_s=time_limit, node_visits=node_limit, trials=trial_limit, max_nodes=max_nodes,
                               on_max_nodes=on_max_nodes))
    if args.plot:
        from lrta_mav.planner.plot import plot_result

        plot_result(result, args.plot)
    if args.out:
        from lrta_mav.fsutil import write_atomic

        write_atomic(args.out, json.dumps(result.to_dict()) + "\n")
    if args.json:
        json.dump(result.to_dict(), sys.stdout)
        sys.stdout.write("\n")
        return 0
    s = result.stats
    if result.converged:
        proof = "proven optimal"
    elif result.status == "paper_converged":
        proof = "the paper's stopping rule met with an inadmissible heuristic: not proven optimal"
    else:
        proof = f"not proven optimal ({result.status})"
    print(f"{result.algorithm}: {result.steps} moves, length {result.length:.6g} ({proof})")
    print(f"  lower bound    {result.lower_bound:.6g} ({result.lower_bound_steps} moves); initial path "
          f"{s.initial_steps} moves; depth limit {result.max_depth}")
    print(f"  moves          {result.moves}")
    order = ", ".join(f"T{i}@{result.first_sensed_depth[i]}" for i in result.order)
    print(f"  sensing order  {order}  (target@depth)")
    if scenario.wind != (0.0, 0.0):
        print(f"  wind           {scenario.wind[0]:.3g} East, {scenario.wind[1]:.3g} North (x airspeed)")
    bound = f", {s.bound_visits:,} of them in exact bounds" if s.bound_visits else ""
    pruned = f", pruned {s.prunes:,} times at the cap" if s.prunes else ""
    print(f"  work           {s.node_visits:,} node visits{bound} ({s.node_visits_to_best:,} to best), "
          f"{s.trials:,} trials, {s.nodes_created:,} nodes created, peak {s.peak_nodes:,} held{pruned}")
    print(f"  time           search {s.time_s:.3f} s ({s.time_to_best_s:.3f} s to best); preparation "
          f"{s.prepare_s:.3f} s apart (kernels: {s.kernels}, tables); heuristic {result.heuristic}")
    for path, what in ((args.plot, "plot"), (args.out, "result")):
        if path:
            print(f"  {what:<14} {path}")
    return 0
