"""Planner test helpers: the conformance set, random tree nodes and the exact remaining depth from a node."""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from lrta_mav.planner import Scenario
from lrta_mav.planner.exact import ida_compiled
from lrta_mav.planner.heuristics import prepare
from lrta_mav.planner.kernels import load
from lrta_mav.planner.kernels.records import NodeState
from lrta_mav.planner.result import STATUS_CONVERGED
from lrta_mav.planner.tree import child_pose, next_since, sense, tree_params, turn_allowed

#: The planner's conformance set, copied from ../shared/conformance/ (see its README beside it).
CONFORMANCE = Path(__file__).resolve().parent.parent / "planner" / "data" / "conformance.json"


def load_conformance() -> list[dict[str, Any]]:
    """The 60 conformance scenarios, each with its exact tree optimum ``exact.k``."""
    with open(CONFORMANCE) as f:
        return json.load(f)["scenarios"]  # type: ignore[no-any-return]


def root_node(scenario: Scenario) -> NodeState:
    """The root of ``scenario``'s tree."""
    t = tree_params(scenario)
    s = scenario.start
    return NodeState(s.x, s.y, s.heading, sense(t, s.x, s.y, math.sin(s.heading), math.cos(s.heading)),
                     t.lookback, t.lookback)


def random_node(scenario: Scenario, rng: np.random.Generator, depth: int) -> NodeState:
    """A node ``depth`` moves below the root, each move drawn among the allowed ones."""
    t = tree_params(scenario)
    n = root_node(scenario)
    x, y, psi, sensed, sl, sr = n
    for _ in range(depth):
        m = int(rng.choice([m for m in range(3) if turn_allowed(m, sl, sr, t.lookback)]))
        x, y, psi = child_pose(x, y, psi, m, t)
        sl, sr = next_since(m, sl, sr, t.lookback)
        sensed |= sense(t, x, y, math.sin(psi), math.cos(psi))
    return NodeState(x, y, psi, sensed, sl, sr)


def exact_remaining(scenario: Scenario, node: NodeState, upper: int, max_visits: int = 3_000_000) -> int | None:
    """Exact fewest remaining moves from ``node`` (IDA* with the plainly admissible ``reach`` bound).

    ``None`` when no goal is shallower than ``upper`` or the search needed more than ``max_visits``.
    """
    t = tree_params(scenario)
    if node.sensed == t.all_bits:
        return 0
    out = ida_compiled(load(), t, prepare(scenario, "reach"), node, upper, None, max_visits=max_visits)
    if out.status != STATUS_CONVERGED or out.moves is None:
        return None
    return len(out.moves)


def nodes_with_exact_depth(scenario: Scenario, seed: int, upper: int = 60) -> Iterator[tuple[NodeState, int, int]]:
    """``(node, unsensed bits, exact remaining depth)`` of random nodes 0, 2, 5 and 9 moves deep
    (``random_node`` with generator ``seed``) that still have targets to sense and whose exact depth
    is below ``upper`` (the checks of the exact remaining-depth bounds)."""
    all_bits = tree_params(scenario).all_bits
    rng = np.random.default_rng(seed)
    for depth in (0, 2, 5, 9):
        node = random_node(scenario, rng, depth)
        if node.sensed == all_bits:
            continue
        exact = exact_remaining(scenario, node, upper)
        if exact is not None:
            yield node, all_bits & ~node.sensed, exact
