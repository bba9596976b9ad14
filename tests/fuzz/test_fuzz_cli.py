"""Property-based fuzzing of every command's inputs (issue 10): damaged example files through the
real command line, in a child interpreter with a memory limit.

Properties for every case: the exit code is in the documented set; stderr holds no traceback; an
exit 2 is exactly one line naming the file; each case stays within its time and memory limits;
``plan`` never leaves a partial or mixed output folder. ``LRTA_MAV_FUZZ=long`` runs the long profile.
"""

from __future__ import annotations

import itertools
import json
import shutil
import struct
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.helpers.fuzz import PLAN_EXAMPLES, PROFILE, ROOT, CaseResult, CliWorker, register_profiles
from tests.helpers.fuzz_strategies import damaged_bytes, json_document, waypoints_text, yaml_document

register_profiles()
MISSIONS = sorted((ROOT / "missions").glob("*.yaml"))
FLIGHTS = ROOT / "sitl_fixtures" / "flights"
#: Per case: wall-clock limit [s] (plan gets --time-budget 10) and peak resident memory [MiB].
TIME_LIMIT_S = 60.0
MEMORY_LIMIT_MB = 1500.0
_counter = itertools.count()
STATS: dict[str, list[CaseResult]] = {}


def _check(r: CaseResult, family: str, allowed: set[int], names_file: str) -> None:
    STATS.setdefault(family, []).append(r)
    assert not r.timed_out, f"{family}: ran past {TIME_LIMIT_S} s: {r.argv}"
    assert r.code in allowed, f"{family}: exit {r.code} not in {sorted(allowed)}: {r.err[-2000:]}"
    assert "Traceback" not in r.err, f"{family}: traceback: {r.err[-3000:]}"
    assert r.rss_mb < MEMORY_LIMIT_MB, f"{family}: {r.rss_mb:.0f} MiB"
    if r.code == 2:
        lines = r.err.strip().splitlines()
        assert len(lines) == 1, f"{family}: exit 2 with {len(lines)} lines: {r.err[-2000:]}"
        assert lines[0].startswith("lrta-mav: error: ") and names_file in lines[0], lines[0]
        assert "\x1b" not in lines[0] and "\x00" not in lines[0]


def _case_dir(fuzz_dir: Path) -> Path:
    d = fuzz_dir / f"c{next(_counter)}"
    d.mkdir()
    return d


@pytest.mark.parametrize("base", MISSIONS, ids=[p.stem for p in MISSIONS])
def test_mission_files(base: Path, worker: CliWorker, fuzz_dir: Path) -> None:
    text = base.read_text()

    @settings(settings.get_profile(PROFILE), max_examples=PLAN_EXAMPLES)
    @given(doc=yaml_document(text))
    def run(doc: str) -> None:
        d = _case_dir(fuzz_dir)
        m = d / "m.yaml"
        m.write_text(doc, encoding="utf-8", errors="surrogatepass")
        out = d / "out"
        r = worker.run(["plan", str(m), "-o", str(out), "--time-budget", "10", "--time-limit", "1"], TIME_LIMIT_S)
        _check(r, "plan", {0, 2, 3}, str(m))
        if r.code == 0:
            names = sorted(p.name for p in out.iterdir())
            assert names == sorted(f"m{s}" for s in (".waypoints", ".plan", ".geojson", ".kml", ".summary.json",
                                                     ".png")), names
            from lrta_mav.formats.summary import read_summary
            from lrta_mav.formats.wpl import read_wpl
            from lrta_mav.items import items_digest

            assert read_summary(out / "m.summary.json").items_digest == items_digest(read_wpl(out / "m.waypoints"))
        else:
            assert not out.exists(), f"plan failed (exit {r.code}) but left {out}"
        assert not [p for p in d.iterdir() if p.name.endswith(".tmp")]
        shutil.rmtree(d)

    run()


SCENARIO = """turn_radius: 1
step: 0.3
lookback: 2
footprint: {length: 1.2, width: 0.5}
start: {x: 0, y: 0, heading: 0.5}
targets: [[0.5, 2.0], [1.5, 1.0], [-0.7, 1.6]]
"""


def test_scenario_files(worker: CliWorker, fuzz_dir: Path) -> None:
    @settings(settings.get_profile(PROFILE))
    @given(doc=yaml_document(SCENARIO), as_json=st.booleans())
    def run(doc: str, as_json: bool) -> None:
        d = _case_dir(fuzz_dir)
        p = d / "s.yaml"
        if as_json:
            from lrta_mav.docload import parse_yaml
            from lrta_mav.errors import InputError

            try:  # the bounded loader: an alias bomb must not blow up the test process itself
                doc = json.dumps(parse_yaml(doc))
                p = d / "s.json"
            except (InputError, ValueError):
                pass
        p.write_text(doc, encoding="utf-8", errors="surrogatepass")
        r = worker.run(["solve", str(p), "--algorithm", "nilrta", "--time-limit", "0.5", "--json"], TIME_LIMIT_S)
        _check(r, "solve", {0, 2, 3}, str(p))
        shutil.rmtree(d)

    run()


@pytest.fixture(scope="module")
def plan_outputs(worker: CliWorker, fuzz_dir: Path) -> Path:
    out = fuzz_dir / "ref"
    r = worker.run(["plan", str(ROOT / "missions" / "three_targets.yaml"), "-o", str(out)], 300)
    assert r.code == 0, r.err
    return out


def test_waypoints_and_plan_files(worker: CliWorker, fuzz_dir: Path, plan_outputs: Path) -> None:
    bases = {".waypoints": [(FLIGHTS / "arc_roll45_wprad30.waypoints").read_text(),
                            (plan_outputs / "three_targets.waypoints").read_text()],
             ".plan": [(plan_outputs / "three_targets.plan").read_text()]}

    @settings(settings.get_profile(PROFILE))
    @given(data=st.data())
    def run(data: st.DataObject) -> None:
        suffix = data.draw(st.sampled_from([".waypoints", ".plan"]))
        base = data.draw(st.sampled_from(bases[suffix]))
        doc = data.draw(waypoints_text(base) if suffix == ".waypoints" else json_document(base))
        d = _case_dir(fuzz_dir)
        p = d / f"m{suffix}"
        p.write_text(doc, encoding="utf-8", errors="surrogatepass")
        # the uplink reads and checks the file before it opens the link; nobody listens on port 9
        r = worker.run(["upload", str(p), "--connect", "udpout:127.0.0.1:9", "--heartbeat-timeout", "0.2", "-q",
                        "--backup", str(d / "b.waypoints")], TIME_LIMIT_S)
        _check(r, "upload", {2, 4}, str(p))
        shutil.rmtree(d)

    run()


def _tlog_records(data: bytes) -> list[tuple[int, int]]:
    """(offset, length) of each record of a tlog: 8-byte timestamp + MAVLink 2 / 1 packet."""
    out, i = [], 0
    while i + 10 <= len(data):
        magic = data[i + 8]
        if magic == 0xFD:
            n = 8 + 10 + data[i + 9] + 2 + (13 if data[i + 10] & 1 else 0)
        elif magic == 0xFE:
            n = 8 + 6 + data[i + 9] + 2
        else:
            break
        out.append((i, n))
        i += n
    return out


@pytest.fixture(scope="module")
def tlogs() -> list[bytes]:
    raw = (FLIGHTS / "arc_roll45_wprad30.tlog").read_bytes()
    recs = _tlog_records(raw)
    cut = recs[min(len(recs) - 1, 1500)][0]
    base = raw[:cut]
    variants = [base]
    for stamp in (b"\x00" * 8, b"\xff" * 8):
        buf = bytearray(base)
        for off, _ in _tlog_records(base):
            buf[off:off + 8] = stamp
        variants.append(bytes(buf))
    assert struct.unpack(">Q", variants[1][:8])[0] == 0
    return variants


def test_damaged_tlogs(worker: CliWorker, fuzz_dir: Path, tlogs: list[bytes], plan_outputs: Path) -> None:
    plans = [str(FLIGHTS / "arc_roll45_wprad30.waypoints"), str(plan_outputs / "three_targets.summary.json")]

    @settings(settings.get_profile(PROFILE))
    @given(data=st.data())
    def run(data: st.DataObject) -> None:
        log = data.draw(damaged_bytes(data.draw(st.sampled_from(tlogs))))
        d = _case_dir(fuzz_dir)
        p = d / "f.tlog"
        p.write_bytes(log)
        r = worker.run(["replay", str(p), "--plan", data.draw(st.sampled_from(plans)), "--json"], TIME_LIMIT_S)
        _check(r, "replay", {0, 2, 8}, str(p))
        shutil.rmtree(d)

    run()


def test_summary_files(worker: CliWorker, fuzz_dir: Path, tlogs: list[bytes], plan_outputs: Path) -> None:
    base = (plan_outputs / "three_targets.summary.json").read_text()

    @settings(settings.get_profile(PROFILE))
    @given(doc=json_document(base))
    def run(doc: str) -> None:
        d = _case_dir(fuzz_dir)
        log = d / "f.tlog"
        log.write_bytes(tlogs[0])
        p = d / "m.summary.json"
        p.write_text(doc, encoding="utf-8", errors="surrogatepass")
        r = worker.run(["replay", str(log), "--plan", str(p), "--json"], TIME_LIMIT_S)
        _check(r, "replay-summary", {0, 2, 8}, str(p))
        shutil.rmtree(d)

    run()


def test_zz_report(worker: CliWorker) -> None:
    """Print what the fuzz run tried (cases, worst time and memory per command)."""
    lines = [f"fuzz profile {PROFILE}: {worker.cases} cases, {worker.restarts} worker restarts"]
    for fam, rs in STATS.items():
        codes: dict[int | None, int] = {}
        for r in rs:
            codes[r.code] = codes.get(r.code, 0) + 1
        lines.append(f"  {fam}: {len(rs)} cases, exit codes {dict(sorted(codes.items(), key=str))}, "
                     f"max wall {max(r.wall_s for r in rs):.2f} s, max cpu {max(r.cpu_s for r in rs):.2f} s, "
                     f"max peak RSS {max(r.rss_mb for r in rs):.0f} MiB")
    print("\n" + "\n".join(lines))
