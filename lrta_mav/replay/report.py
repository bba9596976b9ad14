"""Terminal table and PNG map of a :class:`~lrta_mav.replay.analysis.ReplayReport`."""

from __future__ import annotations

import io
import os

import numpy as np

from lrta_mav.fsutil import write_atomic
from lrta_mav.replay.analysis import PathWindow, ReplayReport
from lrta_mav.replay.plan import ReplayPlan
from lrta_mav.telemetry.tlog import Track


def _f(v: float | None, fmt: str = "{:.1f}") -> str:
    return "-" if v is None or not np.isfinite(v) else fmt.format(v)


def window_text(w: PathWindow) -> str:
    """One line saying over which part of the flight cross-track and flown length were measured."""
    def wp(seq: int | None, role: str | None) -> str:
        return "?" if seq is None else f"seq {seq}" + (f" ({role})" if role else "")

    if w.method == "none":
        return "none (no planned path waypoints with a mission seq, or no position samples)"
    span = f"{_f(w.start_s)}-{_f(w.end_s)} s" if w.start_s is not None else "no sample"
    if w.method == "closest approach":
        return (f"closest approach to the path's start and end, {span} (no MISSION_CURRENT or "
                "MISSION_ITEM_REACHED in the log)")
    end = "reached" if w.complete else "not reached"
    return (f"path from {wp(w.from_seq, w.from_role)} reached to {wp(w.to_seq, w.to_role)} {end}, {span}; "
            f"leg flown from {w.method}")


def format_report(rep: ReplayReport) -> str:
    """The replay as plain text lines for a terminal."""
    out = [f"replay of {rep.log} against {rep.plan_kind} '{rep.plan_name}'",
           f"  {rep.n_samples} position samples over {rep.duration_s:.1f} s"]
    for w in rep.warnings:
        out.append(f"  warning: {w}")
    if rep.targets:
        out.append(f"targets: {rep.targets_seen} of {len(rep.targets)} seen inside the planned window "
                   "(start waypoint to last path waypoint)")
        out.append(f"  {'target':<12} {'seen':<5} {'first seen s':>12} {'inside s':>9} {'margin m':>9} "
                   f"{'closest m':>10}  outside the window")
        for t in rep.targets:
            outside = ("seen, margin " + _f(t.margin_outside_m, "{:+.1f}") + " m" if t.seen_outside
                       else "-" if t.margin_outside_m is None else "not seen")
            out.append(f"  {t.name:<12} {'yes' if t.seen else 'NO':<5} {_f(t.first_seen_s):>12} "
                       f"{t.time_inside_s:>9.1f} {_f(t.margin_m, '{:+.1f}'):>9} {t.closest_m:>10.1f}  {outside}")
    else:
        out.append("targets: none in this plan (a .waypoints file): track against the legs only")
    out.append(f"cross-track to the planned path ({rep.window_samples} samples): RMS {_f(rep.xtrack_rms_m)} m, "
               f"p95 {_f(rep.xtrack_p95_m)} m, max {_f(rep.xtrack_max_m)} m"
               + ("  [log and plan do not match: see warning]" if rep.plan_mismatch else ""))
    out.append(f"  window: {window_text(rep.window)}")
    out.append(f"length: flown {_f(rep.flown_length_m, '{:.0f}')} m, planned {_f(rep.planned_length_m, '{:.0f}')} m")
    n_r = sum(1 for w in rep.waypoints if w.status == "reached")
    n_s = [w for w in rep.waypoints if w.status == "skipped"]
    n_n = [w for w in rep.waypoints if w.status == "not reached"]
    line = f"waypoints: {n_r} of {len(rep.waypoints)} reached"
    dists = [w.reached_dist_m for w in rep.waypoints if w.reached_dist_m is not None]
    if dists:
        line += f" (reported up to {max(dists):.0f} m before/beside the waypoint)"
    if n_s:
        line += f", skipped: {', '.join(str(w.seq) for w in n_s)}"
    if n_n:
        line += f", not reached: {', '.join(str(w.seq) for w in n_n)}"
    out.append(line)
    out.append(f"max roll {_f(rep.max_roll_deg)} deg in the planned window (before it {_f(rep.max_roll_before_deg)}, "
               f"after it {_f(rep.max_roll_after_deg)}; {_f(rep.max_roll_whole_flight_deg)} deg over the whole log); "
               f"MISSION_CURRENT went backwards {rep.mission_current_backwards} time(s)")
    we = rep.wind
    est = ("not estimated (no WIND messages and no turn to fit)" if we is None else
           f"{we.speed_m_s:.1f} m/s from {we.from_deg:.0f} deg ({we.method}, {we.samples} samples)")
    planned = ("" if rep.planned_wind is None else
               f"; planned {rep.planned_wind[0]:g} m/s from {rep.planned_wind[1]:g} deg")
    out.append(f"wind: {est}{planned}")
    if not rep.achieved:
        out.append("MISSION NOT ACHIEVED: " + ("targets missed inside the planned window"
                                                if rep.targets and rep.targets_seen < len(rep.targets)
                                                else "path waypoints not reached"))
    return "\n".join(out)


def render_plot_png(rep: ReplayReport, track: Track, plan: ReplayPlan) -> bytes:
    """PNG of the flown track over the planned path, waypoints and targets (metres, North up).

    Shows the footprint where each target was first seen inside the planned window (or, for a
    missed target, at its closest approach), the part of the track inside the planned window,
    a legend for every mark and a scale bar.
    """
    from matplotlib.artist import Artist
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Polygon
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    from lrta_mav.mapplot import footprint_corners_m, nice_length
    from lrta_mav.telemetry.resample import local_track

    lt = local_track(track, plan.frame)
    x, y, psi, t = lt.x_m, lt.y_m, lt.heading_rad, lt.t_s
    fig = Figure(figsize=(8.0, 8.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(plan.path_xy_m[:, 0], plan.path_xy_m[:, 1], "-", color="0.4", lw=2)
    ax.plot([w.x_m for w in plan.waypoints], [w.y_m for w in plan.waypoints], "s", ms=3, color="0.4")
    ax.plot(x, y, "-", color="tab:blue", lw=0.8, alpha=0.6)
    win = rep.window
    if win.start_s is not None and win.end_s is not None:
        sel = (t >= win.start_s) & (t <= win.end_s)
        ax.plot(np.where(sel, x, np.nan), np.where(sel, y, np.nan), "-", color="tab:blue", lw=1.8)
    have_fp = bool(plan.footprint_length_m and plan.footprint_width_m)
    for tg, r in zip(plan.targets, rep.targets, strict=False):
        if have_fp:
            i = (int(np.argmin(np.abs(t - r.first_seen_s))) if r.first_seen_s is not None
                 else int(np.argmin(np.hypot(x - tg.x_m, y - tg.y_m))))
            ax.add_patch(Polygon(footprint_corners_m(float(x[i]), float(y[i]), float(psi[i]),
                                                     float(plan.footprint_length_m or 0.0),
                                                     float(plan.footprint_width_m or 0.0)),
                                 closed=True, facecolor="none", lw=1.0,
                                 edgecolor="darkorange" if r.seen else "tab:red"))
        ax.plot(tg.x_m, tg.y_m, "o", color="tab:green" if r.seen else "tab:red", ms=8)
        margin = "" if r.margin_m is None else f" {r.margin_m:+.0f} m"
        ax.annotate(f"{tg.name} {'seen' if r.seen else 'MISSED'}{margin}", (tg.x_m, tg.y_m), xytext=(5, 5),
                    textcoords="offset points", fontsize=8)
    handles: list[Artist] = [Line2D([], [], color="0.4", lw=2, label="planned path"),
               Line2D([], [], color="0.4", marker="s", ms=3, ls="none", label="waypoints"),
               Line2D([], [], color="tab:blue", lw=0.8, alpha=0.6, label="flown track (whole log)"),
               Line2D([], [], color="tab:blue", lw=1.8, label="flown inside the planned window (scored)")]
    if plan.targets:
        handles += [Line2D([], [], color="tab:green", marker="o", ls="none", label="target seen (margin)"),
                    Line2D([], [], color="tab:red", marker="o", ls="none", label="target missed (by how much)")]
        if have_fp:
            handles += [Patch(facecolor="none", edgecolor="darkorange",
                              label="footprint where the target was first seen"),
                        Patch(facecolor="none", edgecolor="tab:red",
                              label="footprint at a missed target's closest approach")]
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("East [m]")
    ax.set_ylabel("North [m]")
    seen = f", {rep.targets_seen}/{len(rep.targets)} targets seen" if rep.targets else ""
    ax.set_title(f"{plan.name}: flown vs planned (x-track RMS {_f(rep.xtrack_rms_m)} m{seen})", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.08), fontsize=7.5, frameon=False,
              ncol=2)
    # the view: the plan, its targets and the scored part of the track (a stray fix far away, e.g.
    # before the GPS settled, must not shrink the plan to a dot)
    px = [plan.path_xy_m[:, 0], np.array([tg.x_m for tg in plan.targets] or [0.0])]
    py = [plan.path_xy_m[:, 1], np.array([tg.y_m for tg in plan.targets] or [0.0])]
    if win.start_s is not None and win.end_s is not None:
        sel = (t >= win.start_s) & (t <= win.end_s)
        px.append(x[sel])
        py.append(y[sel])
    ax_, ay_ = np.concatenate(px), np.concatenate(py)
    pad = 0.15 * max(float(np.ptp(ax_)), float(np.ptp(ay_)), 100.0) + 0.5 * float(plan.footprint_length_m or 0.0)
    cx, cy = 0.5 * (float(np.min(ax_)) + float(np.max(ax_))), 0.5 * (float(np.min(ay_)) + float(np.max(ay_)))
    half = 0.5 * max(float(np.ptp(ax_)), float(np.ptp(ay_))) + pad
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    xmin, xmax = ax.get_xlim()
    bar = nice_length(xmax - xmin)
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, f"{bar:g} m", loc="lower right", pad=0.5,
                                  frameon=True, size_vertical=(xmax - xmin) / 200.0))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    return buf.getvalue()


def write_plot(path: str | os.PathLike[str], rep: ReplayReport, track: Track, plan: ReplayPlan) -> None:
    """Write :func:`render_plot_png` atomically to ``path``."""
    write_atomic(path, render_plot_png(rep, track, plan))
