"""How often a safe upload verifies through a lossy link, with lrta-mav's default options.

Each run: a fresh vehicle holding an old mission of ``--items`` items; lrta-mav's uploader (library
defaults = the command's defaults: adaptive timeouts, backup download, upload, read-back, restore
on failure) uploads a new mission of ``--items`` items through a loopback UDP relay that drops
``--loss`` of the datagrams in each direction (seeded per run). The vehicle's real state afterwards
decides the outcome: ``verified`` (and the vehicle holds the new mission), ``clean failure`` (and it
holds the old one, as the error says), ``loud mixed`` (MixedMissionError, "do not fly"), or the two
outcomes that must never happen: ``FALSE SUCCESS`` (verified but the vehicle does not hold the new
mission) and ``FALSE CLAIM`` (an error that says "restored"/"unchanged" while the vehicle holds
something else).

Vehicles: ``mavsdk`` = MAVSDK's ``MissionRawServer`` (PyPI ``mavsdk>=4``, its C++ library, in its own
process); ``mock`` = lrta-mav's mock with its ArduPilot personality at real, unscaled timings
(re-request 1.02 s, upload abort 8 s).

    nice -n 10 python benchmarks/lossy_link.py --vehicle mavsdk --runs 40
    nice -n 10 python benchmarks/lossy_link.py --vehicle mock --runs 40

Results: ``benchmarks/results/lossy_link_<vehicle>.json`` (every run and a summary) and the
table line printed last, copied into ``benchmarks/results/lossy_link.md``. A long run may be split
(``--first-seed 20 --runs 20 --out DIR``) and the halves combined with ``--merge A.json B.json``.
Run from the repository root.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from lrta_mav.formats.reader import MissionFile  # noqa: E402
from lrta_mav.items import MissionItem  # noqa: E402
from lrta_mav.mock import MockAutopilot  # noqa: E402
from lrta_mav.uplink import MissionError, MixedMissionError, Timing, upload_mission  # noqa: E402
from tests.helpers.mavsdk_peer import MavsdkVehicle, gcs_upload  # noqa: E402
from tests.helpers.relay import UdpRelay  # noqa: E402


def mission(n: int, alt: float) -> tuple[MissionItem, ...]:
    """``n`` items, the first current (MAVSDK's ground station insists), all at ``alt``."""
    return tuple(MissionItem(seq=i, command=16, frame=3, lat_deg=-35.36 + 1e-4 * (i // 10),
                             lon_deg=149.16 + 1e-4 * (i % 10), alt_m=alt, current=int(i == 0)) for i in range(n))


def home_row() -> MissionItem:
    return MissionItem(seq=0, command=16, frame=0, lat_deg=-35.363261, lon_deg=149.16523, alt_m=584.0)


def _held_alts_mock(mock: MockAutopilot) -> list[float]:
    return [it.alt_m for it in mock.mission[1:]]


def one_run(vehicle: str, seed: int, n: int, loss: float) -> dict:  # type: ignore[type-arg]
    old, new = mission(n, 100.0), mission(n, 150.0)
    t0, c0 = time.monotonic(), time.process_time()
    rec: dict = {"seed": seed}  # type: ignore[type-arg]
    if vehicle == "mavsdk":
        ctx: object = MavsdkVehicle()
    else:
        rows = (home_row(), *(it.with_seq(i + 1) for i, it in enumerate(old)))
        ctx = MockAutopilot("udpin:127.0.0.1:0", mission=rows)
        ctx.start()  # type: ignore[attr-defined]
    try:
        if vehicle == "mavsdk":
            v: MavsdkVehicle = ctx  # type: ignore[assignment]
            gcs_upload(v.url, old)
            port = v.port

            def held() -> list[float]:
                return [it.alt_m for it in v.held()]
        else:
            mock: MockAutopilot = ctx  # type: ignore[assignment]
            assert mock.address is not None
            port = mock.address[1]

            def held() -> list[float]:
                return _held_alts_mock(mock)
        new_file = MissionFile(new, None, "items", "new")
        with UdpRelay(port, loss_up=loss, loss_down=loss, seed=seed) as relay:
            try:
                rep = upload_mission(relay.url, new_file, timing=Timing())
            except MixedMissionError as exc:
                rec.update(outcome="loud mixed", step=exc.step, message=exc.message[:300])
            except MissionError as exc:
                if exc.previous_mission_kept and held() != [100.0] * n:
                    rec.update(outcome="FALSE CLAIM", step=exc.step, vehicle=exc.vehicle)
                else:
                    rec.update(outcome="clean failure", step=exc.step, error=type(exc).__name__, result=exc.result,
                               vehicle=exc.vehicle, message=exc.message[:600])
            else:
                ok = rep.verified and held() == [150.0] * n
                rec.update(outcome="verified" if ok else "FALSE SUCCESS", retries=rep.retries, repeats=rep.repeats,
                           attempts=rep.attempts, rtt_ms=None if rep.rtt_s is None else rep.rtt_s * 1e3)
            rec["dropped"] = dict(relay.dropped)
    finally:
        ctx.stop()  # type: ignore[attr-defined]
    rec["duration_s"] = round(time.monotonic() - t0, 2)
    rec["cpu_s"] = round(time.process_time() - c0, 3)
    return rec


def summarise(vehicle: str, runs: list[dict], items: int, loss: float, command: str) -> dict:  # type: ignore[type-arg]
    counts = Counter(r["outcome"] for r in runs)
    verified = counts["verified"]
    return {
        "vehicle": vehicle, "runs": len(runs), "items": items, "loss_each_way": loss,
        "verified": verified, "share_verified": round(verified / len(runs), 4), "outcomes": dict(counts),
        "false_success": counts["FALSE SUCCESS"], "false_claim": counts["FALSE CLAIM"],
        "cpu_s_total": round(sum(r["cpu_s"] for r in runs), 2),
        "median_run_s_timer_bound": statistics.median(r["duration_s"] for r in runs),
        "machine": f"{platform.machine()} {platform.python_version()}",
        "command": command,
    }


def table_line(s: dict) -> str:  # type: ignore[type-arg]
    o = s["outcomes"]
    failed = s["runs"] - s["verified"] - s["false_success"] - s["false_claim"]
    return (f"| {s['vehicle']} | {s['loss_each_way']:.0%} each way | {s['items']} | {s['runs']} | "
            f"**{s['verified']} ({s['share_verified']:.1%})** | {failed} ({o.get('loud mixed', 0)} loud mixed) | "
            f"{s['false_success']} | {s['false_claim']} | `{s['command']}` |")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vehicle", choices=("mavsdk", "mock"), required=True)
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--first-seed", type=int, default=0, help="seeds FIRST..FIRST+RUNS-1 (split a long run)")
    ap.add_argument("--items", type=int, default=100)
    ap.add_argument("--loss", type=float, default=0.20)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results"))
    ap.add_argument("--merge", nargs="+", metavar="JSON",
                    help="no runs: combine the runs of these result files (same vehicle, items, loss) into one")
    args = ap.parse_args()
    if args.merge:
        parts = [json.loads(Path(f).read_text()) for f in args.merge]
        runs = sorted((r for p in parts for r in p["runs"]), key=lambda r: r["seed"])
        first = parts[0]["summary"]
        command = " + ".join(p["summary"]["command"] for p in parts)
        summary = summarise(first["vehicle"], runs, first["items"], first["loss_each_way"], command)
        vehicle = first["vehicle"]
    else:
        runs = []
        for seed in range(args.first_seed, args.first_seed + args.runs):
            r = one_run(args.vehicle, seed, args.items, args.loss)
            runs.append(r)
            print(f"run {seed + 1}/{args.first_seed + args.runs}: {r['outcome']}"
                  + (f" at {r.get('step')}" if r["outcome"] != "verified" else "") + f" ({r['cpu_s']:.2f} s CPU)",
                  flush=True)
        seeds = f" --first-seed {args.first_seed}" if args.first_seed else ""
        command = (f"nice -n 10 python benchmarks/lossy_link.py --vehicle {args.vehicle} --runs {args.runs}{seeds} "
                   f"--items {args.items} --loss {args.loss}")
        summary = summarise(args.vehicle, runs, args.items, args.loss, command)
        vehicle = args.vehicle
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"lossy_link_{vehicle}.json").write_text(json.dumps({"summary": summary, "runs": runs}, indent=1))
    print(json.dumps(summary, indent=1))
    print(table_line(summary))
    return 0 if not (summary["false_success"] or summary["false_claim"]) else 1


if __name__ == "__main__":
    raise SystemExit(main())
