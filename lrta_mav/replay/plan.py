"""What a flight is checked against: targets, footprint, planned path and waypoints, in metres.

:func:`load_plan` accepts the three kinds of plan ``lrta-mav replay --plan`` takes:

- a mission YAML (``missions/*.yaml``): planned here with the mission layer
  (:func:`lrta_mav.mission.plan_mission_file`), which gives targets, footprint, the exact planned
  path (arcs and straights) and the waypoints with their mission ``seq``;
- the JSON summary ``lrta-mav plan`` writes (:func:`lrta_mav.formats.summary.read_summary`): the
  same, with the path as its tree nodes joined by chords;
- a QGC ``.waypoints`` file: no targets and no footprint, the path is the chain of positioned
  navigation items after take-off (the legs the autopilot flies).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lrta_mav.errors import InputError
from lrta_mav.geo import LocalFrame
from lrta_mav.items import MAV_CMD_NAV_TAKEOFF, MAV_CMD_NAV_WAYPOINT


@dataclass(frozen=True)
class PlanTarget:
    """A target: name and East/North position in the plan's frame [m]."""

    name: str
    x_m: float
    y_m: float


@dataclass(frozen=True)
class PlanWaypoint:
    """A planned waypoint: mission ``seq`` (None if unknown), role, East/North [m].

    ``path_s_m`` is the waypoint's distance along :attr:`ReplayPlan.path_xy_m` from its first
    point [m], ``None`` for a waypoint off the planned path (lead-in, exit). Replay uses it to
    know which piece of the path the autopilot is flying while this waypoint is its target.
    """

    seq: int | None
    role: str
    x_m: float
    y_m: float
    path_s_m: float | None = None


@dataclass(frozen=True)
class ReplayPlan:
    """A plan in the local tangent plane.

    Attributes
    ----------
    name : str
        Plan name (file name or mission name).
    kind : str
        ``mission``, ``summary`` or ``waypoints``.
    frame : LocalFrame
        Tangent plane of all x/y values.
    targets : tuple of PlanTarget
        Targets (empty for a ``.waypoints`` plan).
    footprint_length_m, footprint_width_m : float or None
        Sensor footprint along / across the heading [m] (None without targets).
    turn_radius_m : float
        Planning turn radius [m] (scales the sensing tolerance; 1 when unknown).
    path_xy_m : numpy.ndarray, shape (n, 2)
        Planned path as a polyline [m].
    waypoints : tuple of PlanWaypoint
        Planned path waypoints, in flight order.
    wind : (speed_m_s, from_deg) or None
        The wind the plan was made for (mission file ``wind:``), ``None`` when the plan does not say.
    planned_length_m : float
        Length of :attr:`path_xy_m` [m].
    """

    name: str
    kind: str
    frame: LocalFrame
    targets: tuple[PlanTarget, ...]
    footprint_length_m: float | None
    footprint_width_m: float | None
    turn_radius_m: float
    path_xy_m: np.ndarray
    waypoints: tuple[PlanWaypoint, ...]
    wind: tuple[float, float] | None = None

    @property
    def planned_length_m(self) -> float:
        d = np.diff(self.path_xy_m, axis=0)
        return float(np.sum(np.hypot(d[:, 0], d[:, 1])))

    @property
    def path_cum_m(self) -> np.ndarray:
        """Distance along :attr:`path_xy_m` of each of its points [m] (0 at the first)."""
        return cumulative_length_m(self.path_xy_m)

    @property
    def path_waypoints(self) -> tuple[PlanWaypoint, ...]:
        """The waypoints on the planned path with a known ``seq``, in flight order."""
        return tuple(w for w in self.waypoints if w.seq is not None and w.path_s_m is not None)


def cumulative_length_m(line: np.ndarray) -> np.ndarray:
    """Distance along the polyline ``line`` (n, 2) of each of its points [m]."""
    d = np.diff(line, axis=0)
    return np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])


def _s_of_depth(depth: float, depths: np.ndarray, cum: np.ndarray) -> float:
    """Distance along the path [m] of a point given as a node depth (fractional inside arcs)."""
    return float(np.interp(depth, depths, cum))


def _project_in_order(line: np.ndarray, cum: np.ndarray, pts: list[tuple[float, float]],
                      tol_m: float = 5.0) -> list[float]:
    """Distance along ``line`` [m] of points that lie on it in flight order.

    Each point goes to the closest point of the first branch of the line (not before the
    previous point's place) that passes within ``tol_m`` of the point's own closest distance, so a
    point where the path crosses itself is not put on the later branch.
    """
    out: list[float] = []
    s_prev = 0.0
    for px, py in pts:
        a, b = line[:-1], line[1:]
        dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        ll = dx * dx + dy * dy
        f = np.clip(((px - a[:, 0]) * dx + (py - a[:, 1]) * dy) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
        d = np.hypot(px - (a[:, 0] + f * dx), py - (a[:, 1] + f * dy))
        s = cum[:-1] + f * np.sqrt(ll)
        ok = s >= s_prev - 1e-9
        if not np.any(ok):
            out.append(s_prev)
            continue
        close = ok & (d <= float(np.min(d[ok])) + tol_m)
        k0 = int(np.flatnonzero(close)[0])
        run_end = k0
        while run_end + 1 < close.size and close[run_end + 1]:
            run_end += 1
        k = k0 + int(np.argmin(d[k0:run_end + 1]))  # the closest point of that first branch
        s_prev = float(s[k])
        out.append(s_prev)
    return out


def _from_mission(path: str) -> ReplayPlan:
    from lrta_mav.mission import plan_mission_file

    return plan_from_planned(plan_mission_file(path), Path(path).stem)


def plan_from_planned(pm: Any, name: str | None = None) -> ReplayPlan:
    """The replay plan of a :class:`lrta_mav.mission.pipeline.PlannedMission` (already planned)."""
    from lrta_mav.waypoints import path_points

    m = pm.mission
    targets = tuple(PlanTarget(t.name, float(x), float(y))
                    for t, (x, y) in zip(m.targets, pm.targets_m, strict=True))
    # the exact arcs and straights as a fine polyline (as PlannedMission.dense_path_m), with the
    # node depth of every point so each waypoint's depth gives its place along the path
    pts = path_points(pm.poses_m, pm.moves, pm.turn.radius_m, math.radians(2.0), set(), pm.track_at)
    line = np.array([pm.poses_m[0, :2]] + [(p[0], p[1]) for p in pts], dtype=np.float64)
    depths = np.array([0.0] + [p[2] for p in pts], dtype=np.float64)
    cum = cumulative_length_m(line)
    wps = tuple(PlanWaypoint(int(s), w.role, float(w.x_m), float(w.y_m),
                             None if w.depth is None else _s_of_depth(float(w.depth), depths, cum))
                for s, w in zip(pm.waypoint_seqs, pm.waypoints, strict=True))
    wind = (m.wind.speed_m_s, m.wind.from_deg)
    return ReplayPlan(m.name or name or "mission", "mission", pm.frame, targets, float(m.sensor.length_m),
                      float(m.sensor.width_m), float(pm.turn_radius_m), line, wps, wind)


def _from_summary(path: str) -> ReplayPlan:
    from lrta_mav.formats.summary import read_summary

    s = read_summary(path)
    _check_sibling_waypoints(path, s.items_digest)
    frame = LocalFrame(s.origin_lat_deg, s.origin_lon_deg)
    targets = tuple(PlanTarget(t.name, t.x_m, t.y_m) for t in s.targets)
    if s.path_local_m.shape[0] < 2:
        raise InputError("the summary's planned path has fewer than 2 points", source=path,
                         field="path.local_m")
    line = s.path_local_m[:, :2].copy()
    cum = cumulative_length_m(line)
    return ReplayPlan(s.name or Path(path).stem, "summary", frame, targets, s.footprint_length_m,
                      s.footprint_width_m, s.turn_radius_m, line, _summary_waypoints(s.waypoints, s.raw, line, cum))


def _check_sibling_waypoints(path: str, digest: str | None) -> None:
    """A summary and the ``.waypoints`` that ``plan`` wrote beside it must describe the same mission
    (``mission.items_digest``); otherwise the folder mixes two plans and the replay would check the
    flight against the wrong one."""
    name = Path(path).name
    if digest is None or not name.endswith(".summary.json"):
        return
    wpl = Path(path).with_name(name[: -len(".summary.json")] + ".waypoints")
    if not wpl.is_file():
        return
    from lrta_mav.formats.wpl import read_wpl
    from lrta_mav.items import items_digest

    if items_digest(read_wpl(wpl)) != digest:
        raise InputError(f"describes another mission than {wpl.name} beside it (mission.items_digest differs): "
                         "the folder mixes two plans; plan again, or pass the matching files",
                         source=path, field="mission.items_digest", value=digest[:19] + "...")


def _summary_waypoints(wps: Any, raw: dict[str, Any], line: np.ndarray, cum: np.ndarray
                       ) -> tuple[PlanWaypoint, ...]:
    """The summary's waypoints with their place along the path: from ``depth`` (node index,
    fractional inside arcs; ``null`` off the path), or by projection when the file has none."""
    raw_wps = raw.get("waypoints") if isinstance(raw, dict) else None
    depths = np.arange(line.shape[0], dtype=np.float64)
    out: list[PlanWaypoint] = []
    missing: list[int] = []
    for i, w in enumerate(wps):
        rw = raw_wps[i] if isinstance(raw_wps, list) and i < len(raw_wps) and isinstance(raw_wps[i], dict) else {}
        dep = rw.get("depth", "absent")
        s: float | None = None
        if isinstance(dep, (int, float)) and not isinstance(dep, bool) and math.isfinite(dep):
            s = _s_of_depth(float(dep), depths, cum)
        elif dep == "absent" and w.role not in ("lead_in", "exit", "return"):
            missing.append(i)
        out.append(PlanWaypoint(w.seq, w.role, w.x_m, w.y_m, s))
    if missing:
        ss = _project_in_order(line, cum, [(out[i].x_m, out[i].y_m) for i in missing])
        for i, s_m in zip(missing, ss, strict=True):
            w0 = out[i]
            out[i] = PlanWaypoint(w0.seq, w0.role, w0.x_m, w0.y_m, s_m)
    return tuple(out)


def _from_waypoints(path: str) -> ReplayPlan:
    from lrta_mav.formats.reader import read_mission_file
    from lrta_mav.items import mission_home

    mf = read_mission_file(path)  # .waypoints or .plan, by content; home split off
    home = mission_home(mf.rows() if mf.home is not None else mf.items, path)
    frame = LocalFrame(home.lat_deg, home.lon_deg)
    offset = 1 if mf.home is not None else 0  # seqs as the vehicle numbers them (home row at 0)
    wps: list[PlanWaypoint] = []
    for it in (i.with_seq(i.seq + offset) for i in mf.items):
        if it.command == MAV_CMD_NAV_WAYPOINT and (it.lat_deg or it.lon_deg):
            e, n = frame.to_local(it.lat_deg, it.lon_deg)
            wps.append(PlanWaypoint(it.seq, "waypoint", float(e), float(n)))
        elif it.command == MAV_CMD_NAV_TAKEOFF:
            wps.clear()
    if len(wps) < 2:
        raise InputError("a .waypoints plan needs at least 2 positioned NAV_WAYPOINT items after take-off",
                         source=path)
    xy = np.array([(w.x_m, w.y_m) for w in wps], dtype=np.float64)
    cum = cumulative_length_m(xy)
    wps = [PlanWaypoint(w.seq, w.role, w.x_m, w.y_m, float(c)) for w, c in zip(wps, cum, strict=True)]
    return ReplayPlan(Path(path).stem, "waypoints", frame, (), None, None, 1.0, xy, tuple(wps))


def load_plan(path: str | os.PathLike[str]) -> ReplayPlan:
    """Load a plan by its content: a mission YAML, a plan summary JSON, a ``.waypoints`` or ``.plan``.

    Raises
    ------
    InputError
        Unknown file type, or a bad file (the loaders name the field).
    """
    from lrta_mav.formats.reader import sniff

    p = str(path)
    kind = sniff(p)  # by content (lrta_mav/formats/reader.py); names the file and what it is
    if kind == "mission":
        return _from_mission(p)
    if kind == "summary":
        return _from_summary(p)
    return _from_waypoints(p)
