"""Fixed-wing flight model with ArduPlane-like guidance, flying MAVLink mission items.

- :mod:`lrta_mav.sim.config`: airframe, guidance (:class:`lrta_mav.guidance.Guidance`) and wind.
- :mod:`lrta_mav.sim.l1`: ArduPlane's L1 lateral guidance and waypoint acceptance.
- :mod:`lrta_mav.sim.autopilot`: the vehicle + mission sequencer (:class:`Simulator`).
- :mod:`lrta_mav.sim.run`: :func:`simulate` a whole mission into a :class:`FlightLog`.
- :mod:`lrta_mav.sim.telemetry`: MAVLink telemetry encoding and the ``.tlog`` writer.
- :mod:`lrta_mav.sim.calibration`: comparison with recorded ArduPlane flights.
"""

from lrta_mav.sim.config import AircraftParams, SimConfig, Wind
from lrta_mav.sim.run import FlightLog, simulate

__all__ = ["AircraftParams", "SimConfig", "Wind", "FlightLog", "simulate"]
