"""NILRTA*'s loop seeds: short NILRTA* runs below a few loop prefixes, for a tighter first upper bound.

On 8 targets in a small square, NILRTA* from the root tends to sense most targets in one quick
sweep and leave one or two behind, which then cost a whole loop; its learned values near the root
rise far too slowly for it to try the other branch (series B: 20015 and 20034 hold their first path,
8 moves above ``k*``, through 10,000 trials). The optimal branches there begin with a loop: twelve
right turns, seven left. So before NILRTA* proper, each prefix of :func:`seed_prefixes` (turns one way)
gets a short NILRTA* run (:data:`SEED_NI_TRIALS` non-improving trials, no exact bounds, the search's
heuristic) in the subtree
below it, bounded by the best branch so far; the shortest branch found (prefix and subtree branch)
becomes NILRTA*'s initial path, so its upper bound and fallback answer. Every candidate is a branch of
the same tree (the subtree's root keeps the prefix's pose, sensed set and turn history), so the seed
is feasible and nothing about the proof changes: NILRTA* itself still runs its trials from the root.

The seeds' node visits and trials are work of the search: they are counted in its ``node_visits``
and ``trials`` and obey its limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.hvalue import HeuristicParams
from lrta_mav.planner.kernels import Kernels
from lrta_mav.planner.kernels.records import NodeState
from lrta_mav.planner.result import NO_PAIR_BOUNDS
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import TreeParams, child_pose, encode_moves, next_since, sense, turn_allowed

#: Heading change of each seeded loop prefix [rad], each way: 2 and 3 rad (8 and 12 turns at 0.25 rad).
SEED_TURNS_RAD = (2.0, 3.0)


def seed_prefixes(dpsi: float) -> tuple[str, ...]:
    """The loop prefixes seeded at step ``dpsi`` [rad]: turns one way through each of :data:`SEED_TURNS_RAD`
    (left ones first), at least one turn each; at 0.25 rad ``LLLLLLLL``, ``LLLLLLLLLLLL``, ``RRRRRRRR``,
    ``RRRRRRRRRRRR``."""
    return tuple(turn * max(1, round(a / dpsi)) for turn in "LR" for a in SEED_TURNS_RAD)


#: The loop prefixes at the paper's series-B step, 0.25 rad (a full loop is 25 moves there).
SEED_PREFIXES = seed_prefixes(0.25)
#: Non-improving trials of each seed's NILRTA* run.
SEED_NI_TRIALS = 200


@dataclass(frozen=True)
class Seed:
    """The best branch after seeding and the seeds' work.

    Attributes
    ----------
    moves : str
        The shortest of the initial path and the seeds' branches.
    node_visits, trials : int
        The seeds' work (0 when none ran).
    node_visits_to_best : int
        Seed node visits made when ``moves`` was found (0: it is the initial path).
    time_to_best_s : float
        Search clock when ``moves`` was found (0.0: the initial path).
    """

    moves: str
    node_visits: int = 0
    trials: int = 0
    node_visits_to_best: int = 0
    time_to_best_s: float = 0.0


def prefix_node(tree: TreeParams, scenario: Scenario, prefix: str,
                known_nodes: dict[str, NodeState] | None = None) -> NodeState | None:
    """The tree node after ``prefix`` from the root (``None`` if the prefix breaks the look-back rule).

    ``known_nodes``: nodes of prefixes already replayed (by prefix string); the replay starts from the
    longest of them that begins ``prefix``, and adds ``prefix``'s node.
    """
    start = ""
    if known_nodes:
        for k in known_nodes:
            if len(k) > len(start) and prefix.startswith(k):
                start = k
    if start:
        node = known_nodes[start]  # type: ignore[index]
        x, y, psi, known, sl, sr = node.x, node.y, node.psi, node.sensed, node.since_left, node.since_right
    else:
        s0 = scenario.start
        x, y, psi = s0.x, s0.y, s0.heading
        sl = sr = tree.lookback
        known = sense(tree, x, y, math.sin(psi), math.cos(psi))
    for m in encode_moves(prefix[len(start):]):
        if not turn_allowed(m, sl, sr, tree.lookback):
            return None
        x, y, psi = child_pose(x, y, psi, m, tree)
        sl, sr = next_since(m, sl, sr, tree.lookback)
        known |= sense(tree, x, y, math.sin(psi), math.cos(psi))
    out = NodeState(x, y, psi, int(known), sl, sr)
    if known_nodes is not None:
        known_nodes[prefix] = out
    return out


def loop_seed(scenario: Scenario, tree: TreeParams, heur: HeuristicParams, initial_moves: str,
              clock: SearchClock, kernels: Kernels | None, prefixes: tuple[str, ...] | None = None,
              ni_trials: int = SEED_NI_TRIALS) -> Seed:
    """Seed NILRTA*: the shortest of ``initial_moves`` and the loop seeds' branches (see the module's docs).

    ``kernels`` ``None``: the plain-Python engine (:func:`~lrta_mav.planner.reference.lrta_reference`,
    same branches and counters). Stops seeding as soon as a limit of ``clock.limits`` is reached (the
    seeds' visits and trials count against it). ``prefixes`` default: :func:`seed_prefixes` of the tree's step.
    """
    if prefixes is None:
        prefixes = seed_prefixes(tree.dpsi)
    best = initial_moves
    visits = trials = v2b = 0
    t_best = 0.0
    nodes: dict[str, NodeState] = {}
    for prefix in prefixes:
        if clock.exceeded(visits, trials):
            break
        bound = len(best) - len(prefix)
        if bound <= 1:
            continue
        root = prefix_node(tree, scenario, prefix, nodes)
        if root is None:
            continue
        if root.sensed == tree.all_bits:
            best, v2b, t_best = prefix, visits, clock.elapsed()
            continue
        sub_clock = clock.after(visits, trials)  # what the seeds so far left of the limits
        sub = sub_clock.limits
        dummy = "S" * bound  # only its length is used: the bound a seed's branch must beat
        if kernels is not None:
            from lrta_mav.planner.lrta import lrta_compiled

            out = lrta_compiled(kernels, scenario, tree, heur, dummy, sub, sub_clock, ni_trials, NO_PAIR_BOUNDS,
                                root=root)
        else:
            from lrta_mav.planner.reference import lrta_reference

            out = lrta_reference(scenario, tree, heur, dummy, sub, sub_clock, ni_trials, NO_PAIR_BOUNDS,
                                 start=root)
        if len(out.moves) < bound:
            best = prefix + out.moves
            v2b = visits + out.node_visits_to_best
            t_best = out.time_to_best_s
        visits += out.node_visits
        trials += out.trials
    return Seed(moves=best, node_visits=visits, trials=trials, node_visits_to_best=v2b, time_to_best_s=t_best)
