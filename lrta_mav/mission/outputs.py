"""What a planned mission gives the writers: the summary dict and the map geometry.

Computing only (no files): :func:`summary_dict` builds the ``lrta-mav-summary`` object
(docs/MISSIONS.md, "Summary file") that :func:`lrta_mav.formats.summary.summary_text` serialises;
:func:`plan_geometry` the :class:`~lrta_mav.formats.geometry.PlanGeometry` that the GeoJSON and
KML writers draw. Arrows run one way: mission -> formats.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from lrta_mav.formats.geometry import GeoTarget, GeoWaypoint, LonLat, PlanGeometry
from lrta_mav.formats.summary import SUMMARY_FORMAT, SUMMARY_VERSION
from lrta_mav.items import items_digest
from lrta_mav.mapplot import footprint_corners_m
from lrta_mav.mission.pipeline import PlannedMission


def _r(v: float, nd: int = 3) -> float | None:
    """Rounded for the summary; ``None`` (JSON null) for a non-finite value."""
    f = float(v)
    return round(f, nd) if math.isfinite(f) else None


def _wpl_rows(pm: PlannedMission) -> tuple[Any, ...]:
    from lrta_mav.mission.files import mission_of_planned

    return mission_of_planned(pm).rows()


def summary_dict(pm: PlannedMission) -> dict[str, Any]:
    """The summary of a planned mission as a JSON-ready dict (docs/MISSIONS.md, "Summary file").

    ``mission.items_digest`` is :func:`lrta_mav.items.items_digest` of the rows ``NAME.waypoints``
    holds (``pm.items`` for ArduPilot; a home row + ``pm.items`` for PX4).
    """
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
                    "autopilot": m.mission.autopilot,
                    # the rows of NAME.waypoints (home row first for every autopilot, formats/writer.py)
                    "items_digest": items_digest(_wpl_rows(pm))},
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
        "wind": {"speed_m_s": m.wind.speed_m_s, "from_deg": m.wind.from_deg,
                 "direction_margin_deg": m.wind.direction_margin_deg,
                 "speed_margin_m_s": m.wind.speed_margin_m_s,
                 # flight-model flights across the range, the nominal wind left out (mission/windrange.py)
                 "range_flights": [{"speed_m_s": c.speed_m_s, "from_deg": c.from_deg,
                                    "margins_m": {m.targets[i].name: _r(v, 2) for i, v in enumerate(c.margins_m)}}
                                   for c in pm.wind_range]},
        # the vehicle model the placement and the plan's own checks flew (None: none, guidance radius)
        "check_dynamics": pm.check_dynamics if pm.turn.track_following else None,
        "notes": list(pm.notes),
    }


def _lonlat(pm: PlannedMission, xy: np.ndarray) -> tuple[LonLat, ...]:
    if len(xy) == 0:
        return ()
    lat, lon = pm.frame.to_geodetic(np.asarray(xy)[:, 0], np.asarray(xy)[:, 1])
    return tuple((round(float(b), 9), round(float(a), 9)) for a, b in zip(lat, lon, strict=True))


def plan_geometry(pm: PlannedMission) -> PlanGeometry:
    """The map geometry of a planned mission (positions as (lon, lat) [deg])."""
    m = pm.mission
    sensor = m.sensor
    wxy = np.array([[w.x_m, w.y_m] for w in pm.waypoints], dtype=np.float64).reshape(-1, 2)
    wll = _lonlat(pm, wxy)
    rank = {t: i for i, t in enumerate(pm.order)}
    swath = tuple(_lonlat(pm, np.array(footprint_corners_m(x, y, p, sensor.length_m, sensor.width_m)))
                  for x, y, p in pm.poses_m)
    return PlanGeometry(
        name=m.name, altitude_m=m.altitude_m, length_m=round(pm.length_m, 3), moves=pm.moves,
        path=_lonlat(pm, pm.dense_path_m()), legs=wll, swath=swath,
        footprint_length_m=sensor.length_m, footprint_width_m=sensor.width_m,
        waypoints=tuple(GeoWaypoint(seq=int(seq), role=w.role, position=c,
                                    acceptance_radius_m=float(w.acceptance_radius_m),
                                    turn_deg=round(float(w.turn_deg), 2),
                                    sees=tuple(m.targets[i].name for i in w.sees))
                        for w, seq, c in zip(pm.waypoints, pm.waypoint_seqs, wll, strict=True)),
        targets=tuple(GeoTarget(name=t.name, position=(t.lon_deg, t.lat_deg), order=rank[i],
                                margin_flown_m=round(float(pm.flown_coverage[i].margin_m), 2))
                      for i, t in enumerate(m.targets)),
        start=(m.start.lon_deg, m.start.lat_deg),
        start_heading_deg=math.degrees(float(pm.poses_m[0, 2])))
