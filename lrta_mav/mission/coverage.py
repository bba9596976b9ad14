"""Does the mission as flown still bring every target into the footprint, and by how much?

The flown path is modelled as the straight legs between consecutive waypoints, flown with the
leg's bearing as heading, sampled every ``sample_m`` metres. The sensing test is the planner's
own :func:`lrta_mav.planner.tree.sensed_bits` (never a copy of it). A target's *margin* is the
largest ``m`` such that the target is still sensed with a footprint shrunk by ``m`` on every
side (``length - 2m`` by ``width - 2m``) at some sample: positive = seen with room to spare,
negative = missed by ``-m`` (the footprint would have to grow by that much). It is found by
bisection on ``m``, each step calling ``sensed_bits``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lrta_mav.planner.tree import SENSE_EPS, sensed_bits


@dataclass(frozen=True)
class TargetCoverage:
    """Coverage of one target.

    Attributes
    ----------
    margin_m : float
        Margin [m] (module docstring); negative when missed.
    first_seen_along_m : float or None
        Distance along the sampled path where the target first enters the footprint [m].
    seen_from : tuple of (x_m, y_m, heading_rad) or None
        The pose with the largest margin.
    """

    margin_m: float
    first_seen_along_m: float | None
    seen_from: tuple[float, float, float] | None

    @property
    def seen(self) -> bool:
        return self.first_seen_along_m is not None


def sample_legs(xy: Sequence[tuple[float, float]], sample_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Poses along a polyline flown leg by leg.

    Returns
    -------
    poses : numpy.ndarray, shape (n, 3)
        ``x, y`` [m] and heading [rad, clockwise from North] = the leg's bearing; every
        waypoint appears twice (end of one leg, start of the next, with both headings).
    along_m : numpy.ndarray, shape (n,)
        Distance from the first point [m].
    """
    rows: list[tuple[float, float, float]] = []
    along: list[float] = []
    s0 = 0.0
    for (x0, y0), (x1, y1) in zip(xy[:-1], xy[1:], strict=True):
        length = math.hypot(x1 - x0, y1 - y0)
        if length <= 0.0:
            continue
        psi = math.atan2(x1 - x0, y1 - y0)
        n = max(1, math.ceil(length / sample_m))
        for j in range(n + 1):
            f = j / n
            rows.append((x0 + f * (x1 - x0), y0 + f * (y1 - y0), psi))
            along.append(s0 + f * length)
        s0 += length
    return np.array(rows, dtype=np.float64).reshape(-1, 3), np.array(along, dtype=np.float64)


def _sensed_any(poses: np.ndarray, tx: np.ndarray, ty: np.ndarray, half_l: float, half_w: float,
                eps: float) -> int:
    for x, y, psi in poses:
        if sensed_bits(float(x), float(y), float(psi), tx, ty, half_l, half_w, eps):
            return 1
    return 0


def target_coverage(poses: np.ndarray, along_m: np.ndarray | None, target_xy: tuple[float, float],
                    length_m: float, width_m: float, turn_radius_m: float,
                    tolerance_m: float = 0.01) -> TargetCoverage:
    """Coverage of one target from a set of poses (module docstring).

    Parameters
    ----------
    poses : numpy.ndarray, shape (n, 3)
        Poses ``x, y`` [m], heading [rad].
    along_m : numpy.ndarray or None
        Distance along the path of each pose [m] (for ``first_seen_along_m``); ``None`` uses
        the pose index.
    target_xy : (float, float)
        Target East/North [m].
    length_m, width_m : float
        Footprint [m].
    turn_radius_m : float
        Scales the sensing tolerance ``eps = 1e-9 R`` as in the planner.
    tolerance_m : float
        Bisection resolution of the margin [m].
    """
    tx = np.array([target_xy[0]])
    ty = np.array([target_xy[1]])
    hl, hw = length_m / 2.0, width_m / 2.0
    eps = SENSE_EPS * turn_radius_m
    first: float | None = None
    for i, (x, y, psi) in enumerate(poses):
        if sensed_bits(float(x), float(y), float(psi), tx, ty, hl, hw, eps):
            first = float(along_m[i]) if along_m is not None else float(i)
            break
    # only poses within reach of the grown footprint can matter
    lo, hi = -(hl + hw), min(hl, hw)
    reach = math.hypot(hl - lo, hw - lo)
    d = np.hypot(poses[:, 0] - tx[0], poses[:, 1] - ty[0])
    near = poses[d <= reach + 1e-6]
    if near.shape[0] == 0 or not _sensed_any(near, tx, ty, hl - lo, hw - lo, eps):
        return TargetCoverage(lo, first, None)
    if _sensed_any(near, tx, ty, hl - hi, hw - hi, eps):
        lo = hi
    while hi - lo > tolerance_m:
        mid = 0.5 * (lo + hi)
        if _sensed_any(near, tx, ty, hl - mid, hw - mid, eps):
            lo = mid
        else:
            hi = mid
    best = None
    for x, y, psi in near:
        if sensed_bits(float(x), float(y), float(psi), tx, ty, hl - lo, hw - lo, eps):
            best = (float(x), float(y), float(psi))
            break
    return TargetCoverage(lo, first, best)
