"""Fly missions on the real ArduPlane SITL and in the flight model, side by side (issue 12).

For every (mission, wind) case: plan the mission (``--turn-radius``), start the SITL binary in a
private network namespace (``unshare -n``, loopback only) with its home at the mission's home
and heading, set the mission's autopilot parameters and the wind (PARAM_SET, read back), upload
the mission with lrta-mav's own uploader, arm in AUTO, record the telemetry until RTL (or the
loiter) has flown ``--tail`` seconds, kill the SITL; then fly the same items in both flight models
with the same settings (``model``: the point mass the mission layer's own checks fly; ``port``:
the SITL physics port ``lrta-mav simulate`` flies by default, ``PREDICTION_DYNAMICS``), and score
the logs with ``lrta-mav replay``'s code against the plan:
targets seen inside the planned window, smallest margin, flown and planned length, cross-track,
max roll (window / whole log), course error at the start waypoint, and the estimated wind.

    python benchmarks/sitl_flights.py --missions three_targets eight_targets camera_survey \\
        --winds 0 10@0 10@90 10@180 10@270 --turn-radius tight --speedup 8 \\
        --out benchmarks/results/sitl_flights_tight.json --markdown benchmarks/results/sitl_flights_tight.md

The SITL binary is found at ``$LRTA_MAV_SITL`` or ``../shared/sitl/arduplane`` (with
``plane.parm`` beside it). One SITL instance at a time; run under ``nice``. Times printed are
CPU seconds of this process (the SITL runs in its own process). Recorded logs are kept with
``--keep DIR`` (each with a ``.json`` of its provenance); ``--rescore DIR`` scores such kept SITL
logs again with this checkout (their ``.waypoints`` must be what it plans) instead of flying SITL.
``--check-dynamics sitl_plane`` plans with the port as the placement's model (``plan
--check-dynamics``); the ``model`` row stays the point mass. Each case records the plan's CPU time
and the flight-model flights it flew (placement and wind range, every attempt).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lrta_mav.formats.wpl import format_wpl  # noqa: E402
from lrta_mav.mission.flightmodel import mission_config  # noqa: E402
from lrta_mav.replay.analysis import ReplayReport, replay  # noqa: E402
from lrta_mav.sim.config import PREDICTION_DYNAMICS, Wind  # noqa: E402
from lrta_mav.sim.run import simulate  # noqa: E402
from lrta_mav.sim.telemetry import tlog_bytes  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402
from tests.helpers.sitl_flight import fly_sitl  # noqa: E402


def score(rep: ReplayReport) -> dict[str, Any]:
    margins = [t.margin_m for t in rep.targets if t.margin_m is not None]
    wind = rep.wind
    return {"seen": rep.targets_seen, "targets": len(rep.targets),
            "smallest_margin_m": round(min(margins), 2) if margins else None,
            "margins_m": {t.name: None if t.margin_m is None else round(t.margin_m, 2) for t in rep.targets},
            "flown_m": round(rep.flown_length_m, 1), "planned_m": round(rep.planned_length_m, 1),
            "xtrack_rms_m": round(rep.xtrack_rms_m, 2), "xtrack_max_m": round(rep.xtrack_max_m, 2),
            "max_roll_deg": round(rep.max_roll_deg, 1),
            "max_roll_whole_flight_deg": round(rep.max_roll_whole_flight_deg, 1),
            "max_roll_before_window_deg": round(rep.max_roll_before_deg, 1),
            "max_roll_after_window_deg": round(rep.max_roll_after_deg, 1),
            "wind_estimate": None if wind is None else
            {"speed_m_s": round(wind.speed_m_s, 2), "from_deg": round(wind.from_deg, 1), "method": wind.method},
            "achieved": rep.achieved}


#: :func:`start_heading_error_deg` looks for the start line's crossing from this long before the
#: start waypoint was reached [s], within this distance of the start [m].
START_SEARCH_BACK_S = 3.0
START_SEARCH_RADIUS_M = 30.0


def start_heading_error_deg(track: Any, plan: Any, start_seq: int, heading_rad: float,
                            course_rad: float | None = None,
                            start_xy: tuple[float, float] | None = None) -> float | None:
    """Vehicle heading (ATTITUDE.yaw at the sample's time) minus the planned start heading (the
    pose's air heading) where the track crosses the start waypoint's line (across the planned
    ground course ``course_rad`` there, default the heading: in wind the track runs on the
    course, as the placement measures it; through the planned start ``start_xy`` [m], default
    the start waypoint, which the tight placement may have moved a few metres off it) [deg]:
    interpolated between the last sample before the line and the first past it (at 10 Hz the
    first sample past it is up to 0.1 s late, and on a path that turns from the start the heading
    has moved on by up to 1.8 deg at R 74 m). The crossing is looked for from
    :data:`START_SEARCH_BACK_S` before the start waypoint was reached, within
    :data:`START_SEARCH_RADIUS_M` of the start: a moved start waypoint can be reached after the
    planned start was passed (camera_survey at 10 m/s from 90 deg: 4 m later, +6.4 deg read
    where the crossing had +3.3)."""
    import numpy as np

    k = track.reached_index().get(start_seq)
    if k is None:
        return None
    from lrta_mav.telemetry.resample import local_track

    lt = local_track(track, plan.frame)
    w = next(w for w in plan.waypoints if w.seq == start_seq)
    c = heading_rad if course_rad is None else course_rad
    sx, sy = (w.x_m, w.y_m) if start_xy is None else start_xy
    along = (lt.x_m - sx) * math.sin(c) + (lt.y_m - sy) * math.cos(c)
    i0 = min(track.sample_at(k), track.n_samples - 1)
    t = np.asarray(lt.t_s)
    i0 = int(np.searchsorted(t, t[i0] - START_SEARCH_BACK_S))
    near = np.hypot(lt.x_m - sx, lt.y_m - sy) <= START_SEARCH_RADIUS_M
    prev = np.concatenate([[False], along[:-1] < 0.0])
    past = np.flatnonzero((along[i0:] >= 0.0) & prev[i0:] & near[i0:])
    if not past.size:
        past = np.flatnonzero(along[i0:] >= 0.0)
    i = i0 + int(past[0]) if past.size else i0
    err = math.remainder(float(lt.heading_rad[i]) - heading_rad, 2 * math.pi)
    if past.size and i > 0 and along[i - 1] < 0.0 <= along[i]:
        f = float(-along[i - 1] / (along[i] - along[i - 1]))
        before = math.remainder(float(lt.heading_rad[i - 1]) - heading_rad, 2 * math.pi)
        err = before + f * math.remainder(err - before, 2 * math.pi)
    return round(math.degrees(err), 1)


def start_course_rad(pm: Any) -> float:
    """The planned ground course at the start [rad]: the air heading in still air, the ground
    track's bearing over its first sample in wind."""
    at = pm.track_at
    if at is None:
        return float(pm.poses_m[0, 2])
    (x0, y0), (x1, y1) = at(0.0), at(1.0 / 32.0)
    return math.atan2(x1 - x0, y1 - y0)


def counted_plan(m0: Any, turn_radius: str | None, check_dynamics: str) -> tuple[Any, float, int]:
    """``plan_mission`` with the CPU seconds it took and the flight-model flights it flew."""
    import lrta_mav.mission.placement as placement
    import lrta_mav.sim.run as sim_run
    from lrta_mav.mission import plan_mission

    flights = [0]
    saved = placement.simulate, sim_run.simulate  # the placement's (bound at import), the wind range's

    def counting(*a: Any, **k: Any) -> Any:
        flights[0] += 1
        return saved[1](*a, **k)

    placement.simulate = sim_run.simulate = counting  # type: ignore[assignment]
    try:
        t0 = time.process_time()
        pm = plan_mission(m0, turn_radius=turn_radius, check_dynamics=check_dynamics)  # type: ignore[arg-type]
        return pm, time.process_time() - t0, flights[0]
    finally:
        placement.simulate, sim_run.simulate = saved


def run_case(mission: Path, wind: tuple[float, float], turn_radius: str, speedup: float, keep: Path | None,
             model_only: bool, plan_wind: tuple[float, float] | None = None,
             wind_margin: tuple[float, float] = (0.0, 0.0), rescore: Path | None = None,
             check_dynamics: str = "point_mass") -> dict[str, Any]:
    """Plan ``mission`` for ``plan_wind`` (default: the wind it flies in, ``wind``) with the wind
    margins ``wind_margin`` (deg, m/s), and fly it in ``wind`` in both flight models (the point
    mass the mission layer flies, ``model``; the prediction model ``simulate`` flies, ``port``) and
    on SITL, or, with ``rescore``, score that folder's kept SITL log of the same waypoints again."""
    from lrta_mav.mission import load_mission
    from lrta_mav.mission.schema import MissionWind
    from lrta_mav.replay.plan import plan_from_planned

    m0 = load_mission(mission)
    pw = wind if plan_wind is None else plan_wind
    m0 = replace(m0, wind=MissionWind(pw[0], pw[1] % 360.0, *wind_margin))
    pm, plan_cpu_s, plan_flights = counted_plan(m0, None if turn_radius == "file" else turn_radius, check_dynamics)
    g = pm.guidance  # the file's settings with the RTL_RADIUS the plan chose
    params = dict(g.params())
    params.pop("NAVL1_XTRACK_I", None)
    params.update({"SIM_WIND_SPD": wind[0], "SIM_WIND_DIR": wind[1], "SIM_WIND_T": 1.0, "SIM_WIND_TURB": 0.0})
    m = pm.mission
    if m.start.home is not None:
        home = (m.start.home.lat_deg, m.start.home.lon_deg, m.start.home.alt_amsl_m, m.start.heading_deg)
    else:
        home = (m.start.lat_deg, m.start.lon_deg, 584.0, m.start.heading_deg)
    end_seq = pm.items[-1].seq
    tag = f"{mission.stem}_{turn_radius}_w{wind[0]:g}_{wind[1]:g}"
    if plan_wind is not None or any(wind_margin):
        tag += f"_plan{pw[0]:g}_{pw[1]:g}_m{wind_margin[0]:g}_{wind_margin[1]:g}"
    plan = plan_from_planned(pm, mission.stem)
    start_i = next(i for i, w in enumerate(pm.waypoints) if w.depth == 0.0)
    start_seq = pm.waypoint_seqs[start_i]
    course0 = start_course_rad(pm)
    start_xy = (float(pm.poses_m[0, 0]), float(pm.poses_m[0, 1]))
    case: dict[str, Any] = {"mission": mission.stem, "turn_radius_mode": turn_radius,
                            "planned_length_air_m": round(pm.length_m, 1),
                            "R_m": round(pm.turn_radius_m, 1),
                            "bank_limited_radius_m": round(pm.turn.bank_radius_m or math.nan, 1),
                            "wind": {"speed_m_s": wind[0], "from_deg": wind[1]}, "items": len(pm.items),
                            "planned_wind": {"speed_m_s": pw[0], "from_deg": pw[1],
                                             "direction_margin_deg": wind_margin[0],
                                             "speed_margin_m_s": wind_margin[1]},
                            "planning_margin_m": round(pm.planning_margin_m, 2),
                            "model_range_smallest_margin_m": round(min(c.smallest_margin_m for c in pm.wind_range), 2)
                            if pm.wind_range else None,
                            "placement_max_offset_m": None if pm.placement is None
                            else round(pm.placement.check.max_offset_m, 2),
                            "placement_rms_offset_m": None if pm.placement is None
                            else round(pm.placement.check.rms_offset_m, 2),
                            "check_dynamics": pm.check_dynamics, "check_dynamics_asked": check_dynamics,
                            "plan_cpu_s": round(plan_cpu_s, 1), "plan_flights": plan_flights,
                            "placement_flights": None if pm.placement is None else pm.placement.check.iterations,
                            "notes": list(pm.notes)}
    # the flight models: the point mass (the mission layer's default) and the prediction model (simulate's)
    cfg = replace(mission_config(pm.mission, guidance=pm.guidance, dynamics="point_mass"), wind=Wind(*wind),
                  start_heading_deg=home[3])
    mdir = keep or Path(tempfile.mkdtemp())
    for who, dynamics in (("model", cfg.aircraft.dynamics), ("port", PREDICTION_DYNAMICS)):
        t0 = time.process_time()
        log = simulate(pm.items, replace(cfg, aircraft=replace(cfg.aircraft, dynamics=dynamics)), source=tag)
        mlog = mdir / f"{tag}.{who}.tlog"
        mlog.write_bytes(tlog_bytes(log))
        mtrack = read_tlog(mlog)
        case[who] = score(replay(mtrack, plan))
        case[who]["dynamics"] = dynamics
        case[who]["start_heading_error_deg"] = start_heading_error_deg(mtrack, plan, start_seq,
                                                                       float(pm.poses_m[0, 2]), course0, start_xy)
        case[who]["cpu_s"] = round(time.process_time() - t0, 2)
    if rescore is not None:
        kept = rescore / f"{tag}.sitl.tlog"
        if (rescore / f"{tag}.waypoints").read_text() != format_wpl(pm.items):
            raise ValueError(f"{rescore / (tag + '.waypoints')} is not the waypoints this checkout plans")
        strack = read_tlog(kept)
        case["sitl"] = score(replay(strack, plan))
        case["sitl"]["start_heading_error_deg"] = start_heading_error_deg(strack, plan, start_seq,
                                                                        float(pm.poses_m[0, 2]), course0, start_xy)
        prov = json.loads((rescore / f"{tag}.json").read_text()).get("sitl", {}).get("provenance", {})
        case["sitl"]["provenance"] = {**prov, "rescored_from": f"{tag}.sitl.tlog"}
    elif not model_only:
        slog = (keep or Path(tempfile.mkdtemp())) / f"{tag}.sitl.tlog"
        prov = fly_sitl(list(pm.items), params, home, slog, end_seq, speedup)
        strack = read_tlog(slog)
        case["sitl"] = score(replay(strack, plan))
        case["sitl"]["start_heading_error_deg"] = start_heading_error_deg(strack, plan, start_seq,
                                                                        float(pm.poses_m[0, 2]), course0, start_xy)
        case["sitl"]["provenance"] = {k: v for k, v in prov.items() if k != "sitl_pid"}
        if keep:
            (keep / f"{tag}.waypoints").write_text(format_wpl(pm.items))
            (keep / f"{tag}.json").write_text(json.dumps(case, indent=1))
    return case


def markdown(cases: list[dict[str, Any]]) -> str:
    lines = ["| mission | R m (x bank radius) | wind | who | seen | smallest margin m | flown / planned m | "
             "xtrack RMS / max m | max roll window / all deg | start heading deg | wind estimate |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        if "error" in c:
            w = c["wind"]
            lines.append(f"| {c['mission']} | - | {w['speed_m_s']:g}@{w['from_deg']:g} | - | error: {c['error']} "
                         "| | | | | | |")
            continue
        for who in ("sitl", "model", "port"):
            r = c.get(who)
            if r is None:
                continue
            w = c["wind"]
            we = r["wind_estimate"]
            west = "-" if we is None else f"{we['speed_m_s']:.1f} from {we['from_deg']:.0f}"
            ratio = c["R_m"] / c["bank_limited_radius_m"] if c["bank_limited_radius_m"] else math.nan
            lines.append(
                f"| {c['mission']} | {c['R_m']:.0f} ({ratio:.2f}) | {w['speed_m_s']:g}@{w['from_deg']:g} | {who} | "
                f"{r['seen']}/{r['targets']} | {r['smallest_margin_m']:+.1f} | "
                f"{r['flown_m']:.0f} / {r['planned_m']:.0f} | "
                f"{r['xtrack_rms_m']:.1f} / {r['xtrack_max_m']:.1f} | {r['max_roll_deg']:.0f} / "
                f"{r['max_roll_whole_flight_deg']:.0f} | {r['start_heading_error_deg']} | {west} |")
    return "\n".join(lines) + "\n"


def repo_relative(text: str) -> str:
    """``text`` with this checkout's absolute paths written relative to it (``missions/...``,
    ``../shared/...``): the results name files by their path in the repository."""
    return text.replace(str(ROOT) + "/", "").replace(str(ROOT.parent) + "/", "../")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--missions", nargs="+", default=["three_targets", "eight_targets", "camera_survey"])
    ap.add_argument("--winds", nargs="+", default=["0"], help="SPEED or SPEED@FROM_DEG")
    ap.add_argument("--turn-radius", default="file", help="guidance, tight, metres, or file (the mission's)")
    ap.add_argument("--speedup", type=float, default=8.0)
    ap.add_argument("--model-only", action="store_true")
    ap.add_argument("--keep", type=Path)
    ap.add_argument("--rescore", type=Path, metavar="KEEP_DIR",
                    help="score the SITL logs an earlier --keep run kept (same waypoints) instead of flying SITL")
    ap.add_argument("--check-dynamics", choices=("point_mass", "sitl_plane"), default="point_mass",
                    help="the model the plan places its waypoints against (plan --check-dynamics)")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--markdown", type=Path)
    ap.add_argument("--plan-wind", metavar="SPEED@FROM_DEG",
                    help="plan every case for this wind (default: each for the wind it flies in)")
    ap.add_argument("--wind-margin", metavar="DEG[,M_S]", default="0",
                    help="the plan's wind.direction_margin_deg and speed_margin_m_s (default 0)")
    args = ap.parse_args()
    plan_wind = None
    if args.plan_wind:
        ps, _, pd = args.plan_wind.partition("@")
        plan_wind = (float(ps), float(pd or 0.0))
    wm_deg, _, wm_ms = args.wind_margin.partition(",")
    wind_margin = (float(wm_deg), float(wm_ms or 0.0))
    if args.keep:
        args.keep.mkdir(parents=True, exist_ok=True)
    cases = []
    for name in args.missions:
        mission = ROOT / "missions" / f"{name}.yaml" if not name.endswith(".yaml") else Path(name)
        for w in args.winds:
            sp, _, dr = w.partition("@")
            try:
                c = run_case(mission, (float(sp), float(dr or 0.0)), args.turn_radius, args.speedup, args.keep,
                             args.model_only, plan_wind, wind_margin, args.rescore, args.check_dynamics)
            except Exception as exc:  # noqa: BLE001 - one failed case must not lose the others
                c = {"mission": mission.stem, "wind": {"speed_m_s": float(sp), "from_deg": float(dr or 0.0)},
                     "error": f"{type(exc).__name__}: {exc}"}
            c = json.loads(repo_relative(json.dumps(c)))
            cases.append(c)
            print(json.dumps(c), flush=True)
    if args.out:
        args.out.write_text(json.dumps(cases, indent=1) + "\n")
    if args.markdown:
        args.markdown.write_text(markdown(cases))
    print(markdown(cases))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
