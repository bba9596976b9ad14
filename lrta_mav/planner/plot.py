"""Picture of a search result, like the paper's Figures 8 and 10: path, first-sensing footprints, targets.

Everything drawn is in the legend: the ground track (sampled between nodes with
:func:`lrta_mav.planner.tree.ground_track`, so a turn in wind shows as the trochoid it is), the tree's
nodes, the footprint at each node where a target is first sensed (at the air heading), the targets
(numbered in sensing order), the start pose and, in wind, the wind's direction.
"""

from __future__ import annotations

import io
import math
import os

from lrta_mav.fsutil import write_atomic
from lrta_mav.planner.result import SearchResult
from lrta_mav.planner.tree import ground_track, replay_moves


def plot_result(result: SearchResult, path: str | os.PathLike[str], title: str | None = None) -> None:
    """Draw ``result`` to a PNG file at ``path`` (written atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Polygon

    scn = result.scenario
    rp = replay_moves(scn, result.moves)
    track = ground_track(scn, result.moves, samples_per_move=8)
    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    ax.plot(track[:, 0], track[:, 1], "-", color="tab:blue", lw=1.5)
    ax.plot(rp.poses[:, 0], rp.poses[:, 1], ".", color="tab:blue", ms=3)
    hl, hw = scn.footprint.length / 2, scn.footprint.width / 2
    first_nodes = sorted({d for d in rp.first_sensed_depth if d is not None})
    for d in first_nodes:
        x, y, psi = rp.poses[d]
        s, c = math.sin(psi), math.cos(psi)
        corners = [(x + a * s + b * c, y + a * c - b * s) for a, b in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))]
        ax.add_patch(Polygon(corners, closed=True, fill=True, alpha=0.18, color="tab:orange"))
        ax.add_patch(Polygon(corners, closed=True, fill=False, lw=1.0, color="tab:orange"))
    for rank, i in enumerate(result.order):
        tx, ty = scn.targets[i]
        ax.plot(tx, ty, "x", color="tab:red", ms=9, mew=2)
        ax.annotate(f"T{i} (#{rank + 1})", (tx, ty), textcoords="offset points", xytext=(6, 6), fontsize=8)
    x0, y0, p0 = rp.poses[0]
    r = scn.turn_radius
    ax.annotate("", xy=(x0 + 0.3 * r * math.sin(p0), y0 + 0.3 * r * math.cos(p0)), xytext=(x0, y0),
                arrowprops=dict(arrowstyle="->", color="k"))
    ax.plot(x0, y0, "ko", ms=5)
    handles = [
        Line2D([], [], color="tab:blue", lw=1.5, label=f"ground track ({result.steps} moves of {scn.ds:.3g})"),
        Line2D([], [], color="tab:blue", ls="", marker=".", ms=5, label="tree nodes"),
        Patch(facecolor="tab:orange", edgecolor="tab:orange", alpha=0.4,
              label=f"footprint {scn.footprint.length:.3g} x {scn.footprint.width:.3g} where a target is first sensed"),
        Line2D([], [], color="tab:red", ls="", marker="x", ms=8, mew=2, label="target T<i> (#<order sensed>)"),
        Line2D([], [], color="k", ls="", marker="o", ms=5, label="start (arrow: heading)"),
    ]
    if scn.wind != (0.0, 0.0):
        xs, ys = track[:, 0], track[:, 1]
        span = max(float(xs.max() - xs.min()), float(ys.max() - ys.min()), r)
        bx, by = float(xs.min()), float(ys.max())
        ux, uy = scn.wind[0] / scn.wind_speed, scn.wind[1] / scn.wind_speed
        ax.annotate("", xy=(bx + 0.15 * span * ux, by + 0.15 * span * uy), xytext=(bx, by),
                    arrowprops=dict(arrowstyle="-|>", color="tab:green", lw=2))
        handles.append(Line2D([], [], color="tab:green", lw=2,
                              label=f"wind, blowing to (|w| = {scn.wind_speed:.2f} x airspeed)"))
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    unit = "turn radii" if r == 1 else "length units"
    ax.set_xlabel(f"East [{unit}]")
    ax.set_ylabel(f"North [{unit}]")
    status = "optimal" if result.converged else result.status
    ax.set_title(title or f"{result.algorithm}: {result.steps} moves, length {result.length:.3f} ({status})")
    ax.legend(handles=handles, loc="best", fontsize=7)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    write_atomic(path, buf.getvalue())
