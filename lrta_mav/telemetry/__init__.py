"""Flown tracks: reading a telemetry log and measuring the track (shared by sim and replay).

- :mod:`lrta_mav.telemetry.tlog`: :func:`read_tlog` reads a ``.tlog`` into a :class:`Track`
  (tolerant of damage), :func:`split_records` cuts the file into timestamped frames.
- :mod:`lrta_mav.telemetry.resample`: the track in local metres, resampled by time or distance,
  and the wind estimated from it.
- :mod:`lrta_mav.telemetry.arcs`: per-arc metrics of a track (as the SITL recordings were measured).

A shared layer: it imports no stage (sim, replay, mission, mock, uplink).
"""

from lrta_mav.telemetry.tlog import Track, read_tlog, split_records

__all__ = ["Track", "read_tlog", "split_records"]
