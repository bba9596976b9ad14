"""Random scenarios of the paper's protocol (Section IV), drawn exactly as the conformance set draws them.

World: start position and targets uniform in a ``2 R_t x 2 R_t`` square centred on the origin,
heading uniform in ``[0, 2 pi)``. One :func:`numpy.random.default_rng` per scenario, seeded with
the scenario's own seed, draws in this order: start ``x``, ``y``; heading; then the targets row by
row (``x0, y0, x1, y1, ...``). Scenario ``i`` of a sweep with base seed ``S`` uses seed ``S + i``
whatever the step size, so every step size of a series sees the same scenarios (a paired
comparison, as the paper's "set of 2000 target scenarios").
"""

from __future__ import annotations

import math

import numpy as np

from lrta_mav.planner.scenario import (
    PAPER_FOOTPRINT_LENGTH,
    PAPER_FOOTPRINT_WIDTH,
    Footprint,
    Pose,
    Scenario,
    default_lookback,
)

#: Half side of the paper's square world [R_t]: positions are uniform in [-1, 1]^2.
WORLD_HALF_SIDE = 1.0


def paper_scenario(seed: int, n_targets: int, step_rad: float, *, lookback: int | None = None,
                   footprint: Footprint | None = None, turn_radius: float = 1.0,
                   wind: tuple[float, float] = (0.0, 0.0)) -> Scenario:
    """One random scenario of the paper's protocol.

    Parameters
    ----------
    seed : int
        Seed of this scenario's own random generator (``numpy.random.default_rng``).
    n_targets : int
        Number of targets, 1 to 16.
    step_rad : float
        Heading change per primitive ``dpsi`` [rad].
    lookback : int, optional
        Look-back ``n``; default :func:`~lrta_mav.planner.scenario.default_lookback` of the step
        (written explicitly into the scenario, as the conformance set does).
    footprint : Footprint, optional
        Sensor footprint [length units]; default the paper's ``1.2 x 0.5 R_t`` scaled by
        ``turn_radius``.
    turn_radius : float
        ``R_t`` [length units]; the world and the default footprint scale with it.
    wind : (float, float)
        Wind over airspeed, East and North (not drawn: the same seed gives the same geometry).

    Returns
    -------
    Scenario
        The scenario (positions in the unit of ``turn_radius``).

    Raises
    ------
    ValueError
        ``n_targets`` outside 1..16 or ``seed`` negative.
    """
    if not 1 <= n_targets <= 16:
        raise ValueError(f"n_targets must be in 1..16 (got {n_targets!r})")
    if seed < 0:
        raise ValueError(f"seed must be >= 0 (got {seed!r})")
    rng = np.random.default_rng(seed)
    half = WORLD_HALF_SIDE * turn_radius
    x, y = rng.uniform(-half, half, size=2)
    heading = rng.uniform(0.0, 2.0 * math.pi)
    targets = rng.uniform(-half, half, size=(n_targets, 2))
    if footprint is None:
        footprint = Footprint(PAPER_FOOTPRINT_LENGTH * turn_radius, PAPER_FOOTPRINT_WIDTH * turn_radius)
    return Scenario(
        targets=tuple((float(tx), float(ty)) for tx, ty in targets),
        start=Pose(float(x), float(y), float(heading)),
        step=float(step_rad),
        footprint=footprint,
        turn_radius=float(turn_radius),
        lookback=default_lookback(step_rad) if lookback is None else int(lookback),
        wind=(float(wind[0]), float(wind[1])),
    )


def scenario_seed(base_seed: int, index: int) -> int:
    """Seed of scenario ``index`` (0-based) of a sweep with base seed ``base_seed``: ``base_seed + index``."""
    return base_seed + index


def scenario_id(n_targets: int, seed: int) -> str:
    """Stable name of a scenario (independent of the step size): ``N3_s1000``."""
    return f"N{n_targets}_s{seed}"
