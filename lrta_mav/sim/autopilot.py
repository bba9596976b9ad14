"""A small ArduPlane-like autopilot flying a list of mission items over the flight model.

:class:`Simulator` holds the vehicle state and the mission sequencer. Each :meth:`Simulator.step`
advances the integration by ``dt`` (50 Hz by default); every ``1 / nav_rate_hz`` it runs the
navigation update as ArduPlane's ``navigate()`` task does (10 Hz): the L1 guidance for the
current item and the item's completion check. Commands flown:

- ``NAV_TAKEOFF``: climb on the take-off heading, wings level, until the item's altitude.
  The next leg starts from where the climb ended (no cross-track, as ArduPlane).
- ``NAV_WAYPOINT``: L1 along the leg from the previous waypoint (from where the vehicle is when
  it is already past the waypoint's finish line as the leg starts, as ArduPlane's
  ``set_next_WP``). Done when the vehicle is
  within the acceptance distance (the item's param2 if > 0, else
  ``min(WP_RADIUS, L1) * min(|turn|, 90) / 90`` with ``turn`` the heading change to the next
  leg: ArduPlane's turn anticipation) or when it has crossed the line through the waypoint
  perpendicular to the leg. A positive param3 (pass-by distance) moves the aim point past the
  waypoint along the leg and disables the acceptance radius.
- ``NAV_LOITER_UNLIM`` / ``NAV_LOITER_TURNS`` / ``NAV_LOITER_TIME``: circle the item
  (param3 radius, sign = direction; ``WP_LOITER_RAD`` when 0); unlimited loiters end the
  flight after :attr:`SimConfig.rtl_laps` circles.
- ``NAV_RETURN_TO_LAUNCH`` (and the end of the mission, as ArduPlane does): circle home at
  ``WP_LOITER_RAD``; the flight ends after :attr:`SimConfig.rtl_laps` circles.
- Any other command (``DO_*``, camera items) is passed over at once.

Every completed navigation item yields a ``reached`` event (-> ``MISSION_ITEM_REACHED``), every
change of the current item a ``current`` event (-> ``MISSION_CURRENT``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, replace

from lrta_mav.errors import EnvelopeError, InputError
from lrta_mav.geo import LocalFrame
from lrta_mav.guidance import GRAVITY_M_S2
from lrta_mav.items import (
    MAV_CMD_NAV_LAND,
    MAV_CMD_NAV_LOITER_TIME,
    MAV_CMD_NAV_LOITER_TURNS,
    MAV_CMD_NAV_LOITER_UNLIM,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    MAV_FRAME_GLOBAL,
    MAV_FRAME_GLOBAL_INT,
    MissionItem,
    has_home_item,
    mission_home,
)
from lrta_mav.sim.config import DYNAMICS, SimConfig
from lrta_mav.sim.l1 import L1Controller, past_finish_line, turn_distance
from lrta_mav.sim.sitl_plane import SitlPlaneParams, SitlPlaneVehicle

_TWO_PI = 2 * math.pi

_LOITERS = (MAV_CMD_NAV_LOITER_UNLIM, MAV_CMD_NAV_LOITER_TURNS, MAV_CMD_NAV_LOITER_TIME)
_NAV = (MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_TAKEOFF, MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_CMD_NAV_LAND,
        *_LOITERS)
_GLOBAL_FRAMES = (MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_INT)  # altitude above mean sea level


@dataclass(frozen=True)
class Event:
    """Something the autopilot reports once.

    Attributes
    ----------
    t_s : float
        Flight time [s].
    kind : str
        ``"current"`` (new current item), ``"reached"`` (item completed) or ``"text"``.
    seq : int
        Mission item index (-1 for ``text``).
    text : str
        Human-readable message (``STATUSTEXT``), may be empty.
    """

    t_s: float
    kind: str
    seq: int
    text: str = ""


@dataclass(frozen=True)
class State:
    """Vehicle state at one instant (local North/East about home).

    Attributes
    ----------
    t_s : float
        Flight time [s].
    north_m, east_m : float
        Position [m].
    alt_m : float
        Altitude above home [m].
    vn_m_s, ve_m_s, vz_m_s : float
        Ground velocity North, East, Down [m/s].
    yaw_rad, roll_rad, pitch_rad : float
        Attitude [rad] (yaw = body heading, clockwise from North: the air-velocity direction
        turned by the sideslip in a bank, :attr:`AircraftParams.sideslip_per_roll`).
    roll_rate_rad_s, yaw_rate_rad_s : float
        Body rates [rad/s].
    airspeed_m_s : float
        True airspeed [m/s].
    current_seq : int
        Current mission item.
    crosstrack_m : float
        Last L1 cross-track error [m].
    wp_dist_m : float
        Distance to the current target [m].
    target_bearing_deg : float
        Bearing to the current target [deg].
    """

    t_s: float
    north_m: float
    east_m: float
    alt_m: float
    vn_m_s: float
    ve_m_s: float
    vz_m_s: float
    yaw_rad: float
    roll_rad: float
    pitch_rad: float
    roll_rate_rad_s: float
    yaw_rate_rad_s: float
    airspeed_m_s: float
    current_seq: int
    crosstrack_m: float
    wp_dist_m: float
    target_bearing_deg: float


@dataclass(frozen=True)
class _Cmd:
    seq: int
    command: int
    n: float
    e: float
    alt: float
    p1: float
    p2: float
    p3: float


class Simulator:
    """Vehicle + autopilot flying ``items``.

    Parameters
    ----------
    items : sequence of MissionItem
        The mission, seq 0, 1, 2, ... (ArduPilot home at seq 0 is recognised and skipped).
    config : SimConfig
        Airframe, guidance, wind and timing.
    source : str
        Name of the mission for error messages.

    Raises
    ------
    InputError
        The mission has no positioned item, or no navigation item to fly.
    """

    def __init__(self, items: Sequence[MissionItem], config: SimConfig | None = None,
                 source: str = "<mission>") -> None:
        self.config = config or SimConfig()
        self.home = mission_home(items, source)
        self.frame = LocalFrame(self.home.lat_deg, self.home.lon_deg)
        self._cmds = self._prepare(items)
        if not any(c.command in _NAV for c in self._cmds):
            raise InputError("mission has no navigation item (takeoff, waypoint, loiter, RTL) to fly",
                             source=source)
        g = self.config.guidance
        self.l1 = L1Controller(g, self.config.l1_gain)
        self._eta = self.config.turn_efficiency
        ac = self.config.aircraft
        self.t_s = 0.0
        self.n = 0.0
        self.e = 0.0
        self.alt = 0.0
        self.v_air = ac.airspeed_m_s
        self.roll = 0.0
        self.roll_rate = 0.0
        self.yaw_rate = 0.0
        self._roll_delay_steps = max(0, round(ac.roll_delay_s / self.config.dt_s))
        self._roll_dem: deque[float] = deque()
        self.vz = 0.0
        self.lat_acc = 0.0
        self.target_alt = 0.0
        self.done = False
        self.end_reason = ""
        self.events: list[Event] = []
        self._steps = 0
        self._nav_every = max(1, round(1.0 / (self.config.nav_rate_hz * self.config.dt_s)))
        self._wind = self.config.wind.velocity_ne()
        # per-step constants of :meth:`step` (the configuration is frozen)
        self._dt = self.config.dt_s
        self._roll_lim = math.radians(g.roll_limit_deg)
        self._rate_lim = math.radians(ac.roll_rate_limit_deg_s)
        self._roll_tau = max(ac.roll_time_constant_s, self._dt)
        self._idx = -1
        self._prev = (0.0, 0.0)
        self._next = (0.0, 0.0)
        self._crosstrack_next = True
        self._turn_angle = 90.0
        self._loiter_sum = 0.0
        self._loiter_last: float | None = None
        self._loiter_t0: float | None = None
        self._in_rtl = False
        self._wp_dist = 0.0
        self._target_bearing = 0.0
        first_nav = next(c for c in self._cmds if c.command in _NAV)
        if first_nav.command == MAV_CMD_NAV_TAKEOFF or first_nav.command == MAV_CMD_NAV_RETURN_TO_LAUNCH:
            self.alt = 0.0
        else:
            self.alt = first_nav.alt
        self.target_alt = self.alt
        if self.config.start_heading_deg is not None:
            self.yaw = math.radians(self.config.start_heading_deg)
        else:
            tgt = next((c for c in self._cmds if c.command != MAV_CMD_NAV_TAKEOFF and c.command in _NAV
                        and math.hypot(c.n, c.e) > 1.0), None)
            self.yaw = math.atan2(tgt.e, tgt.n) if tgt else 0.0
        self._plane: SitlPlaneVehicle | None = None
        if ac.dynamics == "sitl_plane":
            g = self.config.guidance
            sp = ac.sitl_plane or SitlPlaneParams()
            try:
                self._plane = SitlPlaneVehicle(
                    replace(sp, physics_rate_hz=ac.physics_rate_hz, climb_rate_m_s=ac.climb_rate_m_s,
                            sink_rate_m_s=ac.sink_rate_m_s),
                    (g.yaw2srv_damp, g.yaw2srv_int, g.yaw2srv_slip),
                    self.home.alt_amsl_m if sp.home_amsl_m is None else sp.home_amsl_m, self.alt, self.yaw,
                    ac.airspeed_m_s, self._wind, self.config.dt_s, tas_per_eas=ac.tas_ratio)
            except ValueError as exc:  # no trim: outside the SITL plane's envelope
                raise EnvelopeError(f"the SITL plane port cannot fly {ac.airspeed_m_s:g} m/s: {exc}",
                                    source=source, field="dynamics", value=ac.dynamics) from None
        elif ac.dynamics != "point_mass":
            raise InputError(f"unknown dynamics {ac.dynamics!r} ({', '.join(DYNAMICS)})", source=source)
        self._start = 1 if has_home_item(items) else 0
        self._begin(self._start)

    # ----------------------------------------------------------------- mission
    def _prepare(self, items: Sequence[MissionItem]) -> list[_Cmd]:
        out = []
        for it in items:
            if it.lat_deg or it.lon_deg:
                e, n = self.frame.to_local(it.lat_deg, it.lon_deg)
                ne = (float(n), float(e))
            else:
                ne = (math.nan, math.nan)
            alt = it.alt_m - self.home.alt_amsl_m if it.frame in _GLOBAL_FRAMES else it.alt_m
            out.append(_Cmd(it.seq, it.command, ne[0], ne[1], alt, it.param1, it.param2, it.param3))
        return out

    def _emit(self, kind: str, seq: int, text: str = "") -> None:
        self.events.append(Event(self.t_s, kind, seq, text))

    def _next_nav(self, i: int) -> _Cmd | None:
        for c in self._cmds[i + 1:]:
            if c.command in _NAV:
                return c
        return None

    def _begin(self, i: int) -> None:
        """Make item ``i`` current (skipping non-navigation items)."""
        while i < len(self._cmds) and self._cmds[i].command not in _NAV:
            i += 1
        if i >= len(self._cmds):
            self._start_rtl(mission_end=True)
            return
        self._idx = i
        c = self._cmds[i]
        self._emit("current", c.seq)
        self._loiter_sum = 0.0
        self._loiter_last = None
        self._loiter_t0 = None
        here = (self.n, self.e)
        if c.command == MAV_CMD_NAV_TAKEOFF:
            self.target_alt = c.alt
            self._next = here
            self._crosstrack_next = False
            return
        if c.command == MAV_CMD_NAV_RETURN_TO_LAUNCH:
            self._start_rtl(mission_end=False)
            return
        loc = (c.n, c.e) if not math.isnan(c.n) else here
        if c.alt or c.command != MAV_CMD_NAV_LAND:
            self.target_alt = c.alt if c.alt else self.target_alt
        if self._crosstrack_next:
            self._prev = self._next
        else:
            self._prev = here
            self._crosstrack_next = True
        self._next = loc
        if past_finish_line(self._prev, self._next, here):
            # ArduPlane (Plane::set_next_WP): already past the new waypoint's finish line when its
            # leg starts, the leg starts here instead, so the waypoint is flown to (not passed at
            # once). Waypoints closer than the turn can make the aircraft turn back: a loop.
            self._prev = here
        self._turn_angle = 90.0
        nxt = self._next_nav(i)
        if c.command == MAV_CMD_NAV_WAYPOINT and nxt is not None and nxt.command == MAV_CMD_NAV_WAYPOINT \
                and not math.isnan(nxt.n):
            b1 = math.atan2(loc[1] - self._prev[1], loc[0] - self._prev[0])
            b2 = math.atan2(nxt.e - loc[1], nxt.n - loc[0])
            self._turn_angle = math.degrees(math.remainder(b2 - b1, 2 * math.pi))

    def _start_rtl(self, mission_end: bool) -> None:
        self._in_rtl = True
        self._loiter_sum = 0.0
        self._loiter_last = None
        if mission_end:
            self._idx = len(self._cmds)
            self._emit("text", -1, "Mission complete, changing mode to RTL")
        self._prev = (self.n, self.e)
        self._next = (0.0, 0.0)

    def _complete(self, text: str) -> None:
        c = self._cmds[self._idx]
        if text:
            self._emit("text", -1, text)
        self._emit("reached", c.seq)
        self._begin(self._idx + 1)

    @property
    def current_seq(self) -> int:
        """The current mission item (the RTL item, or the last item once the mission has ended)."""
        if 0 <= self._idx < len(self._cmds):
            return self._cmds[self._idx].seq
        return self._cmds[-1].seq if self._cmds else 0

    # ------------------------------------------------------------------ guidance
    def _loiter_progress(self, centre: tuple[float, float], radius: float) -> float:
        """Circles flown round ``centre`` since the loiter began (counted once near the circle)."""
        ang = math.atan2(self.e - centre[1], self.n - centre[0])
        d = math.hypot(self.n - centre[0], self.e - centre[1])
        if d > 1.5 * radius + 20.0 and self._loiter_last is None:
            return 0.0
        if self._loiter_last is not None:
            self._loiter_sum += abs(math.remainder(ang - self._loiter_last, 2 * math.pi))
        else:
            self._loiter_t0 = self.t_s
        self._loiter_last = ang
        return self._loiter_sum / (2 * math.pi)

    def _navigate(self, dt: float) -> None:
        g = self.config.guidance
        pos = (self.n, self.e)
        vel = self._ground_velocity()
        if self._in_rtl:
            r = abs(g.rtl_circle_radius_m) * self.config.aircraft.loiter_radius_scale
            d = 1 if g.rtl_circle_radius_m >= 0 else -1
            self.lat_acc = self.l1.loiter((0.0, 0.0), r, d, pos, vel, self.yaw)
            self._set_target((0.0, 0.0))
            if self._loiter_progress((0.0, 0.0), r) >= self.config.rtl_laps:
                self.done = True
                self.end_reason = "rtl"
            return
        c = self._cmds[self._idx]
        if c.command == MAV_CMD_NAV_TAKEOFF:
            self.lat_acc = 0.0
            self._wp_dist = 0.0
            if self.alt >= c.alt - 0.5:
                self._next = pos
                self._complete("Takeoff complete")
            return
        if c.command in _LOITERS:
            radius = (abs(c.p3) if c.p3 else abs(g.loiter_radius_m)) * self.config.aircraft.loiter_radius_scale
            d = -1 if c.p3 < 0 else 1
            self.lat_acc = self.l1.loiter(self._next, radius, d, pos, vel, self.yaw)
            self._set_target(self._next)
            laps = self._loiter_progress(self._next, radius)
            if c.command == MAV_CMD_NAV_LOITER_TURNS and laps >= max(c.p1, 0.0):
                self._complete("")
            elif c.command == MAV_CMD_NAV_LOITER_TIME and self._loiter_t0 is not None \
                    and self.t_s - self._loiter_t0 >= c.p1:
                self._complete("")
            elif c.command == MAV_CMD_NAV_LOITER_UNLIM and laps >= self.config.rtl_laps:
                self.done = True
                self.end_reason = "loiter"
            return
        # NAV_WAYPOINT / NAV_LAND: fly the leg
        aim = self._next
        passby = max(0.0, min(c.p3, 255.0))
        if passby > 0:
            dn, de = aim[0] - self._prev[0], aim[1] - self._prev[1]
            ll = math.hypot(dn, de)
            if ll > 0:
                aim = (aim[0] + dn / ll * passby, aim[1] + de / ll * passby)
        self.lat_acc = self.l1.waypoint(self._prev, aim, pos, vel, self.yaw, dt)
        self._set_target(aim)
        if c.command == MAV_CMD_NAV_LAND:
            if self._wp_dist < 10.0 or past_finish_line(self._prev, aim, pos):
                self._complete("Land point reached")
                self.done = True
                self.end_reason = "land"
            return
        if passby > 0:
            accept = 0.0
        elif c.p2 > 0:
            accept = min(c.p2, 255.0)
        else:
            accept = turn_distance(g.wp_radius_m, self.l1.l1_dist_m, self._turn_angle)
        if self._wp_dist <= accept:
            self._complete(f"Reached waypoint #{c.seq} dist {round(self._wp_dist)}m")
        elif past_finish_line(self._prev, aim, pos):
            self._complete(f"Passed waypoint #{c.seq} dist {round(self._wp_dist)}m")

    def _set_target(self, tgt: tuple[float, float]) -> None:
        dn, de = tgt[0] - self.n, tgt[1] - self.e
        self._wp_dist = math.hypot(dn, de)
        self._target_bearing = math.degrees(math.atan2(de, dn)) % 360.0

    # ------------------------------------------------------------------ physics
    def _ground_velocity(self) -> tuple[float, float]:
        if self._plane is not None:
            v = self._plane.body.vel
            return v[0], v[1]
        return (self.v_air * math.cos(self.yaw) + self._wind[0],
                self.v_air * math.sin(self.yaw) + self._wind[1])

    def step(self) -> list[Event]:
        """Advance one integration step; return the events it produced.

        The hot loop of every simulated flight: constants are taken from ``__init__`` and the
        clamps are written out, with the same arithmetic as ``max(lo, min(hi, x))``.
        """
        if self.done:
            return []
        events = self.events
        n_before = len(events)
        dt = self._dt
        ac = self.config.aircraft
        if self._steps % self._nav_every == 0:
            self._navigate(dt * self._nav_every)
            if self.done:
                return events[n_before:]
        self._steps += 1
        lim = self._roll_lim
        roll_dem = math.atan(self.lat_acc / GRAVITY_M_S2)
        if self._plane is not None:
            # AP_L1_Control::nav_roll_cd: cos(pitch) atan(a / g), then ArduPlane's roll limit
            roll_dem *= math.cos(self._plane.body.euler()[1])
            roll_dem = roll_dem if roll_dem < lim else lim
            roll_dem = roll_dem if roll_dem > -lim else -lim
            self._step_plane(roll_dem)
            return events[n_before:] if len(events) > n_before else []
        roll_dem = roll_dem if roll_dem < lim else lim
        roll_dem = roll_dem if roll_dem > -lim else -lim
        if self._roll_delay_steps:  # dead time: the demand of that many steps ago (none before)
            self._roll_dem.append(roll_dem)
            roll_dem = self._roll_dem.popleft() if len(self._roll_dem) > self._roll_delay_steps else 0.0
        rmax = self._rate_lim
        roll = self.roll
        if ac.roll_natural_freq_rad_s > 0:
            w = ac.roll_natural_freq_rad_s
            acc = w * w * (roll_dem - roll) - 2.0 * ac.roll_damping * w * self.roll_rate
            rate = self.roll_rate + acc * dt
        else:
            rate = (roll_dem - roll) / self._roll_tau
        rate = rate if rate < rmax else rmax
        rate = rate if rate > -rmax else -rmax
        roll += rate * dt
        self.roll = roll
        self.roll_rate = rate
        v_air = ac.airspeed_m_s * (1.0 + ac.turn_speed_gain * (1.0 / math.cos(roll) - 1.0))
        self.v_air = v_air
        side = ac.turn_rate_scale_right if roll > 0 else ac.turn_rate_scale_left
        yaw_rate = self._eta * side * GRAVITY_M_S2 * math.tan(roll) / (1.0 if 1.0 > v_air else v_air)
        self.yaw_rate = yaw_rate
        yaw = (self.yaw + yaw_rate * dt) % _TWO_PI
        self.yaw = yaw
        wind = self._wind
        self.n += (v_air * math.cos(yaw) + wind[0]) * dt
        self.e += (v_air * math.sin(yaw) + wind[1]) * dt
        climb = (self.target_alt - self.alt) / 2.0
        climb = climb if climb < ac.climb_rate_m_s else ac.climb_rate_m_s
        climb = climb if climb > -ac.sink_rate_m_s else -ac.sink_rate_m_s
        self.alt += climb * dt
        self.vz = -climb
        self.t_s += dt
        if self.t_s >= self.config.max_time_s:
            self.done = True
            self.end_reason = "max_time"
        return events[n_before:] if len(events) > n_before else []

    def _step_plane(self, roll_dem: float) -> None:
        """One step of the ``"sitl_plane"`` vehicle (the controllers and the rigid body)."""
        assert self._plane is not None
        cfg = self.config
        pl = self._plane
        pl.step(roll_dem, self.target_alt, cfg.aircraft.airspeed_m_s)
        b = pl.body
        self.n, self.e, self.alt = b.pos[0], b.pos[1], -b.pos[2]
        self.roll, _, self.yaw = b.euler()
        self.roll_rate = b.gyro[0]
        self.yaw_rate = (b.gyro[1] * math.sin(self.roll) + b.gyro[2] * math.cos(self.roll)) / \
            max(math.cos(b.euler()[1]), 0.1)
        self.v_air = pl.true_airspeed_m_s
        self.vz = b.vel[2]
        self.t_s += cfg.dt_s
        if self.t_s >= cfg.max_time_s:
            self.done = True
            self.end_reason = "max_time"

    def state(self) -> State:
        """The current vehicle state."""
        if self._plane is not None:
            b = self._plane.body
            roll, pitch, yaw = b.euler()
            return State(self.t_s, self.n, self.e, self.alt, b.vel[0], b.vel[1], b.vel[2], yaw, roll, pitch,
                         self.roll_rate, self.yaw_rate, self.v_air, self.current_seq, self.l1.crosstrack_m,
                         self._wp_dist, self._target_bearing)
        vn, ve = self._ground_velocity()
        pitch = math.atan2(-self.vz, max(self.v_air, 1.0))
        body_yaw = (self.yaw - self.config.aircraft.sideslip_per_roll * self.roll) % (2 * math.pi)
        return State(self.t_s, self.n, self.e, self.alt, vn, ve, self.vz, body_yaw, self.roll, pitch,
                     self.roll_rate, self.yaw_rate, self.v_air, self.current_seq, self.l1.crosstrack_m,
                     self._wp_dist, self._target_bearing)
