"""Load and strictly validate a mission file (YAML, ``schema_version: 1``).

Every problem raises one :class:`~lrta_mav.errors.InputError` naming the file, the field path
(``targets[2].lat``) and the offending value: unknown keys, missing fields, wrong types,
non-finite or non-positive numbers, lat/lon out of range, targets too far from the start for
the local tangent plane. The schema is documented in docs/MISSIONS.md.
"""

from __future__ import annotations

import math
import os
import re
import unicodedata
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from lrta_mav.docload import read_yaml
from lrta_mav.errors import InputError
from lrta_mav.geo import MAX_LOCAL_RANGE_M, LocalFrame, check_lat_lon
from lrta_mav.mission.schema import (
    ALGORITHMS,
    AUTOPILOTS,
    END_ACTIONS,
    MAX_DESCRIPTION_CHARS,
    MAX_NAME_CHARS,
    RANGES,
    SCHEMA_VERSION,
    Guidance,
    Home,
    Mission,
    MissionOptions,
    MissionWind,
    PlannerOptions,
    Sensor,
    Start,
    Target,
    Vehicle,
    WaypointOptions,
)

#: Most targets the planner's bit masks hold.
MAX_TARGETS = 16

_INDEX = re.compile(r"\[[0-9]+\]")


class _Node:
    """A mapping in the file together with its field path, for precise error messages."""

    def __init__(self, data: Any, path: str, source: str, known: set[str]) -> None:
        if not isinstance(data, Mapping):
            raise InputError("must be a mapping of fields", source=source, field=path or None,
                             value=data)
        self.data = data
        self.path = path
        self.source = source
        for key in data:
            if not isinstance(key, str) or key not in known:
                raise InputError(f"unknown field (known: {', '.join(sorted(known))})",
                                 source=source, field=self.sub(str(key)), value=data[key])

    def sub(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        return key in self.data and self.data[key] is not None

    def error(self, key: str, message: str, value: Any = ...) -> InputError:
        return InputError(message, source=self.source, field=self.sub(key), value=value)

    def num(self, key: str, default: float | None = None, *, positive: bool = False,
            minimum: float | None = None, maximum: float | None = None,
            open_min: bool = False, ranged: bool = True) -> float:
        if not self.has(key):
            if default is None:
                raise self.error(key, "missing field")
            return default
        v = self.data[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(key, "must be a number", v)
        try:
            f = float(v)
        except OverflowError:
            f = math.inf
        if not math.isfinite(f):
            raise self.error(key, "must be a finite number", v)
        rng = RANGES.get(_INDEX.sub("[]", self.sub(key))) if ranged else None
        if rng is not None and not rng.contains(f):
            raise self.error(key, f"must be in {rng.text()}", v)
        if positive and f <= 0.0:
            raise self.error(key, "must be positive", v)
        if minimum is not None and (f < minimum or (open_min and f == minimum)):
            raise self.error(key, f"must be {'>' if open_min else '>='} {minimum:g}", v)
        if maximum is not None and f > maximum:
            raise self.error(key, f"must be <= {maximum:g}", v)
        return f

    def opt_num(self, key: str, **kw: Any) -> float | None:
        return self.num(key, **kw) if self.has(key) else None

    def boolean(self, key: str, default: bool) -> bool:
        if not self.has(key):
            return default
        v = self.data[key]
        if not isinstance(v, bool):
            raise self.error(key, "must be true or false", v)
        return v

    def choice(self, key: str, default: str, choices: tuple[str, ...]) -> str:
        if not self.has(key):
            return default
        v = self.data[key]
        if not isinstance(v, str) or v.lower() not in choices:
            raise self.error(key, f"must be one of {', '.join(choices)}", v)
        return v.lower()

    def text(self, key: str, default: str | None = None) -> str:
        if not self.has(key):
            if default is None:
                raise self.error(key, "missing field")
            return default
        v = self.data[key]
        if not isinstance(v, str) or not v.strip():
            raise self.error(key, "must be a non-empty string", v)
        return v.strip()

    def name(self, key: str, default: str) -> str:
        """A name (mission, target): printable text of at most :data:`MAX_NAME_CHARS` characters."""
        v = self.text(key, default)
        if len(v) > MAX_NAME_CHARS:
            raise self.error(key, f"must be at most {MAX_NAME_CHARS} characters (has {len(v)})", v)
        bad = _first_unprintable(v, allow="")
        if bad is not None:
            raise self.error(key, f"must be printable text (character {bad} is not)", v)
        return v

    def description(self, key: str, default: str) -> str:
        v = self.text(key, default)
        if len(v) > MAX_DESCRIPTION_CHARS:
            raise self.error(key, f"must be at most {MAX_DESCRIPTION_CHARS} characters (has {len(v)})", v)
        bad = _first_unprintable(v, allow="\n\t")
        if bad is not None:
            raise self.error(key, f"must be printable text (character {bad} is not)", v)
        return v

    def child(self, key: str, known: set[str], required: bool = True) -> _Node | None:
        if not self.has(key):
            if required:
                raise self.error(key, "missing field")
            return None
        return _Node(self.data[key], self.sub(key), self.source, known)

    def lat_lon(self) -> tuple[float, float]:
        lat = self.num("lat", ranged=False)  # check_lat_lon: the range and the poles, in words
        lon = self.num("lon", ranged=False)
        why = check_lat_lon(lat, 0.0)
        if why:
            raise self.error("lat", why, self.data["lat"])
        why = check_lat_lon(0.0, lon)
        if why:
            raise self.error("lon", why, self.data["lon"])
        return lat, lon


def _first_unprintable(text: str, allow: str) -> str | None:
    """``U+XXXX (NAME)`` of the first character that is not printable (None if all are)."""
    for ch in text:
        if not ch.isprintable() and ch not in allow:
            return f"U+{ord(ch):04X} ({unicodedata.name(ch, unicodedata.category(ch))})"
    return None


def _default_name(stem: str) -> str:
    """A mission name from a file name: unprintable characters replaced, cut to the limit."""
    clean = "".join(ch if ch.isprintable() else "?" for ch in stem).strip()
    return clean[:MAX_NAME_CHARS] or "mission"


def _vehicle(root: _Node) -> Vehicle:
    v = root.child("vehicle", {"airspeed_m_s", "bank_limit_deg", "min_turn_radius_m",
                               "turn_radius_margin", "wind_m_s", "climb_rate_m_s"})
    assert v is not None
    airspeed = v.num("airspeed_m_s", positive=True, maximum=150.0)
    bank = v.opt_num("bank_limit_deg", minimum=0.0, maximum=85.0, open_min=True)
    rmin = v.opt_num("min_turn_radius_m", positive=True)
    if bank is None and rmin is None:
        raise v.error("bank_limit_deg", "give bank_limit_deg or min_turn_radius_m")
    if bank is not None and rmin is not None:
        raise v.error("min_turn_radius_m", "give only one of bank_limit_deg and min_turn_radius_m",
                      v.data["min_turn_radius_m"])
    return Vehicle(airspeed_m_s=airspeed, bank_limit_deg=bank, min_turn_radius_m=rmin,
                   turn_radius_margin=v.num("turn_radius_margin", 0.1, minimum=0.0, maximum=2.0),
                   wind_m_s=v.num("wind_m_s", 0.0, minimum=0.0, maximum=100.0),
                   climb_rate_m_s=v.num("climb_rate_m_s", 5.0, positive=True, maximum=50.0))


def _guidance(root: _Node) -> Guidance:
    g = root.child("guidance", {"NAVL1_PERIOD", "NAVL1_DAMPING", "WP_RADIUS", "RTL_RADIUS", "YAW2SRV_DAMP",
                                "YAW2SRV_INT", "YAW2SRV_SLIP"}, required=False)
    if g is None:
        return Guidance()
    d = Guidance()
    return Guidance(navl1_period_s=g.num("NAVL1_PERIOD", d.navl1_period_s, minimum=1.0, maximum=60.0),
                    navl1_damping=g.num("NAVL1_DAMPING", d.navl1_damping, minimum=0.6, maximum=1.0),
                    wp_radius_m=g.num("WP_RADIUS", d.wp_radius_m, positive=True, maximum=32767.0),
                    rtl_radius_m=g.opt_num("RTL_RADIUS"),
                    yaw2srv_damp=g.num("YAW2SRV_DAMP", d.yaw2srv_damp),
                    yaw2srv_int=g.num("YAW2SRV_INT", d.yaw2srv_int),
                    yaw2srv_slip=g.num("YAW2SRV_SLIP", d.yaw2srv_slip))


def _sensor(root: _Node, altitude_m: float) -> Sensor:
    s = root.child("sensor", {"length_m", "width_m", "camera", "planning_margin_m"})
    assert s is not None
    margin = s.opt_num("planning_margin_m", minimum=0.0)
    cam = s.child("camera", {"fov_along_deg", "fov_across_deg"}, required=False)
    if cam is not None:
        if s.has("length_m") or s.has("width_m"):
            raise s.error("camera", "give either length_m/width_m or camera, not both")
        along = cam.num("fov_along_deg", minimum=0.0, maximum=170.0, open_min=True)
        across = cam.num("fov_across_deg", minimum=0.0, maximum=170.0, open_min=True)
        sensor = Sensor.from_camera(along, across, altitude_m, margin)
    else:
        sensor = Sensor(length_m=s.num("length_m", positive=True), width_m=s.num("width_m", positive=True),
                        planning_margin_m=margin)
    if margin is not None and 2.0 * margin >= min(sensor.length_m, sensor.width_m):
        raise s.error("planning_margin_m", f"must be less than half the footprint's smaller side "
                                           f"({min(sensor.length_m, sensor.width_m) / 2:.1f} m)", margin)
    return sensor


def _start(root: _Node) -> Start:
    s = root.child("start", {"lat", "lon", "heading_deg", "lead_in_m", "home", "takeoff_leg_m"})
    assert s is not None
    heading = s.num("heading_deg", minimum=-360.0, maximum=360.0)
    if s.has("home"):
        for key in ("lat", "lon", "lead_in_m"):
            if s.has(key):
                raise s.error(key, "with start.home the start is home + takeoff_leg_m along "
                                   "heading_deg; leave out lat/lon/lead_in_m", s.data[key])
        h = s.child("home", {"lat", "lon", "alt_amsl_m"})
        assert h is not None
        hlat, hlon = h.lat_lon()
        home = Home(hlat, hlon, h.num("alt_amsl_m", 0.0, minimum=-500.0, maximum=9000.0))
        leg = s.num("takeoff_leg_m", positive=True, maximum=MAX_LOCAL_RANGE_M / 2)
        slat, slon = LocalFrame(hlat, hlon).to_geodetic(leg * math.sin(math.radians(heading)),
                                                        leg * math.cos(math.radians(heading)))
        return Start(float(slat), float(slon), heading, home=home, takeoff_leg_m=leg)
    if s.has("takeoff_leg_m"):
        raise s.error("takeoff_leg_m", "takeoff_leg_m needs start.home", s.data["takeoff_leg_m"])
    lat, lon = s.lat_lon()
    return Start(lat, lon, heading, lead_in_m=s.opt_num("lead_in_m", positive=True,
                                                        maximum=MAX_LOCAL_RANGE_M / 2))


def _targets(root: _Node, frame: LocalFrame) -> tuple[Target, ...]:
    if not root.has("targets"):
        raise root.error("targets", "missing field")
    raw = root.data["targets"]
    if not isinstance(raw, list) or not raw:
        raise root.error("targets", "must be a non-empty list of {name, lat, lon}", raw)
    if len(raw) > MAX_TARGETS:
        raise root.error("targets", f"at most {MAX_TARGETS} targets are supported", len(raw))
    out: list[Target] = []
    names: set[str] = set()
    for i, item in enumerate(raw):
        t = _Node(item, f"targets[{i}]", root.source, {"name", "lat", "lon"})
        name = t.name("name", f"T{i + 1}")
        if name in names:
            raise t.error("name", "duplicate target name", name)
        names.add(name)
        lat, lon = t.lat_lon()
        d = frame.distance_from_origin_m(lat, lon)
        if d > MAX_LOCAL_RANGE_M:
            raise InputError(f"target is {d / 1000:.1f} km from the start; the local tangent plane "
                             f"is used up to {MAX_LOCAL_RANGE_M / 1000:g} km",
                             source=root.source, field=f"targets[{i}]", value={"lat": lat, "lon": lon})
        out.append(Target(name, lat, lon))
    return tuple(out)


def _planner(root: _Node) -> PlannerOptions:
    p = root.child("planner", {"step_rad", "algorithm", "time_limit_s", "lookback", "turn_radius"},
                   required=False)
    d = PlannerOptions()
    if p is None:
        return d
    lookback = None
    if p.has("lookback"):
        lb = p.data["lookback"]
        rng = RANGES["planner.lookback"]
        if isinstance(lb, bool) or not isinstance(lb, int) or not rng.contains(lb):
            raise p.error("lookback", f"must be an integer in {rng.text()}", lb)
        lookback = lb
    return PlannerOptions(step_rad=p.num("step_rad", d.step_rad, minimum=0.05, maximum=math.pi / 2),
                          algorithm=p.choice("algorithm", d.algorithm, ALGORITHMS),
                          time_limit_s=p.num("time_limit_s", d.time_limit_s, positive=True,
                                             maximum=3600.0),
                          lookback=lookback, turn_radius=_turn_radius(p, d.turn_radius))


def _turn_radius(p: _Node, default: str | float) -> str | float:
    if not p.has("turn_radius"):
        return default
    v = p.data["turn_radius"]
    if isinstance(v, str) and v.lower() in ("guidance", "tight"):
        return v.lower()
    if isinstance(v, str) or isinstance(v, bool):
        rng = RANGES["planner.turn_radius"]
        raise p.error("turn_radius", f"must be guidance, tight or a radius in {rng.text()}", v)
    return p.num("turn_radius")


def _wind(root: _Node) -> MissionWind:
    w = root.child("wind", {"speed_m_s", "from_deg", "direction_margin_deg", "speed_margin_m_s"}, required=False)
    if w is None:
        return MissionWind()
    return MissionWind(speed_m_s=w.num("speed_m_s"), from_deg=w.num("from_deg", 0.0) % 360.0,
                       direction_margin_deg=w.num("direction_margin_deg", 0.0),
                       speed_margin_m_s=w.num("speed_margin_m_s", 0.0))


def _waypoint_options(root: _Node) -> WaypointOptions:
    w = root.child("waypoints", {"acceptance_radius_m", "cross_track_tolerance_m", "max_spacing_deg"},
                   required=False)
    d = WaypointOptions()
    if w is None:
        return d
    return WaypointOptions(
        acceptance_radius_m=w.opt_num("acceptance_radius_m", positive=True, maximum=255.0),
        cross_track_tolerance_m=w.num("cross_track_tolerance_m", d.cross_track_tolerance_m,
                                      positive=True),
        max_spacing_deg=w.num("max_spacing_deg", d.max_spacing_deg, minimum=1.0, maximum=45.0))


def _mission_options(root: _Node) -> MissionOptions:
    m = root.child("mission", {"autopilot", "takeoff", "takeoff_pitch_deg", "end", "camera_trigger"},
                   required=False)
    d = MissionOptions()
    if m is None:
        return d
    return MissionOptions(autopilot=m.choice("autopilot", d.autopilot, AUTOPILOTS),
                          takeoff=m.boolean("takeoff", d.takeoff),
                          takeoff_pitch_deg=m.num("takeoff_pitch_deg", d.takeoff_pitch_deg,
                                                  minimum=0.0, maximum=45.0),
                          end=m.choice("end", d.end, END_ACTIONS),
                          camera_trigger=m.boolean("camera_trigger", d.camera_trigger))


_TOP = {"schema_version", "name", "description", "vehicle", "guidance", "sensor", "start", "wind",
        "altitude_m", "targets", "planner", "waypoints", "mission"}


def mission_from_dict(data: Any, source: str = "<mission>") -> Mission:
    """Validate a parsed mission file and build a :class:`Mission`.

    Raises
    ------
    InputError
        Naming the file, field path and value (see the module docstring).
    """
    root = _Node(data, "", source, _TOP)
    if not root.has("schema_version"):
        raise root.error("schema_version", f"missing field (this program reads schema_version: "
                                           f"{SCHEMA_VERSION})")
    ver = root.data["schema_version"]
    if isinstance(ver, bool) or ver != SCHEMA_VERSION:
        raise root.error("schema_version", f"unsupported schema version (this program reads "
                                           f"{SCHEMA_VERSION})", ver)
    altitude = root.num("altitude_m", positive=True, maximum=10_000.0)
    start = _start(root)
    frame = LocalFrame(start.lat_deg, start.lon_deg)
    stem = Path(source).stem if source and not source.startswith("<") else "mission"
    return Mission(source=source, name=root.name("name", _default_name(stem)),
                   description=root.description("description", "-"),
                   vehicle=_vehicle(root), guidance=_guidance(root), sensor=_sensor(root, altitude),
                   start=start, altitude_m=altitude, targets=_targets(root, frame),
                   planner=_planner(root), waypoints=_waypoint_options(root),
                   mission=_mission_options(root), wind=_wind(root))


def load_mission(path: str | os.PathLike[str]) -> Mission:
    """Read and validate a mission file.

    Parameters
    ----------
    path : path-like
        YAML mission file (docs/MISSIONS.md).

    Raises
    ------
    InputError
        The file cannot be read or parsed, or any field is bad.
    """
    src = str(path)
    data = read_yaml(path)
    if data is None:
        raise InputError("file is empty", source=src)
    return mission_from_dict(data, source=src)
