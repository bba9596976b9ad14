"""Picture of a search result, like the paper's Figures 8 and 10: path, footprints where targets are sensed, targets."""

from __future__ import annotations

import io
import math
import os

from lrta_mav.fsutil import write_atomic
from lrta_mav.planner.result import SearchResult
from lrta_mav.planner.tree import replay_moves


def plot_result(result: SearchResult, path: str | os.PathLike[str], title: str | None = None) -> None:
    """Draw ``result`` to a PNG file at ``path`` (written atomically).

    The branch's nodes and the arcs between them, the footprint rectangle at every node where a
    target is first sensed, the targets (numbered in sensing order) and the start pose.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    scn = result.scenario
    rp = replay_moves(scn, result.moves)
    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    xs, ys = rp.poses[:, 0], rp.poses[:, 1]
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.5, label="path")
    ax.plot(xs, ys, ".", color="tab:blue", ms=3)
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
    ax.annotate("", xy=(x0 + 0.3 * scn.turn_radius * math.sin(p0), y0 + 0.3 * scn.turn_radius * math.cos(p0)),
                xytext=(x0, y0), arrowprops=dict(arrowstyle="->", color="k"))
    ax.plot(x0, y0, "ko", ms=5, label="start")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("East [turn radii]" if scn.turn_radius == 1 else "East")
    ax.set_ylabel("North [turn radii]" if scn.turn_radius == 1 else "North")
    status = "optimal" if result.converged else result.status
    ax.set_title(title or f"{result.algorithm}: {result.steps} moves, length {result.length:.3f} ({status})")
    ax.legend(loc="best", fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    write_atomic(path, buf.getvalue())
