"""Where the flight model's target margins part from ArduPlane SITL's (issue 12, part 4).

Reads the logs ``benchmarks/sitl_flights.py --keep DIR`` kept (``NAME_tight_wS_D.{sitl,model}.tlog``
with the ``.waypoints`` flown), plans each case again with this checkout (and says whether the
waypoints are the ones flown), and compares the two logs sample by sample inside the planned
window, at the same distance flown from the window's start:

- the heading (body yaw) difference, SITL minus model, split into the ground course difference
  (where each one turns) and the sideslip/crab difference (heading minus course), binned by SITL's
  roll;
- each target's margin difference (model minus SITL), attributed to headings and positions by
  scoring SITL's positions with the model's heading at the same distance: ``heading part`` is that
  score minus SITL's margin, ``position part`` the model's margin minus that score.

Margins are those of ``lrta_mav.mission.coverage.target_coverage`` (the largest ``m`` for which the
footprint shrunk by ``m`` on every side still holds the target at some sample of the window), over
the window's samples alone here (so that the heading and position parts add up to the gap);
``replay_margins`` gives them as ``lrta-mav replay`` reports them (ends scored at the lines), which
``benchmarks/sitl_dynamics.py`` and ``benchmarks/replay_edges.py`` use.

    python benchmarks/sitl_model_gap.py KEEP_DIR [--markdown benchmarks/results/sitl_model_gap.md]
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lrta_mav.formats.wpl import format_wpl  # noqa: E402
from lrta_mav.mission import load_mission, plan_mission  # noqa: E402
from lrta_mav.mission.coverage import target_coverage  # noqa: E402
from lrta_mav.mission.schema import MissionWind  # noqa: E402
from lrta_mav.replay.analysis import path_cross_track, replay  # noqa: E402
from lrta_mav.replay.plan import plan_from_planned  # noqa: E402
from lrta_mav.telemetry.resample import local_track  # noqa: E402
from lrta_mav.telemetry.tlog import read_tlog  # noqa: E402

MISSIONS = ("three_targets", "eight_targets", "camera_survey")
WINDS = ((0.0, 0.0), (10.0, 0.0), (10.0, 90.0), (10.0, 180.0), (10.0, 270.0))
ROLL_BINS_DEG = ((-90, -40), (-40, -15), (-15, 15), (15, 40), (40, 90))


def _wrap_deg(a: np.ndarray) -> np.ndarray:
    return np.degrees(np.remainder(a + np.pi, 2.0 * np.pi) - np.pi)


def window(track: Any, plan: Any) -> dict[str, np.ndarray]:
    """The samples of ``replay``'s planned window (:func:`lrta_mav.replay.analysis.path_cross_track`,
    cut at the start and end lines) without the edge poses on the lines: x, y [m], heading, ground
    course [rad], roll [deg] and distance flown from the window's start [m]. Used to compare two
    tracks sample by sample; target margins as ``replay`` reports them: :func:`replay_margins`."""
    lt = local_track(track, plan.frame)
    _, inw, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    roll = np.interp(track.idx, track.att_idx, track.att_roll_rad)
    x, y = lt.x_m[inw], lt.y_m[inw]
    return {"x": x, "y": y, "psi": lt.heading_rad[inw], "roll_deg": np.degrees(roll[inw]),
            "s": np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))]),
            "course": np.unwrap(np.arctan2(np.gradient(x), np.gradient(y)))}


def replay_margins(track: Any, plan: Any) -> dict[str, float]:
    """Each target's margin [m] as ``lrta-mav replay`` scores it
    (:func:`lrta_mav.replay.analysis.replay`: the planned window cut at the lines through the
    start and the last path waypoint, its ends scored at the lines with the interpolated poses).
    The one window every figure of the closed-loop comparisons is read from."""
    return {t.name: float(t.margin_m) for t in replay(track, plan).targets if t.margin_m is not None}


def best_margin(w: dict[str, np.ndarray], t: Any, plan: Any) -> float:
    """Target ``t``'s margin over the window's samples ``w`` with their headings ``w["psi"]`` [m]
    (:func:`lrta_mav.mission.coverage.target_coverage`, the planner's sensing test)."""
    poses = np.column_stack([w["x"], w["y"], w["psi"]])
    return float(target_coverage(poses, None, (t.x_m, t.y_m), plan.footprint_length_m, plan.footprint_width_m,
                                 plan.turn_radius_m).margin_m)


def kept_plan(keep: Path, mission: str, wind: tuple[float, float]) -> tuple[str, Any, Any] | None:
    """``(tag, PlannedMission, ReplayPlan)`` of a kept SITL flight, planned with this checkout at the
    tight radius in its wind (speed [m/s], from [deg]); ``None`` when ``keep`` has no such flight."""
    tag = f"{mission}_tight_w{wind[0]:g}_{wind[1]:g}"
    if not (keep / f"{tag}.sitl.tlog").exists():
        return None
    m0 = load_mission(ROOT / "missions" / f"{mission}.yaml")
    pm = plan_mission(replace(m0, wind=MissionWind(wind[0], wind[1] % 360.0)), turn_radius="tight")
    return tag, pm, plan_from_planned(pm, mission)


def kept_cases(keep: Path) -> Iterator[tuple[tuple[float, float], str, Any, Any]]:
    """``(wind, tag, PlannedMission, ReplayPlan)`` of every kept SITL flight in ``keep``
    (:func:`kept_plan`), missions and winds in the order of :data:`MISSIONS` and :data:`WINDS`."""
    for mission in MISSIONS:
        for wind in WINDS:
            kept = kept_plan(keep, mission, wind)
            if kept is not None:
                yield (wind, *kept)


def compare(keep: Path, mission: str, wind: tuple[float, float]) -> dict[str, Any] | None:
    kept = kept_plan(keep, mission, wind)
    if kept is None:
        return None
    tag, pm, plan = kept
    same = format_wpl(pm.items) == (keep / f"{tag}.waypoints").read_text()
    S = window(read_tlog(keep / f"{tag}.sitl.tlog"), plan)
    M = window(read_tlog(keep / f"{tag}.model.tlog"), plan)
    at = S["s"]
    m_psi = np.interp(at, M["s"], np.unwrap(M["psi"]))
    m_course = np.interp(at, M["s"], M["course"])
    m_x, m_y = np.interp(at, M["s"], M["x"]), np.interp(at, M["s"], M["y"])
    targets = []
    for t in plan.targets:
        sitl, model = best_margin(S, t, plan), best_margin(M, t, plan)
        mixed = best_margin({**S, "psi": m_psi}, t, plan)  # SITL's positions, the model's heading
        targets.append({"name": t.name, "gap_m": model - sitl, "heading_part_m": mixed - sitl,
                        "position_part_m": model - mixed})
    return {"tag": tag, "same_waypoints": same, "roll_deg": S["roll_deg"],
            "d_heading_deg": _wrap_deg(S["psi"] - m_psi), "d_course_deg": _wrap_deg(S["course"] - m_course),
            "d_slip_deg": _wrap_deg((S["psi"] - S["course"]) - (m_psi - m_course)),
            "d_pos_m": np.hypot(S["x"] - m_x, S["y"] - m_y), "targets": targets}


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(a ** 2))) if a.size else math.nan


def report(cases: list[dict[str, Any]]) -> str:
    lines = ["Heading difference SITL - model at the same distance flown, by SITL's roll (all flights):", "",
             "| SITL roll deg | samples | heading mean / RMS deg | course mean / RMS deg | "
             "heading - course mean / RMS deg |", "|---|---|---|---|---|"]
    roll = np.concatenate([c["roll_deg"] for c in cases])
    cols = [np.concatenate([c[k] for c in cases]) for k in ("d_heading_deg", "d_course_deg", "d_slip_deg")]
    for lo, hi in ROLL_BINS_DEG:
        k = (roll >= lo) & (roll < hi)
        lines.append(f"| {lo}..{hi} | {int(k.sum())} | " + " | ".join(f"{c[k].mean():+.2f} / {_rms(c[k]):.2f}"
                                                                        for c in cols) + " |")
    pos = np.concatenate([c["d_pos_m"] for c in cases])
    lines += ["", f"All samples: heading RMS {_rms(cols[0]):.2f} deg (95th percentile of |d| "
              f"{np.percentile(np.abs(cols[0]), 95):.1f} deg), position RMS {_rms(pos):.1f} m "
              f"(95th percentile {np.percentile(pos, 95):.1f} m).", "",
              "Target margin gaps, model - SITL [m], split into the heading part (SITL's positions scored "
              "with the model's heading) and the position part:", "",
              "| flight | waypoints as flown | heading RMS deg | position RMS m | target: gap = heading + position |",
              "|---|---|---|---|---|"]
    big = heading_big = 0
    for c in cases:
        parts = ", ".join(f"{t['name']} {t['gap_m']:+.1f} = {t['heading_part_m']:+.1f} {t['position_part_m']:+.1f}"
                          for t in c["targets"])
        lines.append(f"| {c['tag']} | {'yes' if c['same_waypoints'] else 'NO'} | {_rms(c['d_heading_deg']):.2f} | "
                     f"{_rms(c['d_pos_m']):.1f} | {parts} |")
        for t in c["targets"]:
            if abs(t["gap_m"]) > 1.0:
                big += 1
                heading_big += abs(t["heading_part_m"]) >= abs(t["position_part_m"])
    lines += ["", f"Targets whose margins differ by more than 1 m: {big}; the heading part is the larger "
              f"in {heading_big} of them."]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("keep", type=Path, help="the folder benchmarks/sitl_flights.py --keep wrote")
    ap.add_argument("--markdown", type=Path)
    args = ap.parse_args()
    cases = [c for m in MISSIONS for w in WINDS if (c := compare(args.keep, m, w)) is not None]
    if not cases:
        print(f"no kept flights in {args.keep}", file=sys.stderr)
        return 2
    text = report(cases)
    print(text)
    if args.markdown:
        args.markdown.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
