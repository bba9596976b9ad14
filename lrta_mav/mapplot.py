"""Drawing helpers shared by the plan map and the replay plot (plain numbers in, no stage imports).

* :func:`footprint_corners_m`: the footprint rectangle at a pose, as a closed ring [m] (maps, GeoJSON).
* :func:`nice_length`: a round scale-bar length [m].

The plan map itself is :mod:`lrta_mav.mission.planmap` (it draws a planned mission); the replay
plot is :mod:`lrta_mav.replay.report`.
"""

from __future__ import annotations

import math


def footprint_corners_m(x_m: float, y_m: float, heading_rad: float, length_m: float, width_m: float
                        ) -> list[tuple[float, float]]:
    """Corners of the footprint at a pose, closed ring (5 points) [m].

    ``length_m`` along the heading (clockwise from North), ``width_m`` across it, centred on
    ``(x_m, y_m)`` East/North.
    """
    ax, ay = math.sin(heading_rad), math.cos(heading_rad)  # along the heading
    cx, cy = math.cos(heading_rad), -math.sin(heading_rad)  # to the right
    hl, hw = length_m / 2.0, width_m / 2.0
    ring = [(x_m + sa * hl * ax + sc * hw * cx, y_m + sa * hl * ay + sc * hw * cy)
            for sa, sc in ((1, -1), (1, 1), (-1, 1), (-1, -1))]
    return ring + [ring[0]]


def nice_length(span_m: float) -> float:
    """A round scale-bar length near a fifth of ``span_m`` [m]."""
    raw = max(span_m / 5.0, 1e-3)
    mag = 10 ** math.floor(math.log10(raw))
    for k in (5, 2, 1):
        if k * mag <= raw:
            return k * mag
    return mag
