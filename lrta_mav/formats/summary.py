"""The JSON mission summary: what was planned, and what a telemetry replay needs to check it.

Format ``lrta-mav-summary`` version 1, documented field by field in docs/MISSIONS.md ("Summary
file"). :func:`lrta_mav.mission.outputs.summary_dict` builds it from a planned mission;
:func:`summary_text` / :func:`write_summary` serialise it (atomically), :func:`read_summary`
reads and checks it back into a :class:`MissionSummary`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from lrta_mav.docload import read_json
from lrta_mav.errors import InputError
from lrta_mav.fsutil import write_atomic

SUMMARY_FORMAT = "lrta-mav-summary"
SUMMARY_VERSION = 1


def summary_text(summary: Mapping[str, Any]) -> str:
    """A summary dict as strict JSON text (RFC 8259: a NaN or Infinity would raise ValueError;
    :func:`lrta_mav.mission.outputs.summary_dict` writes ``null`` for those)."""
    return json.dumps(summary, indent=2, allow_nan=False) + "\n"


def write_summary(path: str | os.PathLike[str], summary: Mapping[str, Any]) -> None:
    """Write a summary dict as JSON, atomically."""
    write_atomic(path, summary_text(summary))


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
    items_digest : str or None
        :func:`lrta_mav.items.items_digest` of the mission the summary describes (``None`` in
        summaries written before it was recorded).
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
    items_digest: str | None = None


def _get(d: Any, path: str, src: str) -> Any:
    cur = d
    for part in path.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            raise InputError("missing field", source=src, field=path)
        cur = cur[part]
    return cur


def _list(d: Any, path: str, src: str) -> list[Any]:
    v = _get(d, path, src)
    if not isinstance(v, list):
        raise InputError("must be a list", source=src, field=path, value=v)
    return v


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
                                      float(t["margin_flown_m"])) for t in _list(data, "targets", source))
        wps = tuple(SummaryWaypoint(None if w["seq"] is None else int(w["seq"]), str(w["role"]),
                                    float(w["lat_deg"]), float(w["lon_deg"]), float(w["x_m"]),
                                    float(w["y_m"]), float(w["alt_m"]), float(w["acceptance_radius_m"]))
                    for w in _list(data, "waypoints", source))
        local = np.array(_list(data, "path.local_m", source), dtype=np.float64).reshape(-1, 3)
        latlon = np.array(_list(data, "path.latlon_deg", source), dtype=np.float64).reshape(-1, 2)
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"malformed targets, waypoints or path ({type(exc).__name__}: {exc})",
                         source=source) from None
    order = _list(data, "order", source)
    if not all(isinstance(n, str) for n in order):
        raise InputError("must be a list of target names", source=source, field="order", value=order)
    return MissionSummary(
        name=str(_get(data, "mission.name", source)),
        origin_lat_deg=_f(data, "origin.lat_deg", source), origin_lon_deg=_f(data, "origin.lon_deg", source),
        altitude_m=_f(data, "altitude_m", source), airspeed_m_s=_f(data, "airspeed_m_s", source),
        turn_radius_m=_f(data, "turn_radius.radius_m", source),
        footprint_length_m=_f(data, "footprint.length_m", source),
        footprint_width_m=_f(data, "footprint.width_m", source),
        length_m=_f(data, "length_m", source), flight_time_s=_f(data, "flight_time_s", source),
        order=tuple(order), targets=targets, waypoints=wps,
        path_local_m=local, path_latlon_deg=latlon, raw=dict(data), items_digest=_digest(data, source))


def _digest(data: Mapping[str, Any], source: str) -> str | None:
    mission = data.get("mission")
    value = mission.get("items_digest") if isinstance(mission, Mapping) else None
    if value is not None and not (isinstance(value, str) and value.startswith("sha256:")):
        raise InputError("must be 'sha256:<hex>'", source=source, field="mission.items_digest", value=value)
    return value


def read_summary(path: str | os.PathLike[str]) -> MissionSummary:
    """Read a summary file written by ``lrta-mav plan`` (see :func:`parse_summary`)."""
    return parse_summary(read_json(path), source=str(path))
