"""The mock autopilot flies the mission it holds and streams telemetry live.

:class:`MockFlight` attaches the flight model (:class:`lrta_mav.sim.autopilot.Simulator`) to a
running :class:`lrta_mav.mock.autopilot.MockAutopilot` through its extension points: a periodic
tick advances the model and sends the same messages the ``.tlog`` writer records
(``GLOBAL_POSITION_INT``, ``ATTITUDE``, ``MISSION_CURRENT``, ``VFR_HUD``,
``NAV_CONTROLLER_OUTPUT``, ``GPS_RAW_INT``, ``MISSION_ITEM_REACHED``, ``STATUSTEXT``) with
:meth:`MockAutopilot.send`; the HEARTBEAT stays the mock's own, switched to armed/AUTO/active
while flying.

A flight starts with :meth:`MockFlight.fly`, or when the ground station sends
``COMMAND_LONG`` ``MAV_CMD_MISSION_START`` (300) or an arm command (400, param1 = 1); it is
answered with ``COMMAND_ACK``. With ``autostart_s`` it also starts by itself once a newly
uploaded mission has stayed unchanged for that long (uploads write items in place as they
arrive, so a settled list means the upload is over). ``speedup`` runs the model faster than
real time (telemetry keeps its rate in model time, so a 10x flight sends 100 position messages
per wall second). With ``record_path`` the vehicle also keeps its own ``.tlog`` of everything the
flight sent (timestamps in model time from :attr:`SimConfig.start_epoch_s`), written atomically
when the flight ends.
"""

from __future__ import annotations

import os
import struct
import threading
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from lrta_mav.autopilots import ARDUPILOT_NAME
from lrta_mav.errors import LrtaMavError
from lrta_mav.fsutil import write_atomic
from lrta_mav.guidance import PARAM_FIELDS
from lrta_mav.items import MissionItem
from lrta_mav.mock.autopilot import MockAutopilot
from lrta_mav.sim.autopilot import Simulator
from lrta_mav.sim.config import SimConfig
from lrta_mav.sim.telemetry import PLANE_MODE_AUTO, TelemetryEncoder

MAV_CMD_MISSION_START: int = mavlink.MAV_CMD_MISSION_START  # pymavlink's definitions
MAV_CMD_COMPONENT_ARM_DISARM: int = mavlink.MAV_CMD_COMPONENT_ARM_DISARM
MAV_RESULT_ACCEPTED: int = mavlink.MAV_RESULT_ACCEPTED
MAV_RESULT_DENIED: int = mavlink.MAV_RESULT_DENIED
MAV_STATE_ACTIVE: int = mavlink.MAV_STATE_ACTIVE
MAV_STATE_STANDBY: int = mavlink.MAV_STATE_STANDBY
#: base_mode while flying: custom mode, armed, auto, guided, stabilize.
_BASE_MODE_FLYING = 1 | 128 | 4 | 8 | 16


class MockFlight:
    """Flight model attached to a mock autopilot.

    Parameters
    ----------
    mock : MockAutopilot
        The (started or not yet started) mock.
    config : SimConfig, optional
        Airframe, guidance, wind.
    speedup : float
        Model seconds per wall second (> 0).
    tick_s : float
        Wall-clock period of the update [s].
    autostart_s : float or None
        Start flying a newly stored mission once it has been unchanged this long [s]; ``None``:
        only on command. The mission held when this object is made does not count as new.
    record_path : path-like, optional
        Write the flight's telemetry here as a ``.tlog`` when the flight ends.
    max_tick_model_s : float, optional
        Most model time one tick advances [s] (default ``4 * tick_s * speedup``). When the
        machine is slow and ticks come late, the flight runs slower in wall time instead of
        sending a burst of telemetry that a link (UDP buffers) would drop: what the ground
        station receives does not depend on the machine's load.
    """

    def __init__(self, mock: MockAutopilot, config: SimConfig | None = None, speedup: float = 1.0,
                 tick_s: float = 0.05, autostart_s: float | None = None,
                 record_path: str | os.PathLike[str] | None = None,
                 max_tick_model_s: float | None = None) -> None:
        if not speedup > 0:
            raise ValueError("speedup must be positive")
        if autostart_s is not None and not autostart_s >= 0:
            raise ValueError("autostart_s must be >= 0")
        self.mock = mock
        self.config = config or SimConfig()
        self.speedup = speedup
        self.max_tick_model_s = 4.0 * tick_s * speedup if max_tick_model_s is None else max_tick_model_s
        if not self.max_tick_model_s > 0:
            raise ValueError("max_tick_model_s must be positive")
        self._lock = threading.Lock()
        self._sim: Simulator | None = None
        self._enc: TelemetryEncoder | None = None
        self._last_wall: float | None = None
        self._next_sample = 0.0
        self._sample_every = 1.0 / self.config.telemetry_rate_hz
        self.finished = threading.Event()
        self.error: str | None = None
        self.autostart_s = autostart_s
        self.record_path = record_path
        self._records: list[bytes] = []
        self._rec_enc: TelemetryEncoder | None = None
        self._last_flown: tuple[MissionItem, ...] = mock.mission
        self._pending: tuple[tuple[MissionItem, ...], float] | None = None
        mock.add_tick(self._tick, tick_s)
        mock.add_handler(self._on_message)

    @property
    def flying(self) -> bool:
        """True between the start of a flight and its end."""
        return self._sim is not None and not self._sim.done

    @property
    def simulator(self) -> Simulator | None:
        """The model of the current (or last) flight."""
        return self._sim

    def flight_config(self) -> SimConfig:
        """The settings the next flight flies: :attr:`config` with the ArduPlane parameters a ground
        station has written with PARAM_SET since the mock started (``upload --set-params``: NAVL1_*,
        WP_RADIUS, ROLL_LIMIT_DEG, AIRSPEED_CRUISE, RTL_RADIUS, YAW2SRV_*; names of
        :data:`lrta_mav.guidance.PARAM_FIELDS`), as ArduPlane applies them. Other personalities'
        parameter names are served but do not change the flight."""
        cfg = self.config
        if self.mock.personality.profile.name != ARDUPILOT_NAME or not self.mock.param_sets:
            return cfg
        written = {k: v for k, v in self.mock.param_sets if k in PARAM_FIELDS}  # the last write wins
        guidance = cfg.guidance.with_params(written)
        if guidance == cfg.guidance:
            return cfg
        return cfg.with_guidance(guidance, None if "AIRSPEED_CRUISE" in written else cfg.aircraft.airspeed_m_s)

    def fly(self) -> None:
        """Start flying the mock's stored mission now (with :meth:`flight_config`).

        Raises
        ------
        LrtaMavError
            The stored mission cannot be flown (empty, no position, no navigation item).
        """
        items = self.mock.mission
        if not items:
            raise LrtaMavError("the mock autopilot holds no mission to fly")
        sim = Simulator(items, self.flight_config(), source="mock autopilot mission")
        with self._lock:
            self._last_flown = items
            self._sim = sim
            self._enc = TelemetryEncoder(sim.home, self.mock.system_id, self.mock.component_id)
            self._rec_enc = TelemetryEncoder(sim.home, self.mock.system_id, self.mock.component_id)
            self._records = []
            self._last_wall = None
            self._next_sample = 0.0
            self.finished.clear()
            self.error = None
        hb = self.mock.heartbeat_fields
        hb["base_mode"] = _BASE_MODE_FLYING
        hb["custom_mode"] = PLANE_MODE_AUTO
        hb["system_status"] = MAV_STATE_ACTIVE

    def _on_message(self, mock: MockAutopilot, msg: Any) -> None:
        if msg.get_type() != "COMMAND_LONG":
            return
        cmd = int(msg.command)
        if cmd not in (MAV_CMD_MISSION_START, MAV_CMD_COMPONENT_ARM_DISARM):
            return
        if cmd == MAV_CMD_COMPONENT_ARM_DISARM and msg.param1 < 0.5:
            result = MAV_RESULT_ACCEPTED
            with self._lock:
                if self._sim is not None:
                    self._sim.done = True
                    self._sim.end_reason = "disarmed"
            self._finish()
        else:
            try:
                self.fly()
                result = MAV_RESULT_ACCEPTED
            except LrtaMavError as exc:
                self.error = str(exc)
                result = MAV_RESULT_DENIED
        mock.send(mock.mav.command_ack_encode(cmd, result))

    def _finish(self) -> None:
        hb = self.mock.heartbeat_fields
        hb["base_mode"] = 1
        hb["system_status"] = MAV_STATE_STANDBY
        if self.record_path is not None and self._records:
            write_atomic(self.record_path, b"".join(self._records))
        self.finished.set()

    def _record(self, t_s: float, msgs: list[Any]) -> None:
        if self.record_path is None or self._rec_enc is None:
            return
        stamp = struct.pack(">Q", int(round((self.config.start_epoch_s + t_s) * 1e6)))
        for m in msgs:
            self._records.append(stamp + self._rec_enc.pack(m))

    def _maybe_autostart(self, now: float) -> None:
        if self.autostart_s is None or self.flying:
            return
        items = self.mock.mission
        if not items or items == self._last_flown:
            self._pending = None
            return
        if self._pending is None or self._pending[0] != items:
            self._pending = (items, now)
            return
        if now - self._pending[1] >= self.autostart_s:
            self._pending = None
            try:
                self.fly()
            except LrtaMavError as exc:
                self.error = str(exc)
                self._last_flown = items

    def _tick(self, mock: MockAutopilot, now: float) -> None:
        self._maybe_autostart(now)
        with self._lock:
            sim, enc = self._sim, self._enc
            if sim is None or enc is None or sim.done:
                return
            if self._last_wall is None:
                self._last_wall = now
                msgs = [m for ev in sim.events for m in enc.event_messages(ev)]
                msgs += enc.state_messages(sim.state(), heartbeat=False)
                self._record(sim.t_s, [enc.heartbeat(), *msgs])
                self._next_sample = sim.t_s + self._sample_every
            else:
                target = sim.t_s + min((now - self._last_wall) * self.speedup, self.max_tick_model_s)
                self._last_wall = now
                msgs = []
                while sim.t_s < target - 1e-9 and not sim.done:
                    t_ev = sim.t_s
                    new = [m for ev in sim.step() for m in enc.event_messages(ev)]
                    if sim.t_s >= self._next_sample - 1e-9:
                        state = enc.state_messages(sim.state(), heartbeat=False)
                        if self.record_path is not None and int(sim.t_s + 1e-6) != int(t_ev + 1e-6):
                            self._record(sim.t_s, [enc.heartbeat()])
                        self._next_sample += self._sample_every
                    else:
                        state = []
                    self._record(t_ev, new)
                    self._record(sim.t_s, state)
                    msgs += new + state
            done = sim.done
        for m in msgs:
            mock.send(m)
        if done:
            self._finish()


def flight_settings(base: SimConfig | None = None, *,
                    airspeed_m_s: float | None = None, roll_limit_deg: float | None = None,
                    navl1_period_s: float | None = None, wp_radius_m: float | None = None) -> SimConfig:
    """Vehicle and guidance settings of a mock flight: ``base``, then explicit values.

    Parameters
    ----------
    base : SimConfig, optional
        The vehicle's settings (ArduPlane's firmware defaults unless given; the ``mock-autopilot
        --fly --mission FILE.yaml`` command builds them from a mission file with
        :func:`lrta_mav.mission.flightmodel.mission_file_config`, as ``lrta-mav simulate`` does).
    airspeed_m_s, roll_limit_deg, navl1_period_s, wp_radius_m : float, optional
        Explicit values [m/s, deg, s, m]; they override ``base``'s.

    Returns
    -------
    SimConfig

    Raises
    ------
    InputError
        A value out of range (naming the parameter, e.g. ``airspeed_m_s``; commands translate it
        to their option).
    """
    import math
    from dataclasses import replace

    from lrta_mav.errors import InputError

    cfg = base or SimConfig()
    checks = (("airspeed_m_s", airspeed_m_s, 0.0, math.inf, False),
              ("roll_limit_deg", roll_limit_deg, 0.0, 89.0, False),
              ("navl1_period_s", navl1_period_s, 0.0, math.inf, False),
              ("wp_radius_m", wp_radius_m, 0.0, math.inf, True))
    for name, v, lo, hi, zero_ok in checks:
        if v is None:
            continue
        if not math.isfinite(v) or v < lo or (v == lo and not zero_ok) or v >= hi:
            what = "must be >= 0" if zero_ok else "must be a positive number"
            if name == "roll_limit_deg":
                what = "must be above 0 and below 89 degrees"
            raise InputError(what, field=name, value=v)
    ac, g = cfg.aircraft, cfg.guidance
    if airspeed_m_s is not None:
        ac = replace(ac, airspeed_m_s=airspeed_m_s)
    if roll_limit_deg is not None:
        g = replace(g, roll_limit_deg=roll_limit_deg)
    if navl1_period_s is not None:
        g = replace(g, navl1_period_s=navl1_period_s)
    if wp_radius_m is not None:
        g = replace(g, wp_radius_m=wp_radius_m)
    return replace(cfg, aircraft=ac, guidance=g)


def settings_text(cfg: SimConfig) -> str:
    """The flight settings in one line (units as ArduPlane's parameters)."""
    ac, g, w = cfg.aircraft, cfg.guidance, cfg.wind
    return (f"airspeed {g.airspeed_cruise_m_s:g} m/s (AIRSPEED_CRUISE; flown at {ac.airspeed_m_s:.1f} m/s "
            f"true), roll limit {g.roll_limit_deg:g} deg, NAVL1_PERIOD "
            f"{g.navl1_period_s:g} s, NAVL1_DAMPING {g.navl1_damping:g}, WP_RADIUS {g.wp_radius_m:g} m, "
            f"wind {w.speed_m_s:g} m/s from {w.from_deg:g} deg")


def attach_flight(mock: MockAutopilot, *, speedup: float = 1.0, record: str | None = None,
                  wind_speed_m_s: float = 0.0, wind_from_deg: float = 0.0,
                  autostart_s: float = 2.0, config: SimConfig | None = None) -> MockFlight:
    """The ``lrta-mav mock-autopilot --fly`` set-up: autostart, optional recording and wind.

    ``config`` carries the vehicle and guidance settings (:func:`flight_settings`; ArduPlane's
    firmware defaults when omitted); the wind given here replaces its wind.

    Raises
    ------
    InputError
        A non-positive ``speedup`` or a negative / non-finite wind.
    """
    import math
    from dataclasses import replace

    from lrta_mav.errors import InputError
    from lrta_mav.sim.config import Wind

    if not (math.isfinite(speedup) and speedup > 0):
        raise InputError("must be a positive number", field="speedup", value=speedup)
    if not (math.isfinite(wind_speed_m_s) and wind_speed_m_s >= 0):
        raise InputError("must be >= 0", field="wind_speed_m_s", value=wind_speed_m_s)
    if not math.isfinite(wind_from_deg):
        raise InputError("must be a finite angle", field="wind_from_deg", value=wind_from_deg)
    cfg = replace(config or SimConfig(), wind=Wind(wind_speed_m_s, wind_from_deg % 360.0))
    return MockFlight(mock, cfg, speedup=speedup, autostart_s=autostart_s, record_path=record)
