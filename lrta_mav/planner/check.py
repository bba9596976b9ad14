"""The shared path checker: replay a result from its moves and verify every claim it makes.

Every planner test calls :func:`check_result` (or :func:`check_claims` for a result read from JSON);
there is no other copy. It uses only :func:`lrta_mav.planner.tree.replay_moves`, so a result is
judged by the same tree formulas, look-back rule and sensing test that define the tree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from lrta_mav.planner.result import SearchResult
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import MoveError, replay_moves


class PathCheckError(AssertionError):
    """A result claims something its moves do not show."""


def check_claims(scenario: Scenario, claims: Mapping[str, Any], optimal_steps: int | None = None) -> None:
    """Check a result dictionary (the ``solve --json`` form) against its own moves.

    Verifies: every move is L/S/R and obeys look-back; the branch senses every target;
    ``steps == len(moves)``; ``length == steps * dS``; ``order`` is the order of first sensing and
    ``first_sensed_depth`` (when given) matches the replay; ``lower_bound <= length``; a converged
    result's ``lower_bound`` equals its length; with ``optimal_steps`` (a known ``k*``): no result is
    shorter, the lower bound does not exceed it, and a converged result has exactly ``k*`` moves.
    ``poses`` (when given) match the replay to 1e-9.

    Raises
    ------
    PathCheckError
        Naming the first claim that fails.
    """
    moves = claims.get("moves")
    if not isinstance(moves, str):
        raise PathCheckError("no moves string")
    try:
        rp = replay_moves(scenario, moves)
    except MoveError as exc:
        raise PathCheckError(str(exc)) from None
    if not rp.all_sensed:
        missing = [i for i, d in enumerate(rp.first_sensed_depth) if d is None]
        raise PathCheckError(f"targets never sensed: {missing}")
    steps = len(moves)
    if claims.get("steps") != steps:
        raise PathCheckError(f"steps {claims.get('steps')!r} != len(moves) {steps}")
    ds = scenario.ds
    if not math.isclose(float(claims.get("length", -1.0)), steps * ds, rel_tol=1e-12, abs_tol=1e-12):
        raise PathCheckError(f"length {claims.get('length')!r} != steps * dS {steps * ds!r}")
    order = list(claims.get("order", []))
    if sorted(order) != list(range(scenario.n_targets)):
        raise PathCheckError(f"order {order!r} is not a permutation of the targets")
    depths = [rp.first_sensed_depth[i] for i in order]
    if depths != sorted(depths):  # type: ignore[type-var]
        raise PathCheckError(f"order {order!r} does not follow first sensing {rp.first_sensed_depth!r}")
    fsd = claims.get("first_sensed_depth")
    if fsd is not None and list(fsd) != list(rp.first_sensed_depth):
        raise PathCheckError(f"first_sensed_depth {fsd!r} != replay {list(rp.first_sensed_depth)!r}")
    lb = float(claims.get("lower_bound", math.inf))
    if lb > steps * ds + 1e-9:
        raise PathCheckError(f"lower_bound {lb!r} exceeds the path's own length {steps * ds!r}")
    if claims.get("converged") is True and not math.isclose(lb, steps * ds, rel_tol=1e-12, abs_tol=1e-12):
        raise PathCheckError(f"converged, but lower_bound {lb!r} != length {steps * ds!r}")
    if optimal_steps is not None:
        if steps < optimal_steps:
            raise PathCheckError(f"{steps} moves, shorter than the proven optimum {optimal_steps}")
        if lb > optimal_steps * ds + 1e-9:
            raise PathCheckError(f"lower_bound {lb!r} exceeds the tree optimum {optimal_steps * ds!r}")
        if claims.get("converged") is True and steps != optimal_steps:
            raise PathCheckError(f"converged, but {steps} moves != k* {optimal_steps}")
    poses = claims.get("poses")
    if poses is not None:
        arr = np.asarray(poses, dtype=float)
        if arr.shape != rp.poses.shape or not np.allclose(arr, rp.poses, rtol=0, atol=1e-9):
            raise PathCheckError("poses do not match the replay of the moves")


def check_result(result: SearchResult, optimal_steps: int | None = None) -> None:
    """Check a :class:`SearchResult` (all its claims, via :func:`check_claims`), plus its counters."""
    check_claims(result.scenario, result.to_dict(), optimal_steps)
    s = result.stats
    if s.node_visits_to_best > s.node_visits:
        raise PathCheckError("node visits to best exceed node visits")
    if result.steps > result.max_depth:
        raise PathCheckError(f"{result.steps} moves exceed the depth limit {result.max_depth}")
    if result.converged != (result.status == "converged" and result.lower_bound_steps == result.steps):
        raise PathCheckError("converged flag disagrees with status and lower bound")
