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
answered with ``COMMAND_ACK``. ``speedup`` runs the model faster than real time (telemetry keeps
its rate in model time, so a 10x flight sends 100 position messages per wall second).
"""

from __future__ import annotations

import threading
from typing import Any

from lrta_mav.errors import LrtaMavError
from lrta_mav.mock.autopilot import MockAutopilot
from lrta_mav.sim.autopilot import Simulator
from lrta_mav.sim.config import SimConfig
from lrta_mav.sim.telemetry import PLANE_MODE_AUTO, TelemetryEncoder

MAV_CMD_MISSION_START = 300
MAV_CMD_COMPONENT_ARM_DISARM = 400
MAV_RESULT_ACCEPTED = 0
MAV_RESULT_DENIED = 2
MAV_STATE_ACTIVE = 4
MAV_STATE_STANDBY = 3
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
    """

    def __init__(self, mock: MockAutopilot, config: SimConfig | None = None, speedup: float = 1.0,
                 tick_s: float = 0.05) -> None:
        if not speedup > 0:
            raise ValueError("speedup must be positive")
        self.mock = mock
        self.config = config or SimConfig()
        self.speedup = speedup
        self._lock = threading.Lock()
        self._sim: Simulator | None = None
        self._enc: TelemetryEncoder | None = None
        self._last_wall: float | None = None
        self._next_sample = 0.0
        self._sample_every = 1.0 / self.config.telemetry_rate_hz
        self.finished = threading.Event()
        self.error: str | None = None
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

    def fly(self) -> None:
        """Start flying the mock's stored mission now.

        Raises
        ------
        LrtaMavError
            The stored mission cannot be flown (empty, no position, no navigation item).
        """
        items = self.mock.mission
        if not items:
            raise LrtaMavError("the mock autopilot holds no mission to fly")
        sim = Simulator(items, self.config, source="mock autopilot mission")
        with self._lock:
            self._sim = sim
            self._enc = TelemetryEncoder(sim.home, self.mock.system_id, self.mock.component_id)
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
        self.finished.set()

    def _tick(self, mock: MockAutopilot, now: float) -> None:
        with self._lock:
            sim, enc = self._sim, self._enc
            if sim is None or enc is None or sim.done:
                return
            if self._last_wall is None:
                self._last_wall = now
                msgs = [m for ev in sim.events for m in enc.event_messages(ev)]
                msgs += enc.state_messages(sim.state(), heartbeat=False)
                self._next_sample = sim.t_s + self._sample_every
            else:
                target = sim.t_s + (now - self._last_wall) * self.speedup
                self._last_wall = now
                msgs = []
                while sim.t_s < target - 1e-9 and not sim.done:
                    for ev in sim.step():
                        msgs += enc.event_messages(ev)
                    if sim.t_s >= self._next_sample - 1e-9:
                        msgs += enc.state_messages(sim.state(), heartbeat=False)
                        self._next_sample += self._sample_every
            done = sim.done
        for m in msgs:
            mock.send(m)
        if done:
            self._finish()
