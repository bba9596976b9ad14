"""The initial feasible path: the paper's idea, as a branch of the same tree.

Steer toward the nearest unsensed target; once it is sensed, toward the nearest of the rest,
and so on (the paper seeds its search with a potential-field planner doing the same). Each move
is a tree primitive allowed by the look-back rule, so the result is a branch of the searched tree
and its depth bounds the search (PLANNER.md: ``D`` = depth of the initial path, so ``k* <= D``).

Steering: turn toward the target unless it lies inside the turn circle on that side (turning
would orbit it), in which case go straight until it does not. When pursuit fails to sense a
target within a move budget (large steps can jump over a small footprint), an exact IDA* leg for
that target alone is searched from the current node. If that fails too within the stated depth,
:class:`lrta_mav.errors.PlanningError` says which target and which depth.
"""

from __future__ import annotations

import math

from lrta_mav.errors import PlanningError
from lrta_mav.planner.scenario import Scenario
from lrta_mav.planner.tree import (
    MOVE_L,
    MOVE_R,
    MOVE_S,
    child_pose,
    geometry,
    next_since,
    sensed_bits,
    turn_allowed,
)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def pursuit_move(x: float, y: float, psi: float, tx: float, ty: float, turn_radius: float,
                 dpsi: float, sl: int, sr: int, lookback: int) -> int:
    """The move that steers toward ``(tx, ty)``: a turn toward it, or straight."""
    bearing = math.atan2(tx - x, ty - y)  # clockwise from North
    err = _wrap(bearing - psi)
    if abs(err) <= dpsi / 2:
        return MOVE_S
    move = MOVE_R if err > 0 else MOVE_L
    side = 1.0 if move == MOVE_R else -1.0
    cx = x + side * turn_radius * math.cos(psi)
    cy = y - side * turn_radius * math.sin(psi)
    if math.hypot(tx - cx, ty - cy) < turn_radius:
        return MOVE_S  # inside the turn circle: turning would circle it; open the distance first
    if not turn_allowed(move, sl, sr, lookback):
        return MOVE_S
    return move


def initial_path(scenario: Scenario, max_depth: int | None = None) -> str:
    """A feasible branch (move string) that senses every target.

    Parameters
    ----------
    scenario : Scenario
        The problem.
    max_depth : int, optional
        Give up beyond this many moves (default: generous, from the scenario's extent).

    Raises
    ------
    PlanningError
        No feasible branch was found within the stated depth (names the target).
    """
    from lrta_mav.planner.search import single_target_leg  # exact fallback leg (IDA*)

    g = geometry(scenario)
    n = scenario.n_targets
    all_bits = (1 << n) - 1
    r = scenario.turn_radius
    x, y, psi = scenario.start.x, scenario.start.y, scenario.start.heading
    lb = g.lookback
    sl, sr = lb, lb
    sensed = sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
    moves: list[int] = []
    span = max(math.hypot(tx - x, ty - y) for tx, ty in scenario.targets)
    for a in range(n):
        for b in range(n):
            span = max(span, math.hypot(g.tx[a] - g.tx[b], g.ty[a] - g.ty[b]))
    if max_depth is None:
        # per target: the pursuit budget plus an exact leg, each bounded below; this is a safeguard
        per_target = int(math.ceil((2.0 * span + 6.0 * math.pi * r + 2.0 * g.ds) / g.ds)) + 18
        max_depth = (n + 1) * per_target
    while sensed != all_bits:
        # nearest unsensed target
        best_i, best_d = -1, math.inf
        for i in range(n):
            if not (sensed >> i) & 1:
                d = math.hypot(g.tx[i] - x, g.ty[i] - y)
                if d < best_d:
                    best_i, best_d = i, d
        budget = int(math.ceil((best_d + 4.0 * math.pi * r) / g.ds)) + 10
        got = False
        for _ in range(budget):
            m = pursuit_move(x, y, psi, g.tx[best_i], g.ty[best_i], r, g.dpsi, sl, sr, lb)
            x, y, psi = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
            sl, sr = next_since(m, sl, sr, lb)
            moves.append(m)
            sensed |= sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
            if (sensed >> best_i) & 1:
                got = True
                break
            if len(moves) > max_depth:
                break
        if not got:
            # pursuit failed (it can jump over a small footprint): search the leg exactly from here
            leg_depth = int(math.ceil((best_d + 2.0 * math.pi * r + 2 * g.ds) / g.ds)) + 8
            leg = single_target_leg(scenario, moves_prefix=moves, target=best_i, max_moves=leg_depth)
            if leg is None:
                raise PlanningError(
                    f"no feasible path: target {best_i} ({g.tx[best_i]:.6g}, {g.ty[best_i]:.6g}) could not be "
                    f"sensed within {leg_depth} moves of pursuit's end (depth {len(moves)}); the footprint "
                    f"may be too small for step {g.dpsi:.6g} rad")
            for m in leg:
                x, y, psi = child_pose(x, y, psi, m, g.dpsi, g.chord, g.ds)
                sl, sr = next_since(m, sl, sr, lb)
                moves.append(m)
                sensed |= sensed_bits(x, y, psi, g.tx, g.ty, g.half_length, g.half_width, g.eps)
        if len(moves) > max_depth:
            raise PlanningError(f"no feasible path within depth {max_depth} moves "
                                f"(step {g.dpsi:.6g} rad, {n} targets)")
    return "".join("LSR"[m] for m in moves)
