"""Compare the flight model with recorded ArduPlane SITL flights, arc by arc.

A *recording* is three files sharing a name: ``NAME.waypoints`` (the exact mission flown),
``NAME.json`` (the parameters read back from the autopilot, home, and the commanded arcs) and
``NAME.arcs.json`` (ArduPlane's measured per-arc metrics; in the shared recordings these sit in
``arc_results.json`` / ``calibration/calib_results.json``). :func:`compare_recording` flies the
mission in the model with the same parameters and measures the model's track with the very
same code (:func:`lrta_mav.telemetry.arcs.arc_metrics`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from lrta_mav.docload import read_json
from lrta_mav.formats.wpl import read_wpl
from lrta_mav.geo import LocalFrame
from lrta_mav.sim.config import SITL_TAS_M_S, SimConfig, Wind
from lrta_mav.sim.run import simulate
from lrta_mav.sim.track import track_from_flight
from lrta_mav.telemetry.arcs import ArcMetrics, ArcSpec, arc_metrics

#: True airspeed the model flies for ArduPlane's AIRSPEED_CRUISE 22 m/s (EAS) at the SITL site
#: (CMAC, 584 m + 100 m): the mean ground speed measured in still air in the recordings.
RECORDED_TAS_M_S = SITL_TAS_M_S


def config_from_params(params: dict[str, float], airspeed_m_s: float = RECORDED_TAS_M_S,
                       base: SimConfig | None = None) -> SimConfig:
    """A :class:`SimConfig` with ArduPlane parameters (names as the autopilot reports them).

    Parameters
    ----------
    params : dict
        ``ROLL_LIMIT_DEG``, ``WP_RADIUS``, ``NAVL1_PERIOD``, ``NAVL1_DAMPING``, ``NAVL1_XTRACK_I``,
        ``WP_LOITER_RAD``, ``TECS_CLMB_MAX``, ``TECS_SINK_MAX``, ``SIM_WIND_SPD``, ``SIM_WIND_DIR``;
        missing ones keep the values of ``base``.
    airspeed_m_s : float
        True airspeed [m/s].
    base : SimConfig, optional
        Other settings (roll dynamics, rates).
    """
    base = base or SimConfig()
    ac = replace(base.aircraft, airspeed_m_s=airspeed_m_s,
                 climb_rate_m_s=params.get("TECS_CLMB_MAX", base.aircraft.climb_rate_m_s),
                 sink_rate_m_s=params.get("TECS_SINK_MAX", base.aircraft.sink_rate_m_s))
    g = base.guidance.with_params({k: v for k, v in params.items() if k != "AIRSPEED_CRUISE"})
    wind = Wind(params.get("SIM_WIND_SPD", 0.0), params.get("SIM_WIND_DIR", 0.0))
    return replace(base, aircraft=ac, guidance=g, wind=wind)


@dataclass(frozen=True)
class ArcComparison:
    """ArduPlane's and the model's metrics for one arc."""

    flight: str
    kind: str
    reference: dict[str, Any]
    model: ArcMetrics
    params: dict[str, float]

    @property
    def ref_cut(self) -> bool:
        return not bool(self.reference["arc_flown"])

    @property
    def ref_mean_radius_m(self) -> float:
        return float(self.reference["mean_dist_from_centre_m"])

    @property
    def radius_error(self) -> float:
        """Model mean radius / ArduPlane mean radius - 1 (NaN for cut arcs)."""
        if self.ref_cut:
            return math.nan
        return self.model.mean_radius_m / self.ref_mean_radius_m - 1.0

    @property
    def ok(self) -> bool:
        """Within 10 % when ArduPlane flew the arc; cut too when ArduPlane cut it."""
        if self.ref_cut:
            return self.model.cut
        return (not self.model.cut) and abs(self.radius_error) <= 0.10


def load_recording(folder: str | os.PathLike[str], name: str) -> tuple[Any, dict[str, Any], list[dict[str, Any]]]:
    """Read ``NAME.waypoints``, ``NAME.json`` and ``NAME.arcs.json`` from ``folder``.

    Raises
    ------
    InputError
        A file is missing or malformed.
    """
    base = Path(folder)
    items = read_wpl(base / f"{name}.waypoints")
    out: list[Any] = []
    for suffix in (".json", ".arcs.json"):
        p = base / f"{name}{suffix}"
        out.append(read_json(p))
    meta, ref = out
    ref_arcs = ref["arcs"] if isinstance(ref, dict) else ref
    return items, meta, ref_arcs


def compare_recording(folder: str | os.PathLike[str], name: str, base: SimConfig | None = None,
                      airspeed_m_s: float = RECORDED_TAS_M_S) -> list[ArcComparison]:
    """Fly recording ``name`` (files in ``folder``) in the model and compare every arc with ArduPlane's."""
    items, meta, ref_arcs = load_recording(folder, name)
    return compare_flight(items, meta, ref_arcs, name, base, airspeed_m_s)


def compare_flight(items: Any, meta: dict[str, Any], ref_arcs: list[dict[str, Any]], name: str,
                   base: SimConfig | None = None, airspeed_m_s: float = RECORDED_TAS_M_S
                   ) -> list[ArcComparison]:
    """Fly ``items`` with the parameters of ``meta`` and compare with ArduPlane's ``ref_arcs``.

    Parameters
    ----------
    items : sequence of MissionItem
        The mission as flown by ArduPlane.
    meta : dict
        The recording's ``.json`` (``params``, ``home``, ``arcs``).
    ref_arcs : list of dict
        ArduPlane's per-arc metrics, one per entry of ``meta["arcs"]``.
    name : str
        Flight name for the table.
    base : SimConfig, optional
        Model settings other than the recorded parameters.
    airspeed_m_s : float
        True airspeed the model flies [m/s].
    """
    cfg = config_from_params(meta["params"], airspeed_m_s, base)
    cfg = replace(cfg, start_heading_deg=float(meta.get("home_heading_deg", 353.0)))
    log = simulate(items, cfg, source=name)
    track = track_from_flight(log, source=name)
    frame = LocalFrame(float(meta["home"][0]), float(meta["home"][1]))
    specs = [ArcSpec.from_recording(a) for a in meta["arcs"]]
    got = arc_metrics(track, frame, specs)
    kinds = [str(a.get("kind", "circle")) for a in meta["arcs"]]
    params = {k: float(v) for k, v in meta["params"].items()}
    return [ArcComparison(name, k, r, m, params) for k, r, m in zip(kinds, ref_arcs, got, strict=True)]
