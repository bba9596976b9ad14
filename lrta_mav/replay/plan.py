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

import os
from dataclasses import dataclass
from pathlib import Path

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
    """A planned waypoint: mission ``seq`` (None if unknown), role, East/North [m]."""

    seq: int | None
    role: str
    x_m: float
    y_m: float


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

    @property
    def planned_length_m(self) -> float:
        d = np.diff(self.path_xy_m, axis=0)
        return float(np.sum(np.hypot(d[:, 0], d[:, 1])))


def _from_mission(path: str) -> ReplayPlan:
    from lrta_mav.mission import plan_mission_file

    pm = plan_mission_file(path)
    m = pm.mission
    targets = tuple(PlanTarget(t.name, float(x), float(y))
                    for t, (x, y) in zip(m.targets, pm.targets_m, strict=True))
    wps = tuple(PlanWaypoint(int(s), w.role, float(w.x_m), float(w.y_m))
                for s, w in zip(pm.waypoint_seqs, pm.waypoints, strict=True))
    return ReplayPlan(m.name or Path(path).stem, "mission", pm.frame, targets, float(m.sensor.length_m),
                      float(m.sensor.width_m), float(pm.turn_radius_m), pm.dense_path_m(), wps)


def _from_summary(path: str) -> ReplayPlan:
    from lrta_mav.formats.summary import read_summary

    s = read_summary(path)
    frame = LocalFrame(s.origin_lat_deg, s.origin_lon_deg)
    targets = tuple(PlanTarget(t.name, t.x_m, t.y_m) for t in s.targets)
    wps = tuple(PlanWaypoint(w.seq, w.role, w.x_m, w.y_m) for w in s.waypoints)
    if s.path_local_m.shape[0] < 2:
        raise InputError("the summary's planned path has fewer than 2 points", source=path,
                         field="path.local_m")
    return ReplayPlan(s.name or Path(path).stem, "summary", frame, targets, s.footprint_length_m,
                      s.footprint_width_m, s.turn_radius_m, s.path_local_m[:, :2].copy(), wps)


def _from_waypoints(path: str) -> ReplayPlan:
    from lrta_mav.formats.wpl import read_wpl
    from lrta_mav.sim.autopilot import has_home_item, mission_home

    items = read_wpl(path)
    home = mission_home(items, path)
    frame = LocalFrame(home.lat_deg, home.lon_deg)
    start = 1 if has_home_item(items) else 0
    wps: list[PlanWaypoint] = []
    for it in items[start:]:
        if it.command == MAV_CMD_NAV_WAYPOINT and (it.lat_deg or it.lon_deg):
            e, n = frame.to_local(it.lat_deg, it.lon_deg)
            wps.append(PlanWaypoint(it.seq, "waypoint", float(e), float(n)))
        elif it.command == MAV_CMD_NAV_TAKEOFF:
            wps.clear()
    if len(wps) < 2:
        raise InputError("a .waypoints plan needs at least 2 positioned NAV_WAYPOINT items after take-off",
                         source=path)
    xy = np.array([(w.x_m, w.y_m) for w in wps], dtype=np.float64)
    return ReplayPlan(Path(path).stem, "waypoints", frame, (), None, None, 1.0, xy, tuple(wps))


def load_plan(path: str | os.PathLike[str]) -> ReplayPlan:
    """Load a plan by its file type (``.yaml``/``.yml``, ``.json``, ``.waypoints``/``.txt``).

    Raises
    ------
    InputError
        Unknown file type, or a bad file (the loaders name the field).
    """
    p = str(path)
    if not Path(p).is_file():
        raise InputError("no such file", source=p)
    suffix = Path(p).suffix.lower()
    if suffix in (".yaml", ".yml"):
        return _from_mission(p)
    if suffix == ".json":
        return _from_summary(p)
    if suffix in (".waypoints", ".txt", ".wpl"):
        return _from_waypoints(p)
    head = Path(p).read_bytes()[:16]
    if head.startswith(b"QGC WPL"):
        return _from_waypoints(p)
    raise InputError("unknown plan type: expected a mission .yaml, a plan summary .json or a .waypoints file",
                     source=p, value=suffix)
