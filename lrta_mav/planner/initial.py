"""The initial feasible path: the paper's idea, as a branch of the same tree.

Steer toward the nearest unsensed target; once it is sensed, toward the nearest of the rest,
and so on (the paper seeds its search with a potential-field planner doing the same). Each move
is a tree primitive allowed by the look-back rule, so the result is a branch of the searched tree
and its depth bounds the search (the depth limit ``D`` is the initial path's depth, so ``k* <= D``).

Steering: turn toward the target unless it lies inside the turn circle on that side (turning
would orbit it), in which case go straight until it does not. In wind, the same rule in the air
mass's frame, aimed at the point where the drifting target would be met flying straight (in that
frame the turn circles stay circles and the target moves with ``-w``). When pursuit fails to sense
a target within a move budget (large steps can jump over a small footprint; strong wind can keep
it out of reach of the simple rule), an exact IDA* leg for that target alone is searched from the
current node. If that fails too within the stated depth, :class:`lrta_mav.errors.PlanningError`
says which target and which depth.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

from lrta_mav.errors import PlanningError
from lrta_mav.planner.scenario import MAX_TREE_DEPTH, Scenario
from lrta_mav.planner.tree import (
    MOVE_L,
    MOVE_R,
    MOVE_S,
    child_pose,
    decode_moves,
    next_since,
    sense,
    tree_params,
    turn_allowed,
)

if TYPE_CHECKING:
    from lrta_mav.planner.clock import SearchClock
    from lrta_mav.planner.kernels import Kernels

#: Node visits the exact fallback leg may spend (beyond them the leg counts as not found).
LEG_VISITS = 20_000_000


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def intercept(dx: float, dy: float, wx: float, wy: float) -> tuple[float, float]:
    """Offset, in the air mass's frame, of the point where a target at ground offset ``(dx, dy)`` is met.

    The target moves with ``-w`` per unit of air distance flown (``w`` the wind over airspeed); flying
    straight at unit air speed, the meeting time ``tau`` solves ``|d - tau w| = tau``. Returns
    ``d - tau w``.
    """
    w2 = wx * wx + wy * wy
    dw = dx * wx + dy * wy
    d2 = dx * dx + dy * dy
    a = 1.0 - w2
    tau = (-dw + math.sqrt(dw * dw + a * d2)) / a
    return dx - tau * wx, dy - tau * wy


def pursuit_move(x: float, y: float, psi: float, tx: float, ty: float, turn_radius: float,
                 dpsi: float, sl: int, sr: int, lookback: int, wind: tuple[float, float] = (0.0, 0.0)) -> int:
    """The move that steers toward ``(tx, ty)``: a turn toward it, or straight."""
    dx, dy = tx - x, ty - y
    if wind != (0.0, 0.0):
        dx, dy = intercept(dx, dy, wind[0], wind[1])
    bearing = math.atan2(dx, dy)  # clockwise from North
    err = _wrap(bearing - psi)
    if abs(err) <= dpsi / 2:
        return MOVE_S
    move = MOVE_R if err > 0 else MOVE_L
    side = 1.0 if move == MOVE_R else -1.0
    if wind == (0.0, 0.0):
        cx = x + side * turn_radius * math.cos(psi)
        cy = y - side * turn_radius * math.sin(psi)
        inside = math.hypot(tx - cx, ty - cy) < turn_radius
    else:  # the turn circle about the vehicle, in the air mass's frame
        inside = math.hypot(dx - side * turn_radius * math.cos(psi), dy + side * turn_radius * math.sin(psi)) \
            < turn_radius
    if inside:
        return MOVE_S  # inside the turn circle: turning would circle it; open the distance first
    if not turn_allowed(move, sl, sr, lookback):
        return MOVE_S
    return move


def _exact_leg(scenario: Scenario, prefix: list[int], target: int, max_moves: int, kernels: Kernels | None,
               clock: SearchClock | None) -> list[int] | None:
    """Fewest moves, after ``prefix``, that sense ``target`` (``None`` if none within ``max_moves``)."""
    from lrta_mav.planner.exact import ida_compiled, ida_reference
    from lrta_mav.planner.heuristics import prepare
    from lrta_mav.planner.kernels.records import NodeState

    sub = Scenario(targets=(scenario.targets[target],), start=scenario.start, step=scenario.step,
                   footprint=scenario.footprint, turn_radius=scenario.turn_radius,
                   lookback=scenario.effective_lookback, wind=scenario.wind)
    t = tree_params(sub)
    hd = prepare(sub, "reach")
    x, y, psi = sub.start.x, sub.start.y, sub.start.heading
    sl = sr = t.lookback
    for m in prefix:
        x, y, psi = child_pose(x, y, psi, m, t)
        sl, sr = next_since(m, sl, sr, t.lookback)
    sensed = sense(t, x, y, math.sin(psi), math.cos(psi))
    if sensed:
        return []
    root = NodeState(x, y, psi, int(sensed), sl, sr)
    leg_clock = None
    if clock is not None:  # the leg obeys the time limits, not the search's node or trial budgets
        from lrta_mav.planner.clock import SearchClock

        leg_clock = SearchClock(dataclasses.replace(clock.limits, node_visits=None, trials=None), clock.t0)
    if kernels is not None:
        out = ida_compiled(kernels, t, hd, root, max_moves + 1, leg_clock, max_visits=LEG_VISITS)
    else:
        out = ida_reference(t, hd, root, max_moves + 1, leg_clock, max_visits=LEG_VISITS)
    if out.moves is None and out.status != "converged" and out.status != "stopped:node_visits":
        raise PlanningError(f"no feasible path found before the search was stopped ({out.status}): the exact "
                            f"leg to target {target} was still being searched")
    return out.moves


def initial_path(scenario: Scenario, max_depth: int | None = None, kernels: Kernels | None = None,
                 clock: SearchClock | None = None, engine: str = "compiled") -> str:
    """A feasible branch (move string) that senses every target.

    Parameters
    ----------
    scenario : Scenario
        The problem.
    max_depth : int, optional
        Give up beyond this many moves (default: generous, from the scenario's extent, at most
        :data:`~lrta_mav.planner.scenario.MAX_TREE_DEPTH`).
    kernels : Kernels, optional
        Compiled kernels for the exact fallback leg (default: :func:`lrta_mav.planner.kernels.load`'s,
        loaded only when a leg is needed).
    clock : SearchClock, optional
        Limits the exact fallback leg obeys.
    engine : {"compiled", "python"}
        ``python``: the exact leg by the plain-Python IDA* (the reference engine's; same result).

    Raises
    ------
    PlanningError
        No feasible branch was found within the stated depth (names the target), or the clock
        stopped the exact leg before it found one.
    """
    t = tree_params(scenario)
    n = scenario.n_targets
    all_bits = (1 << n) - 1
    r = scenario.turn_radius
    wind = scenario.wind
    slow = 1.0 - scenario.wind_speed  # slowest ground speed over airspeed
    x, y, psi = scenario.start.x, scenario.start.y, scenario.start.heading
    lb = t.lookback
    sl, sr = lb, lb
    sensed = sense(t, x, y, math.sin(psi), math.cos(psi))
    moves: list[int] = []
    span = max(math.hypot(tx - x, ty - y) for tx, ty in scenario.targets)
    for a in range(n):
        for b in range(n):
            span = max(span, math.hypot(t.tx[a] - t.tx[b], t.ty[a] - t.ty[b]))
    if max_depth is None:
        # per target: the pursuit budget plus an exact leg, each bounded below; this is a safeguard
        per_target = int(math.ceil((2.0 * span + 6.0 * math.pi * r + 2.0 * t.ds) / (t.ds * slow))) + 18
        max_depth = min((n + 1) * per_target, MAX_TREE_DEPTH)
    while sensed != all_bits:
        # nearest unsensed target
        best_i, best_d = -1, math.inf
        for i in range(n):
            if not (sensed >> i) & 1:
                d = math.hypot(t.tx[i] - x, t.ty[i] - y)
                if d < best_d:
                    best_i, best_d = i, d
        budget = int(math.ceil((best_d + 4.0 * math.pi * r) / (t.ds * slow))) + 10
        got = False
        for _ in range(budget):
            m = pursuit_move(x, y, psi, t.tx[best_i], t.ty[best_i], r, t.dpsi, sl, sr, lb, wind)
            x, y, psi = child_pose(x, y, psi, m, t)
            sl, sr = next_since(m, sl, sr, lb)
            moves.append(m)
            sensed |= sense(t, x, y, math.sin(psi), math.cos(psi))
            if (sensed >> best_i) & 1:
                got = True
                break
            if len(moves) > max_depth:
                break
        if not got:
            # pursuit failed (it can jump over a small footprint): search the leg exactly from here
            leg_depth = int(math.ceil((best_d + 2.0 * math.pi * r + 2 * t.ds) / (t.ds * slow))) + 8
            if kernels is None and engine == "compiled":
                from lrta_mav.planner.kernels import load

                kernels = load()
            leg = _exact_leg(scenario, moves, best_i, leg_depth, kernels, clock)
            if leg is None:
                raise PlanningError(
                    f"no feasible path: target {best_i} ({t.tx[best_i]:.6g}, {t.ty[best_i]:.6g}) could not be "
                    f"sensed within {leg_depth} moves of pursuit's end (depth {len(moves)}); the footprint "
                    f"may be too small for step {t.dpsi:.6g} rad")
            for m in leg:
                x, y, psi = child_pose(x, y, psi, m, t)
                sl, sr = next_since(m, sl, sr, lb)
                moves.append(m)
                sensed |= sense(t, x, y, math.sin(psi), math.cos(psi))
        if len(moves) > max_depth:
            raise PlanningError(f"no feasible path within depth {max_depth} moves "
                                f"(step {t.dpsi:.6g} rad, {n} targets)")
    return decode_moves(moves)
