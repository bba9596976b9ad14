"""The JSON mission summary: what was planned, and what a telemetry replay needs to check it.

Format ``lrta-mav-summary`` version 1, documented field by field in docs/MISSIONS.md ("Summary
file"). :func:`summary_dict` builds it from a planned mission, :func:`write_summary` writes it
atomically, :func:`read_summary` reads and checks it back into a :class:`MissionSummary`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from lrta_mav.docload import read_json
from lrta_mav.errors import InputError
from lrta_mav.fsutil import write_atomic

if TYPE_CHECKING:
    from lrta_mav.mission.pipeline import PlannedMission

SUMMARY_FORMAT = "lrta-mav-summary"
SUMMARY_VERSION = 1


def _r(v: float, nd: int = 3) -> float:
    return round(float(v), nd)


def summary_dict(pm: PlannedMission) -> dict[str, Any]:
    """The summary of a planned mission as a JSON-ready dict (docs/MISSIONS.md)."""
    m = pm.mission
    frame = pm.frame
    speed = m.vehicle.airspeed_m_s
    ds = pm.step_length_m
    plat, plon = frame.to_geodetic(pm.poses_m[:, 0], pm.poses_m[:, 1])
    wlat, wlon = frame.to_geodetic(np.array([w.x_m for w in pm.waypoints]),
                                   np.array([w.y_m for w in pm.waypoints]))
    rank = {t: i for i, t in enumerate(pm.order)}
    targets = []
    for i, t in enumerate(m.targets):
        d = pm.first_sensed_depth[i]
        pc, fc = pm.planned_coverage[i], pm.flown_coverage[i]
        targets.append({
            "name": t.name, "lat_deg": t.lat_deg, "lon_deg": t.lon_deg,
            "x_m": _r(pm.targets_m[i][0]), "y_m": _r(pm.targets_m[i][1]),
            "order": rank[i], "first_sensed_depth": d,
            "seen_at_m": _r(d * ds), "seen_at_s": _r(d * ds / speed),
            "margin_planned_m": _r(pc.margin_m, 2), "margin_flown_m": _r(fc.margin_m, 2),
            "flown_first_seen_at_m": None if fc.first_seen_along_m is None else _r(fc.first_seen_along_m),
        })
    wps = []
    for j, w in enumerate(pm.waypoints):
        wps.append({"seq": pm.waypoint_seqs[j], "role": w.role,
                    "lat_deg": float(wlat[j]), "lon_deg": float(wlon[j]),
                    "x_m": _r(w.x_m), "y_m": _r(w.y_m), "alt_m": m.altitude_m,
                    "acceptance_radius_m": w.acceptance_radius_m, "turn_deg": _r(w.turn_deg, 2),
                    "depth": w.depth, "sees": [m.targets[i].name for i in w.sees]})
    res = pm.result
    planner: dict[str, Any] = {"algorithm": None if res is None else res.algorithm,
                               "step_rad": pm.scenario.step, "step_length_m": _r(ds),
                               "lookback": pm.scenario.effective_lookback, "moves": pm.moves,
                               "steps": len(pm.moves)}
    if res is not None:
        planner.update({"status": res.status, "converged": res.converged,
                        "lower_bound_m": _r(res.lower_bound * pm.turn.radius_m),
                        "node_visits": res.stats.node_visits, "trials": res.stats.trials,
                        "time_s": _r(res.stats.time_s)})
    tr = pm.turn
    return {
        "format": SUMMARY_FORMAT, "version": SUMMARY_VERSION,
        "mission": {"name": m.name, "source": m.source, "description": m.description,
                    "autopilot": m.mission.autopilot},
        "origin": {"lat_deg": frame.origin_lat_deg, "lon_deg": frame.origin_lon_deg,
                   "frame": "WGS-84 tangent plane at the start: x East, y North [m], heading "
                            "clockwise from North"},
        "home": {"lat_deg": pm.home[0], "lon_deg": pm.home[1], "alt_amsl_m": pm.home[2]},
        "altitude_m": m.altitude_m,
        "airspeed_m_s": speed,
        "turn_radius": {"radius_m": _r(tr.radius_m), "binding": tr.binding, "reason": tr.reason,
                        "l1_m": _r(tr.l1_m), "guidance_floor_m": _r(tr.guidance_floor_m),
                        "airframe_floor_m": _r(tr.airframe_floor_m),
                        "expected_flown_radius_m": _r(tr.expected_flown_radius_m),
                        "suggestions": list(tr.suggestions)},
        "spacing": {"spacing_deg": _r(pm.spacing.spacing_deg, 4), "sagitta_m": _r(pm.spacing.sagitta_m),
                    "reason": pm.spacing.reason},
        "footprint": {"length_m": m.sensor.length_m, "width_m": m.sensor.width_m,
                      "planning_margin_m": _r(pm.planning_margin_m)},
        "length_m": _r(pm.length_m), "legs_length_m": _r(pm.legs_length_m),
        "flight_time_s": _r(pm.flight_time_s),
        "order": [m.targets[i].name for i in pm.order],
        "targets": targets,
        "path": {"local_m": [[_r(x), _r(y), _r(p, 6)] for x, y, p in pm.poses_m],
                 "latlon_deg": [[float(a), float(b)] for a, b in zip(plat, plon, strict=True)]},
        "waypoints": wps,
        "items": len(pm.items),
        "planner": planner,
        "notes": list(pm.notes),
    }


def write_summary(path: str | os.PathLike[str], summary: Mapping[str, Any]) -> None:
    """Write a summary dict as JSON, atomically."""
    write_atomic(path, json.dumps(summary, indent=2) + "\n")


@dataclass(frozen=True)
class SummaryTarget:
    """A target as the summary records it (lat/lon [deg], tangent-plane x/y [m])."""

    name: str
    lat_deg: float
    lon_deg: float
    x_m: float
    y_m: float
    seen_at_s: float
    margin_flown_m: float


@dataclass(frozen=True)
class SummaryWaypoint:
    """A NAV_WAYPOINT of the summary: mission ``seq``, position, acceptance radius [m]."""

    seq: int | None
    role: str
    lat_deg: float
    lon_deg: float
    x_m: float
    y_m: float
    alt_m: float
    acceptance_radius_m: float


@dataclass(frozen=True)
class MissionSummary:
    """A summary file read back (the replay engineer's view of a plan).

    Attributes
    ----------
    origin_lat_deg, origin_lon_deg : float
        Tangent-plane origin [deg] (``lrta_mav.geo.LocalFrame`` of these values reproduces x/y).
    path_local_m : numpy.ndarray, shape (k + 1, 3)
        Planned node poses ``x, y`` [m], heading [rad].
    path_latlon_deg : numpy.ndarray, shape (k + 1, 2)
        The same nodes as lat/lon [deg].
    raw : dict
        The whole JSON object.
    """

    name: str
    origin_lat_deg: float
    origin_lon_deg: float
    altitude_m: float
    airspeed_m_s: float
    turn_radius_m: float
    footprint_length_m: float
    footprint_width_m: float
    length_m: float
    flight_time_s: float
    order: tuple[str, ...]
    targets: tuple[SummaryTarget, ...]
    waypoints: tuple[SummaryWaypoint, ...]
    path_local_m: np.ndarray
    path_latlon_deg: np.ndarray
    raw: dict[str, Any]


def _get(d: Any, path: str, src: str) -> Any:
    cur = d
    for part in path.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            raise InputError("missing field", source=src, field=path)
        cur = cur[part]
    return cur


def _f(d: Any, path: str, src: str) -> float:
    v = _get(d, path, src)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise InputError("must be a finite number", source=src, field=path, value=v)
    return float(v)


def parse_summary(data: Any, source: str = "<summary>") -> MissionSummary:
    """Check a parsed summary object and build a :class:`MissionSummary`.

    Raises
    ------
    InputError
        Wrong format or version, or a missing / badly typed field (named by its path).
    """
    if not isinstance(data, Mapping) or data.get("format") != SUMMARY_FORMAT:
        raise InputError(f"not an {SUMMARY_FORMAT} file", source=source, field="format",
                         value=data.get("format") if isinstance(data, Mapping) else type(data).__name__)
    if data.get("version") != SUMMARY_VERSION:
        raise InputError(f"unsupported summary version (this program reads {SUMMARY_VERSION})",
                         source=source, field="version", value=data.get("version"))
    try:
        targets = tuple(SummaryTarget(str(t["name"]), float(t["lat_deg"]), float(t["lon_deg"]),
                                      float(t["x_m"]), float(t["y_m"]), float(t["seen_at_s"]),
                                      float(t["margin_flown_m"])) for t in _get(data, "targets", source))
        wps = tuple(SummaryWaypoint(None if w["seq"] is None else int(w["seq"]), str(w["role"]),
                                    float(w["lat_deg"]), float(w["lon_deg"]), float(w["x_m"]),
                                    float(w["y_m"]), float(w["alt_m"]), float(w["acceptance_radius_m"]))
                    for w in _get(data, "waypoints", source))
        local = np.array(_get(data, "path.local_m", source), dtype=np.float64).reshape(-1, 3)
        latlon = np.array(_get(data, "path.latlon_deg", source), dtype=np.float64).reshape(-1, 2)
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"malformed targets, waypoints or path ({type(exc).__name__}: {exc})",
                         source=source) from None
    return MissionSummary(
        name=str(_get(data, "mission.name", source)),
        origin_lat_deg=_f(data, "origin.lat_deg", source), origin_lon_deg=_f(data, "origin.lon_deg", source),
        altitude_m=_f(data, "altitude_m", source), airspeed_m_s=_f(data, "airspeed_m_s", source),
        turn_radius_m=_f(data, "turn_radius.radius_m", source),
        footprint_length_m=_f(data, "footprint.length_m", source),
        footprint_width_m=_f(data, "footprint.width_m", source),
        length_m=_f(data, "length_m", source), flight_time_s=_f(data, "flight_time_s", source),
        order=tuple(str(n) for n in _get(data, "order", source)), targets=targets, waypoints=wps,
        path_local_m=local, path_latlon_deg=latlon, raw=dict(data))


def read_summary(path: str | os.PathLike[str]) -> MissionSummary:
    """Read a summary file written by ``lrta-mav plan`` (see :func:`parse_summary`)."""
    return parse_summary(read_json(path), source=str(path))
