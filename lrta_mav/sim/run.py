"""Fly a whole mission in the flight model and keep the telemetry samples."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from lrta_mav.items import Home, MissionItem
from lrta_mav.sim.autopilot import Event, Simulator, State
from lrta_mav.sim.config import SimConfig


@dataclass(frozen=True)
class FlightLog:
    """The result of one simulated flight.

    Attributes
    ----------
    home : Home
        Launch point (origin of the local frame).
    samples : tuple of State
        Vehicle state at the telemetry rate, from t = 0.
    events : tuple of Event
        Current-item changes, completed items and status texts, in time order.
    end_reason : str
        ``"rtl"`` (circled home), ``"loiter"`` (unlimited loiter), ``"land"`` or ``"max_time"``.
    config : SimConfig
        The configuration flown.
    """

    home: Home
    samples: tuple[State, ...]
    events: tuple[Event, ...]
    end_reason: str
    config: SimConfig

    @property
    def duration_s(self) -> float:
        """Flight time [s]."""
        return self.samples[-1].t_s if self.samples else 0.0

    def reached(self) -> list[tuple[float, int]]:
        """``(t_s, seq)`` of every completed item, in order."""
        return [(ev.t_s, ev.seq) for ev in self.events if ev.kind == "reached"]


def simulate(items: Sequence[MissionItem], config: SimConfig | None = None,
             source: str = "<mission>") -> FlightLog:
    """Fly ``items`` from take-off to the end of the mission (or ``config.max_time_s``).

    Parameters
    ----------
    items : sequence of MissionItem
        The mission (ArduPilot layout with home at seq 0, or without a home item).
    config : SimConfig, optional
        Airframe, guidance, wind, rates (defaults: :class:`SimConfig`).
    source : str
        Name of the mission for error messages.

    Returns
    -------
    FlightLog

    Raises
    ------
    InputError
        The mission cannot be flown (no position, no navigation item).
    """
    sim = Simulator(items, config, source=source)
    cfg = sim.config
    every = max(1, round(1.0 / (cfg.telemetry_rate_hz * cfg.dt_s)))
    samples = [sim.state()]
    k = 0
    while not sim.done:
        sim.step()
        k += 1
        if k % every == 0:
            samples.append(sim.state())
    if k % every:
        samples.append(sim.state())
    return FlightLog(home=sim.home, samples=tuple(samples), events=tuple(sim.events),
                     end_reason=sim.end_reason, config=cfg)
