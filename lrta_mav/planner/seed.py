"""NILRTA*'s seeds: a coarse tree's branch and short NILRTA* runs below a few prefixes, for a tighter first bound.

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

The loop shapes were chosen from series B's own misses; on other scenarios the optimal branch often
begins with turns mixed with straights (held-out 60016: ``LLLLLLSLLLLLSSS...``), which no loop prefix
reaches, and NILRTA* from the root does not find it in 40,000 trials either. So before the loop seeds
comes the *coarse seed* (:func:`coarse_seed`): NILRTA* in the tree of twice the step
(:func:`coarse_scenario`), whose every move is two equal moves of this tree, so each of its branches,
replayed move by move here and cut where every target is sensed, is a branch of this tree. That tree
is half as deep, so a short NILRTA* run there can settle a coarse shape of the branch (loop
direction, where the straights go) that runs here miss (60016: 51 -> 41 moves, ``k*`` 37; not
always: benchmarks/results/nilrta_heldout.md); its branch is a candidate for the initial path, and
its first :data:`COARSE_PREFIX_MOVES` moves are seeded like the loop prefixes, before them.

The seeds' node visits and trials (the coarse tree's too) are work of the search: they are counted in
its ``node_visits`` and ``trials`` and obey its limits.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.hvalue import HeuristicParams
from lrta_mav.planner.kernels import Kernels
from lrta_mav.planner.kernels.records import NodeState
from lrta_mav.planner.result import NO_PAIR_BOUNDS
from lrta_mav.planner.scenario import RANGES, Scenario
from lrta_mav.planner.tree import TreeParams, child_pose, encode_moves, next_since, sense, turn_allowed

if TYPE_CHECKING:
    from lrta_mav.planner.lrta import LrtaOutcome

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
#: Moves of this tree in one move of the coarse tree (its step is this many times the step).
COARSE_FACTOR = 2
#: Non-improving trials of NILRTA* in the coarse tree.
COARSE_NI_TRIALS = 500
#: Lengths of the coarse branch's prefixes seeded like the loop prefixes [moves of this tree].
COARSE_PREFIX_MOVES = (4, 8, 12, 16)


@dataclass(frozen=True)
class CoarseTree:
    """The coarse tree of a scenario, prepared once (:func:`coarse_scenario`; ``heur`` its heuristic).

    Attributes
    ----------
    scenario : Scenario
        The coarse scenario (step ``factor`` times the scenario's [rad]).
    tree : TreeParams
        Its tree constants.
    heur : HeuristicParams
        Its prepared heuristic (the search's heuristic, by name).
    factor : int
        Moves of the scenario's tree in one coarse move.
    """

    scenario: Scenario
    tree: TreeParams
    heur: HeuristicParams
    factor: int = COARSE_FACTOR


def coarse_scenario(scenario: Scenario, factor: int = COARSE_FACTOR) -> Scenario | None:
    """``scenario`` with ``factor`` times its step [rad], or ``None`` when that is above the step's range.

    A coarse move (arc ``factor dS``, or a straight as long) is ``factor`` equal moves of the scenario's
    tree, drift included. Its look-back is ``ceil(n / factor)`` moves: the last ``n`` moves of the fine
    tree lie within the last ``ceil(n / factor)`` coarse ones, so no coarse branch breaks look-back
    ``n`` when replayed as fine moves. The depth limit is dropped (the seed is bounded by the fine
    tree's best branch instead).
    """
    step = scenario.step * factor
    if step > RANGES["step"].high:
        return None
    n = scenario.effective_lookback
    return dataclasses.replace(scenario, step=step, lookback=-(-n // factor), max_depth=None)


def fine_branch(tree: TreeParams, scenario: Scenario, coarse_moves: str, factor: int) -> str | None:
    """``coarse_moves`` as moves of ``scenario``'s tree, cut after the first node that has sensed every
    target (``None`` if none has, or a move breaks the look-back rule: float rounding can differ
    between the two trees at the footprint's edge, so the branch is replayed here, never assumed)."""
    s0 = scenario.start
    x, y, psi = s0.x, s0.y, s0.heading
    sl = sr = tree.lookback
    known = sense(tree, x, y, math.sin(psi), math.cos(psi))
    fine = "".join(m * factor for m in coarse_moves)
    for d, m in enumerate(encode_moves(fine)):
        if known == tree.all_bits:
            return fine[:d]
        if not turn_allowed(m, sl, sr, tree.lookback):
            return None
        x, y, psi = child_pose(x, y, psi, m, tree)
        sl, sr = next_since(m, sl, sr, tree.lookback)
        known |= sense(tree, x, y, math.sin(psi), math.cos(psi))
    return fine if known == tree.all_bits else None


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


def _short_nilrta(kernels: Kernels | None, scenario: Scenario, tree: TreeParams, heur: HeuristicParams, bound: int,
                  clock: SearchClock, ni_trials: int, root: NodeState | None = None) -> LrtaOutcome:
    """A NILRTA* run of ``ni_trials`` non-improving trials for a branch shorter than ``bound`` moves, from the
    root of ``tree`` or from ``root`` (no exact bounds); compiled, or the plain-Python twin (``kernels`` None)."""
    dummy = "S" * bound  # only its length is used: the bound a seed's branch must beat
    if kernels is not None:
        from lrta_mav.planner.lrta import lrta_compiled

        return lrta_compiled(kernels, scenario, tree, heur, dummy, clock.limits, clock, ni_trials, NO_PAIR_BOUNDS,
                             root=root)
    from lrta_mav.planner.reference import lrta_reference

    return lrta_reference(scenario, tree, heur, dummy, clock.limits, clock, ni_trials, NO_PAIR_BOUNDS, start=root)


def coarse_seed(scenario: Scenario, tree: TreeParams, coarse: CoarseTree, initial_moves: str, clock: SearchClock,
                kernels: Kernels | None, ni_trials: int = COARSE_NI_TRIALS) -> tuple[str | None, LrtaOutcome]:
    """NILRTA* in the coarse tree (see the module's docs) for a branch of at most ``ceil(len(initial_moves) /
    factor)`` coarse moves; returns it as moves of ``tree`` (:func:`fine_branch`; ``None`` when none was found)
    and the run's outcome (its counters are the seed's work)."""
    bound = -(-len(initial_moves) // coarse.factor)
    out = _short_nilrta(kernels, coarse.scenario, coarse.tree, coarse.heur, bound, clock, ni_trials)
    if len(out.moves) >= bound:
        return None, out
    return fine_branch(tree, scenario, out.moves, coarse.factor), out


def loop_seed(scenario: Scenario, tree: TreeParams, heur: HeuristicParams, initial_moves: str,
              clock: SearchClock, kernels: Kernels | None, prefixes: tuple[str, ...] | None = None,
              ni_trials: int = SEED_NI_TRIALS, coarse: CoarseTree | None = None,
              coarse_trials: int = COARSE_NI_TRIALS) -> Seed:
    """Seed NILRTA*: the shortest of ``initial_moves`` and the seeds' branches (see the module's docs).

    ``coarse``: first the coarse seed (``coarse_trials`` non-improving trials; none when ``coarse`` is
    ``None`` or ``coarse_trials`` is 0), whose branch's prefixes are seeded before ``prefixes``.
    ``kernels`` ``None``: the plain-Python engine (:func:`~lrta_mav.planner.reference.lrta_reference`,
    same branches and counters). Stops seeding as soon as a limit of ``clock.limits`` is reached (the
    seeds' visits and trials count against it). ``prefixes`` default: :func:`seed_prefixes` of the tree's step.
    """
    if prefixes is None:
        prefixes = seed_prefixes(tree.dpsi)
    best = initial_moves
    visits = trials = v2b = 0
    t_best = 0.0
    if coarse is not None and coarse_trials > 0 and initial_moves:
        fine, out = coarse_seed(scenario, tree, coarse, initial_moves, clock, kernels, coarse_trials)
        visits, trials = out.node_visits, out.trials
        if fine is not None:
            if len(fine) < len(best):
                best, v2b, t_best = fine, out.node_visits_to_best, out.time_to_best_s
            prefixes = tuple(fine[:d] for d in COARSE_PREFIX_MOVES if d < len(fine)) + tuple(prefixes)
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
        out = _short_nilrta(kernels, scenario, tree, heur, bound, sub_clock, ni_trials, root)
        if len(out.moves) < bound:
            best = prefix + out.moves
            v2b = visits + out.node_visits_to_best
            t_best = out.time_to_best_s
        visits += out.node_visits
        trials += out.trials
    return Seed(moves=best, node_visits=visits, trials=trials, node_visits_to_best=v2b, time_to_best_s=t_best)
