"""A wind known only roughly: fly the planned mission in the flight model across the wind's range.

A mission file's ``wind:`` may give ``direction_margin_deg`` and ``speed_margin_m_s``: the wind may
blow from anywhere within ``from_deg +- direction_margin_deg`` at ``speed_m_s +-
speed_margin_m_s``. The plan is made for the nominal wind as usual; then its waypoints are flown in
the flight model at every wind of :func:`range_winds` and every target's margin is scored inside
the planned window (start waypoint to the last path waypoint). The planner
(:mod:`lrta_mav.mission.pipeline`) treats a target missed, or seen with less than the model margin
floor, in any of these winds like one the nominal flight misses: it plans again with the footprint
shrunk by what was lacking. What is still missed after the retries is said in the notes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from lrta_mav.geo import LocalFrame
from lrta_mav.items import MissionItem
from lrta_mav.mission.coverage import target_coverage
from lrta_mav.mission.schema import MissionWind
from lrta_mav.sim.config import SimConfig, Wind

#: Largest spacing of the directions flown across the direction margin [deg].
DIRECTION_STEP_DEG = 15.0


@dataclass(frozen=True)
class WindCase:
    """One flight of the range.

    Attributes
    ----------
    speed_m_s, from_deg : float
        The wind flown [m/s; deg it blows FROM, clockwise from North].
    margins_m : tuple of float
        Each target's margin in the planned window [m] (negative: missed by that much), in the
        mission's target order.
    """

    speed_m_s: float
    from_deg: float
    margins_m: tuple[float, ...]

    @property
    def smallest_margin_m(self) -> float:
        return min(self.margins_m)


def has_range(wind: MissionWind) -> bool:
    """Does the mission's wind come with a margin to check?"""
    return wind.direction_margin_deg > 0.0 or wind.speed_margin_m_s > 0.0


def direction_margin_deg(wind: MissionWind) -> float:
    """Degrees either side of ``from_deg`` the range covers: the file's margin (at most 180), or
    180 when the nominal speed is 0 (still air has no direction, so it is unknown)."""
    return 180.0 if wind.speed_m_s <= 0.0 else min(wind.direction_margin_deg, 180.0)


def range_winds(wind: MissionWind) -> tuple[tuple[float, float], ...]:
    """The winds flown for ``wind``'s margins: ``(speed_m_s, from_deg)``, the nominal wind left out.

    Speeds ``speed - margin`` (at least 0), ``speed`` and ``speed + margin``; directions across
    ``from_deg +- direction_margin_deg`` at most :data:`DIRECTION_STEP_DEG` apart, both ends
    included. With a nominal speed of 0 the direction is unknown: every 15 deg round the compass.
    A speed of 0 is flown once (it has no direction).
    """
    if not has_range(wind):
        return ()
    s, d = wind.speed_m_s, wind.from_deg
    margin = direction_margin_deg(wind)
    n = max(1, math.ceil(margin / DIRECTION_STEP_DEG - 1e-9)) if margin > 0.0 else 0
    dirs: list[float] = []
    for k in range(-n, n + 1):
        a = round((d + (k * margin / n if n else 0.0)) % 360.0, 6)
        if all(abs(math.remainder(a - b, 360.0)) > 1e-6 for b in dirs):
            dirs.append(a)
    speeds = sorted({max(0.0, s - wind.speed_margin_m_s), s, s + wind.speed_margin_m_s})
    out: list[tuple[float, float]] = []
    for v in speeds:
        for a in ([0.0] if v <= 0.0 else dirs):
            if abs(v - s) < 1e-9 and abs(math.remainder(a - d, 360.0)) < 1e-6:
                continue  # the nominal flight, flown by the placement already
            out.append((v, a))
    return tuple(out)


def fly_range(items: Sequence[MissionItem], config: SimConfig, frame: LocalFrame, window: tuple[int, int],
              targets_m: Sequence[tuple[float, float]], length_m: float, width_m: float, radius_m: float,
              winds: Sequence[tuple[float, float]]) -> tuple[WindCase, ...]:
    """Fly ``items`` in the flight model at each of ``winds`` and score the targets.

    Parameters
    ----------
    items : sequence of MissionItem
        The planned mission (as uploaded).
    config : SimConfig
        The flight model as the placement flew it (its wind is replaced per flight).
    frame : LocalFrame
        The plan's tangent plane (targets and the window's poses in its metres).
    window : (int, int)
        Seqs of the start waypoint and of the last path waypoint: the planned window.
    targets_m : sequence of (x_m, y_m)
        Targets, East/North [m].
    length_m, width_m : float
        Footprint [m].
    radius_m : float
        Turn radius [m] (scales the sensing tolerance, as in the planner).
    winds : sequence of (speed_m_s, from_deg)
        The winds to fly (:func:`range_winds`).
    """
    from lrta_mav.mission.placement import window_poses
    from lrta_mav.sim.run import simulate

    cases: list[WindCase] = []
    for speed, from_deg in winds:
        log = simulate(items, replace(config, wind=Wind(speed, from_deg)), source="wind range")
        hx, hy = frame.to_local(log.home.lat_deg, log.home.lon_deg)
        poses = window_poses(log, window[0], window[1], (float(hx), float(hy)))  # empty: every target missed
        margins = tuple(float(target_coverage(poses, None, t, length_m, width_m, radius_m).margin_m)
                        for t in targets_m)
        cases.append(WindCase(speed, from_deg, margins))
    return tuple(cases)


def describe(wind: MissionWind, cases: Sequence[WindCase], names: Sequence[str]) -> str:
    """One line on the range's flights: how many, the worst target and wind."""
    if not cases:
        return ""
    worst = min(cases, key=lambda c: c.smallest_margin_m)
    i = int(np.argmin(worst.margins_m))
    missed = sorted({names[k] for c in cases for k, m in enumerate(c.margins_m) if m < 0.0})
    head = (f"wind range {wind.speed_m_s:g} +- {wind.speed_margin_m_s:g} m/s from {wind.from_deg:g} +- "
            f"{direction_margin_deg(wind):g} deg: {len(cases)} more flight-model "
            f"flights")
    if missed:
        return (f"{head}; {', '.join(missed)} missed in some (worst {names[i]} by {-worst.margins_m[i]:.1f} m at "
                f"{worst.speed_m_s:g} m/s from {worst.from_deg:g} deg)")
    return (f"{head}, every target seen in each; smallest margin {worst.margins_m[i]:+.1f} m ({names[i]} at "
            f"{worst.speed_m_s:g} m/s from {worst.from_deg:g} deg)")
