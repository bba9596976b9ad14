"""PNG map of a planned mission in local metres (East/North of the start), with a scale bar.

Drawn with matplotlib's object API on an Agg canvas (no pyplot state, no display needed).
"""

from __future__ import annotations

import io
import math
import os
from typing import TYPE_CHECKING

from lrta_mav.fsutil import write_atomic
from lrta_mav.mapplot import footprint_corners_m, nice_length

if TYPE_CHECKING:
    from lrta_mav.mission.pipeline import PlannedMission


def render_map_png(pm: PlannedMission, dpi: int = 120) -> bytes:
    """The map as PNG bytes.

    Shows the footprint at every planned node (the swath, light) and where each target is first
    sensed (bold outline), the planned path, the mission's waypoints and legs (the legs on the
    planned path dashed, the lead-in and exit legs off it dotted), with track-following
    waypoints also the flight model's track, the targets with their margins, the start pose and
    a scale bar [m]. Every mark is in the legend, the margin's meaning included.
    """
    from matplotlib.artist import Artist
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrow, Patch, Polygon
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    fig = Figure(figsize=(8.0, 8.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    sensor = pm.mission.sensor
    for x, y, p in pm.poses_m:
        ax.add_patch(Polygon(footprint_corners_m(x, y, p, sensor.length_m, sensor.width_m), closed=True,
                             facecolor="gold", edgecolor="none", alpha=0.08))
    for d in pm.first_sensed_depth:
        x, y, p = pm.poses_m[d]
        ax.add_patch(Polygon(footprint_corners_m(x, y, p, sensor.length_m, sensor.width_m), closed=True,
                             facecolor="none", edgecolor="darkorange", lw=1.2))
    dense = pm.dense_path_m()
    ax.plot(dense[:, 0], dense[:, 1], color="crimson", lw=2.0)
    wps = pm.waypoints
    on_path = [i for i, w in enumerate(wps) if w.depth is not None]
    i0, i1 = (on_path[0], on_path[-1]) if on_path else (0, len(wps) - 1)
    seg = wps[i0:i1 + 1]
    ax.plot([w.x_m for w in seg], [w.y_m for w in seg], color="royalblue", lw=0.8, ls="--", marker="o", ms=3)
    for part in (wps[:i0 + 1], wps[i1:]):
        if len(part) > 1:
            ax.plot([w.x_m for w in part], [w.y_m for w in part], color="slategray", lw=0.8, ls=":",
                    marker="o", ms=2)
    placement = getattr(pm, "placement", None)
    if placement is not None and placement.track_poses.shape[0]:
        tp = placement.track_poses
        ax.plot(tp[:, 0], tp[:, 1], color="teal", lw=1.0)
    for k, (t, (tx, ty)) in enumerate(zip(pm.mission.targets, pm.targets_m, strict=True)):
        ax.plot(tx, ty, marker="*", ms=12, color="forestgreen", ls="none")
        ax.annotate(f"{t.name} ({pm.flown_coverage[k].margin_m:.0f} m)", (tx, ty), xytext=(5, 5),
                    textcoords="offset points", fontsize=8)
    x0, y0, p0 = pm.poses_m[0]
    r = pm.turn.radius_m
    ax.add_patch(FancyArrow(x0, y0, 0.4 * r * math.sin(p0), 0.4 * r * math.cos(p0), width=0.03 * r,
                            color="black"))
    tracked = placement is not None
    handles: list[Artist] = [
        Line2D([], [], color="crimson", lw=2.0, label=f"planned path {pm.length_m:.0f} m (R = {r:.0f} m)"),
        Line2D([], [], color="royalblue", lw=0.8, ls="--", marker="o", ms=3,
               label=(f"waypoints on the path ({len(seg)}), placed so the flown track follows it"
                      if tracked else f"mission legs on the path ({len(seg)} waypoints)")),
        Line2D([], [], color="slategray", lw=0.8, ls=":", marker="o", ms=2,
               label="lead-in and exit legs (off the planned path, not scored)"),
    ]
    if tracked:
        handles.append(Line2D([], [], color="teal", lw=1.0, label="flight-model track (start to last target)"))
    handles += [
        Patch(facecolor="gold", alpha=0.3, label="footprint at every tree node (swath)"),
        Patch(facecolor="none", edgecolor="darkorange", label="footprint where a target is first seen"),
        Line2D([], [], marker="*", ms=10, color="forestgreen", ls="none",
               label="target (margin: how far the footprint could shrink on every side and still see it)"),
        Line2D([], [], marker=">", ms=8, color="black", ls="none", label="start pose"),
    ]
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East of start [m]")
    ax.set_ylabel("North of start [m]")
    ax.grid(True, lw=0.3)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=1, fontsize=7.5,
              frameon=False)
    wind = pm.mission.wind
    wtxt = f", wind {wind.speed_m_s:g} m/s from {wind.from_deg:g} deg" if wind.speed_m_s > 0 else ""
    ax.set_title(f"{pm.mission.name}: R = {r:.0f} m, footprint {sensor.length_m:.0f} x "
                 f"{sensor.width_m:.0f} m{wtxt}, order {' '.join(pm.mission.targets[i].name for i in pm.order)}",
                 fontsize=9)
    ax.autoscale_view()
    xmin, xmax = ax.get_xlim()
    bar = nice_length(xmax - xmin)
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, f"{bar:g} m", loc="lower right", pad=0.5,
                                  frameon=True, size_vertical=(xmax - xmin) / 200.0))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return buf.getvalue()


def write_map_png(path: str | os.PathLike[str], pm: PlannedMission) -> None:
    """Render the map and write it atomically."""
    write_atomic(path, render_map_png(pm))
