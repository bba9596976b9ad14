"""The mission file as frozen values (schema version 1); see docs/MISSIONS.md.

:func:`lrta_mav.mission.loader.load_mission` builds these from a YAML file and is the only
place that validates; everything downstream may trust them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SCHEMA_VERSION = 1

#: ArduPlane firmware defaults for the guidance parameters the turn-radius rule needs.
ARDUPLANE_NAVL1_PERIOD = 17.0
ARDUPLANE_NAVL1_DAMPING = 0.75
ARDUPLANE_WP_RADIUS_M = 90.0

#: Longest mission or target name [characters] (names go into file names' neighbours, KML,
#: GeoJSON, the map title and the terminal).
MAX_NAME_CHARS = 64
#: Longest free-text ``description`` [characters].
MAX_DESCRIPTION_CHARS = 2000
#: Most mission items a plan may make (MAVLink counts items in 16 bits; autopilots hold far fewer:
#: ArduPilot boards without an SD card about 700).
MAX_MISSION_ITEMS = 2000


@dataclass(frozen=True)
class FieldRange:
    """The physical range of a numeric mission-file field: ``low .. high`` in ``unit``.

    ``low_open`` excludes ``low`` itself. This table is the one home of every range: the loader
    checks against it and docs/MISSIONS.md lists it (a test holds the two equal).
    """

    low: float
    high: float
    unit: str
    low_open: bool = False

    def contains(self, v: float) -> bool:
        return (v > self.low if self.low_open else v >= self.low) and v <= self.high

    def text(self) -> str:
        lo = "(" if self.low_open else "["
        return f"{lo}{self.low:g}, {self.high:g}] {self.unit}".rstrip()


#: Every numeric field of a mission file (list items as ``targets[]``), with its physical range.
RANGES: dict[str, FieldRange] = {
    "altitude_m": FieldRange(1.0, 10_000.0, "m above home"),
    "vehicle.airspeed_m_s": FieldRange(3.0, 100.0, "m/s"),
    "vehicle.bank_limit_deg": FieldRange(5.0, 85.0, "deg"),
    "vehicle.min_turn_radius_m": FieldRange(5.0, 5000.0, "m"),
    "vehicle.turn_radius_margin": FieldRange(0.0, 2.0, "(fraction)"),
    "vehicle.wind_m_s": FieldRange(0.0, 50.0, "m/s"),
    "vehicle.climb_rate_m_s": FieldRange(0.5, 50.0, "m/s"),
    "guidance.NAVL1_PERIOD": FieldRange(1.0, 60.0, "s"),
    "guidance.NAVL1_DAMPING": FieldRange(0.6, 1.0, ""),
    "guidance.WP_RADIUS": FieldRange(1.0, 32767.0, "m"),
    "guidance.RTL_RADIUS": FieldRange(-32767.0, 32767.0, "m (sign: direction; 0 = WP_LOITER_RAD)"),
    "guidance.YAW2SRV_DAMP": FieldRange(0.0, 2.0, ""),
    "guidance.YAW2SRV_INT": FieldRange(0.0, 2.0, ""),
    "guidance.YAW2SRV_SLIP": FieldRange(0.0, 4.0, ""),
    "sensor.length_m": FieldRange(1.0, 10_000.0, "m"),
    "sensor.width_m": FieldRange(1.0, 10_000.0, "m"),
    "sensor.camera.fov_along_deg": FieldRange(1.0, 170.0, "deg"),
    "sensor.camera.fov_across_deg": FieldRange(1.0, 170.0, "deg"),
    "sensor.planning_margin_m": FieldRange(0.0, 5000.0, "m"),
    "start.lat": FieldRange(-90.0, 90.0, "deg"),
    "start.lon": FieldRange(-180.0, 180.0, "deg"),
    "start.heading_deg": FieldRange(-360.0, 360.0, "deg"),
    "start.lead_in_m": FieldRange(0.0, 10_000.0, "m", low_open=True),
    "start.takeoff_leg_m": FieldRange(0.0, 10_000.0, "m", low_open=True),
    "start.home.lat": FieldRange(-90.0, 90.0, "deg"),
    "start.home.lon": FieldRange(-180.0, 180.0, "deg"),
    "start.home.alt_amsl_m": FieldRange(-500.0, 9000.0, "m"),
    "targets[].lat": FieldRange(-90.0, 90.0, "deg"),
    "targets[].lon": FieldRange(-180.0, 180.0, "deg"),
    "planner.step_rad": FieldRange(0.05, math.pi / 2, "rad"),
    "planner.time_limit_s": FieldRange(0.0, 3600.0, "s", low_open=True),
    "planner.lookback": FieldRange(0.0, 20.0, "moves (integer)"),
    "planner.turn_radius": FieldRange(1.0, 100_000.0, "m (or guidance / tight)"),
    "wind.speed_m_s": FieldRange(0.0, 40.0, "m/s"),
    "wind.from_deg": FieldRange(-360.0, 360.0, "deg (the direction it blows FROM)"),
    "wind.direction_margin_deg": FieldRange(0.0, 180.0, "deg (either side of from_deg)"),
    "wind.speed_margin_m_s": FieldRange(0.0, 20.0, "m/s (either side of speed_m_s)"),
    "waypoints.acceptance_radius_m": FieldRange(1.0, 255.0, "m"),
    "waypoints.cross_track_tolerance_m": FieldRange(0.5, 1000.0, "m"),
    "waypoints.max_spacing_deg": FieldRange(1.0, 45.0, "deg"),
    "mission.takeoff_pitch_deg": FieldRange(0.0, 45.0, "deg"),
}

AUTOPILOTS = ("ardupilot", "px4")
END_ACTIONS = ("rtl", "loiter", "none")
ALGORITHMS = ("lrta", "nilrta", "astar")


@dataclass(frozen=True)
class Vehicle:
    """Airframe limits.

    Attributes
    ----------
    airspeed_m_s : float
        Cruise airspeed [m/s].
    bank_limit_deg : float or None
        Bank (roll) limit [deg] (ArduPlane ``ROLL_LIMIT_DEG``); ``None`` when
        ``min_turn_radius_m`` is given instead.
    min_turn_radius_m : float or None
        Tightest turn the airframe can fly [m], instead of a bank limit.
    turn_radius_margin : float
        Fraction added to the planning radius (0.1 = 10 % larger).
    wind_m_s : float
        Strongest expected wind [m/s]; added to the airspeed for the guidance (L1) distance.
    climb_rate_m_s : float
        Climb rate during take-off [m/s] (ArduPlane ``TECS_CLMB_MAX``, default 5).
    """

    airspeed_m_s: float
    bank_limit_deg: float | None
    min_turn_radius_m: float | None
    turn_radius_margin: float = 0.1
    wind_m_s: float = 0.0
    climb_rate_m_s: float = 5.0


@dataclass(frozen=True)
class Guidance:
    """Autopilot guidance settings (ArduPlane names; ArduPlane defaults when not given).

    Attributes
    ----------
    navl1_period_s : float
        ``NAVL1_PERIOD`` [s].
    navl1_damping : float
        ``NAVL1_DAMPING`` [-].
    wp_radius_m : float
        ``WP_RADIUS`` [m].
    rtl_radius_m : float or None
        ``RTL_RADIUS`` [m] (positive: clockwise); ``None`` = chosen by the plan (a circle round
        home the airframe flies with spare bank in the planned wind, docs/MISSIONS.md).
    yaw2srv_damp, yaw2srv_int, yaw2srv_slip : float
        ArduPlane's sideslip controller (``YAW2SRV_DAMP``, ``YAW2SRV_INT``, ``YAW2SRV_SLIP``; 0 =
        off, the firmware default). All three above 0: the plan assumes coordinated turns.
    """

    navl1_period_s: float = ARDUPLANE_NAVL1_PERIOD
    navl1_damping: float = ARDUPLANE_NAVL1_DAMPING
    wp_radius_m: float = ARDUPLANE_WP_RADIUS_M
    rtl_radius_m: float | None = None
    yaw2srv_damp: float = 0.0
    yaw2srv_int: float = 0.0
    yaw2srv_slip: float = 0.0


@dataclass(frozen=True)
class Sensor:
    """Downward rectangular footprint, centred beneath the vehicle.

    Attributes
    ----------
    length_m, width_m : float
        Footprint along / across the heading [m].
    camera_fov_along_deg, camera_fov_across_deg : float or None
        The camera field of view the footprint was derived from, if any [deg].
    planning_margin_m : float or None
        The planner plans with the footprint shrunk by this much on every side [m], so that the
        aircraft flying outside the planned arcs still sees every target; ``None`` = automatic
        (the expected excess of the flown radius, see docs/MISSIONS.md).
    """

    length_m: float
    width_m: float
    camera_fov_along_deg: float | None = None
    camera_fov_across_deg: float | None = None
    planning_margin_m: float | None = None

    @staticmethod
    def from_camera(fov_along_deg: float, fov_across_deg: float, altitude_m: float,
                    planning_margin_m: float | None = None) -> Sensor:
        """Footprint of a nadir camera at height ``altitude_m`` over flat ground [m]."""
        return Sensor(length_m=2.0 * altitude_m * math.tan(math.radians(fov_along_deg) / 2.0),
                      width_m=2.0 * altitude_m * math.tan(math.radians(fov_across_deg) / 2.0),
                      camera_fov_along_deg=fov_along_deg, camera_fov_across_deg=fov_across_deg,
                      planning_margin_m=planning_margin_m)


@dataclass(frozen=True)
class Home:
    """Launch point. ``alt_amsl_m`` is the ground altitude above mean sea level [m]."""

    lat_deg: float
    lon_deg: float
    alt_amsl_m: float = 0.0


@dataclass(frozen=True)
class Start:
    """Where the planned path begins.

    Attributes
    ----------
    lat_deg, lon_deg : float
        Start position [deg] (the tangent-plane origin).
    heading_deg : float
        Heading at the start [deg], clockwise from North.
    lead_in_m : float or None
        Length of the straight lead-in leg flown before the start [m]; ``None`` = default.
    home : Home or None
        Launch point when the start was given as home + take-off leg.
    takeoff_leg_m : float or None
        Distance from home to the start along ``heading_deg`` [m] (home form only).
    """

    lat_deg: float
    lon_deg: float
    heading_deg: float
    lead_in_m: float | None = None
    home: Home | None = None
    takeoff_leg_m: float | None = None


@dataclass(frozen=True)
class Target:
    """A ground target: ``name`` and position [deg]."""

    name: str
    lat_deg: float
    lon_deg: float


@dataclass(frozen=True)
class PlannerOptions:
    """Search options: ``step_rad`` (dpsi), ``algorithm``, ``time_limit_s`` [s], ``lookback``.

    ``lookback`` ``None`` means docs/PLANNER.md's default (2 for ``step_rad < 0.5``, else 0).
    ``turn_radius``: ``guidance``, ``tight`` or a radius [m] (docs/MISSIONS.md, "Turn radius").
    """

    step_rad: float = 0.2
    algorithm: str = "nilrta"
    time_limit_s: float = 20.0
    lookback: int | None = None
    turn_radius: str | float = "tight"


@dataclass(frozen=True)
class WaypointOptions:
    """Waypoint generation.

    Attributes
    ----------
    acceptance_radius_m : float or None
        Largest acceptance radius any item may carry [m]; ``None`` = the guidance ``WP_RADIUS``.
    cross_track_tolerance_m : float
        Largest allowed distance between a straight leg and the planned arc it replaces [m].
    max_spacing_deg : float
        Largest heading change between arc waypoints [deg] (15 = the calibrated spacing).
    """

    acceptance_radius_m: float | None = None
    cross_track_tolerance_m: float = 5.0
    max_spacing_deg: float = 15.0


@dataclass(frozen=True)
class MissionOptions:
    """What the mission file becomes on the autopilot.

    Attributes
    ----------
    autopilot : str
        ``ardupilot`` (home item at seq 0) or ``px4``.
    takeoff : bool
        Add a ``NAV_TAKEOFF`` item.
    takeoff_pitch_deg : float
        Take-off pitch [deg] (param1 of ``NAV_TAKEOFF``).
    end : str
        ``rtl``, ``loiter`` (unlimited, at the end of the path) or ``none``.
    camera_trigger : bool
        Add a ``DO_DIGICAM_CONTROL`` item where each target first comes into view.
    """

    autopilot: str = "ardupilot"
    takeoff: bool = True
    takeoff_pitch_deg: float = 15.0
    end: str = "rtl"
    camera_trigger: bool = False


@dataclass(frozen=True)
class MissionWind:
    """The steady wind a mission is planned and flown in (mission file ``wind:``).

    Attributes
    ----------
    speed_m_s : float
        Wind speed [m/s] (range: ``RANGES["wind.speed_m_s"]``).
    from_deg : float
        Direction the wind blows FROM, degrees clockwise from true North (meteorological; the
        convention of ArduPilot's SIM_WIND_DIR and WIND message), kept in [0, 360).
    direction_margin_deg, speed_margin_m_s : float
        How roughly the wind is known: it may blow from ``from_deg +- direction_margin_deg`` at
        ``speed_m_s +- speed_margin_m_s`` [deg, m/s]; the plan is checked in the flight model across
        that range (:mod:`lrta_mav.mission.windrange`). 0: the wind is known.
    """

    speed_m_s: float = 0.0
    from_deg: float = 0.0
    direction_margin_deg: float = 0.0
    speed_margin_m_s: float = 0.0

    def velocity_en_m_s(self) -> tuple[float, float]:
        """The air mass's velocity, East and North [m/s] (the direction it blows TO)."""
        a = math.radians(self.from_deg)
        return -self.speed_m_s * math.sin(a), -self.speed_m_s * math.cos(a)


@dataclass(frozen=True)
class Mission:
    """A validated mission file.

    Attributes
    ----------
    source : str
        Path of the file as given.
    name : str
        Mission name (the file stem unless given).
    altitude_m : float
        Flight altitude relative to home [m].
    """

    source: str
    name: str
    description: str
    vehicle: Vehicle
    guidance: Guidance
    sensor: Sensor
    start: Start
    altitude_m: float
    targets: tuple[Target, ...]
    planner: PlannerOptions
    waypoints: WaypointOptions
    mission: MissionOptions
    wind: MissionWind = MissionWind()
