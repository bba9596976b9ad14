"""How many targets the flight model still sees on the example missions in 0, 5 and 10 m/s wind.

Usage (from the repository root)::

    python benchmarks/wind_targets.py [missions/*.yaml] [--speeds 0 5 10] [--directions 0 90 180 270]

Each mission is planned once (``plan_mission_file``), then flown in the flight model
(``lrta_mav.sim``, calibrated against ArduPlane SITL; the mission's airspeed, bank limit,
NAVL1_PERIOD/DAMPING and WP_RADIUS) in a steady wind of each speed from each direction, and the
flown track is checked with ``lrta_mav.replay`` (footprint at the vehicle heading, the planner's
sensing test). Prints one row per mission, speed and direction, then a summary per speed.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

from lrta_mav.fsutil import write_atomic
from lrta_mav.mission.files import load_sim_mission
from lrta_mav.replay.analysis import ReplayReport, replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.sim.config import Wind
from lrta_mav.sim.run import simulate
from lrta_mav.sim.track import track_from_flight


def fly(mission: Path, speeds: list[float], directions: list[float]) -> list[tuple[float, float, ReplayReport]]:
    sm = load_sim_mission(mission)
    plan = load_plan(mission)
    rows = []
    for v in speeds:
        for d in (directions if v > 0 else [0.0]):
            log = simulate(sm.items, replace(sm.config, wind=Wind(v, d)), source=str(mission))
            rows.append((v, d, replay(track_from_flight(log, str(mission)), plan)))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("missions", nargs="*", type=Path)
    ap.add_argument("--speeds", nargs="+", type=float, default=[0.0, 5.0, 10.0])
    ap.add_argument("--directions", nargs="+", type=float, default=[0.0, 90.0, 180.0, 270.0])
    ap.add_argument("--markdown", type=Path, help="file whose wind table (between markers) to replace")
    a = ap.parse_args(argv)
    missions = a.missions or sorted(Path("missions").glob("*.yaml"))
    lines = ["| mission | wind m/s | from deg | targets seen | min margin m | missed | x-track RMS m |",
             "|---|---|---|---|---|---|---|"]
    per_speed: dict[float, list[int]] = {v: [0, 0] for v in a.speeds}
    t0 = time.perf_counter()
    for m in missions:
        for v, d, rep in fly(m, a.speeds, a.directions):
            margins = [t.margin_m for t in rep.targets if t.margin_m is not None]
            missed = [t.name for t in rep.targets if not t.seen]
            lines.append(f"| {m.stem} | {v:g} | {d:g} | {rep.targets_seen}/{len(rep.targets)} | "
                         f"{min(margins):+.1f} | {', '.join(missed) or '-'} | {rep.xtrack_rms_m:.1f} |")
            per_speed[v][0] += rep.targets_seen
            per_speed[v][1] += len(rep.targets)
    summ = [f"- wind {v:g} m/s: {seen}/{total} targets seen over {len(missions)} missions"
            + ("" if v == 0 else f" x {len(a.directions)} directions") for v, (seen, total) in per_speed.items()]
    print("\n".join(lines))
    print()
    print("\n".join(summ))
    print(f"- {time.perf_counter() - t0:.1f} s")
    if a.markdown:
        start, end = "<!-- wind-table:start -->", "<!-- wind-table:end -->"
        text = a.markdown.read_text()
        if start not in text or end not in text:
            print(f"{a.markdown}: markers not found", file=sys.stderr)
            return 2
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        write_atomic(a.markdown, head + start + "\n\n" + "\n".join(summ) + "\n\n" + "\n".join(lines)
                     + "\n" + end + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())
