"""``plan`` replaces its output set as a whole: real SIGKILLs while it writes (issue 10, outputs)."""

from __future__ import annotations

import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lrta_mav.formats.summary import read_summary
from lrta_mav.formats.wpl import read_wpl
from lrta_mav.items import items_digest

MISSIONS = Path(__file__).resolve().parents[2] / "missions"


def _plan(mission: Path, out: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, "-m", "lrta_mav", "plan", str(mission), "-o", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _set_version(out: Path, refs: dict[str, Path]) -> str:
    """Which reference set every file of ``out`` is (fails on a cut file or a mix)."""
    versions = set(refs)
    for f in sorted(refs["A"].iterdir()):
        got = (out / f.name).read_bytes()
        if f.name.endswith(".summary.json"):
            digest = read_summary(out / f.name).items_digest
            match = [v for v, d in refs.items() if read_summary(d / f.name).items_digest == digest]
        else:
            match = [v for v, d in refs.items() if (d / f.name).read_bytes() == got]
        assert match, f"{f.name} is neither the old nor the new file (cut?)"
        versions &= set(match)  # a file equal in both versions (the map) fits either
    assert len(versions) == 1, "output folder mixes old and new files"
    # and the summary describes the .waypoints beside it
    stem = next(p.name[: -len(".waypoints")] for p in out.glob("*.waypoints"))
    assert read_summary(out / f"{stem}.summary.json").items_digest == items_digest(read_wpl(out / f"{stem}.waypoints"))
    return versions.pop()


@pytest.mark.slow
def test_sigkill_while_writing_never_leaves_a_mix(tmp_path: Path) -> None:
    """Plan B into a folder that holds plan A; SIGKILL 0.1-300 ms (log-uniform) after the first
    temporary appears, twice; every time the folder holds A or B whole, and the next run leaves
    no temporary behind (the writer's own kill test, tests/fsutil/test_file_set.py, kills 12 times;
    each round here costs two whole ``plan`` runs)."""
    a = tmp_path / "a" / "m.yaml"
    b = tmp_path / "b" / "m.yaml"
    a.parent.mkdir()
    b.parent.mkdir()
    text = (MISSIONS / "three_targets.yaml").read_text()
    a.write_text(text)
    b.write_text(text.replace("altitude_m: 100", "altitude_m: 120"))
    refs = {"A": tmp_path / "refA", "B": tmp_path / "refB"}
    for v, m in (("A", a), ("B", b)):
        p = _plan(m, refs[v])
        assert p.wait(timeout=300) == 0, p.stderr.read() if p.stderr else ""
    work = tmp_path / "work"
    work.mkdir()
    out = work / "out"
    rng = random.Random(7)
    outcomes = []
    for _ in range(2):
        if out.exists():
            shutil.rmtree(out)
        shutil.copytree(refs["A"], out)
        proc = _plan(b, out)
        t0 = time.monotonic()
        killed = False
        while proc.poll() is None and time.monotonic() - t0 < 120:
            entries = list(work.iterdir()) + list(out.iterdir())
            if any(e.name.endswith(".tmp") and not e.name.startswith(".lrta-mav-probe") for e in entries):
                time.sleep(10 ** rng.uniform(-4.0, -0.5))  # 0.1-300 ms, log-uniform
                proc.send_signal(signal.SIGKILL)
                killed = True
                break
            time.sleep(0.0005)
        proc.wait(timeout=60)
        outcomes.append((killed, _set_version(out, refs)))
        # the next (complete) run removes what the killed one left
        p = _plan(b, out)
        assert p.wait(timeout=300) == 0
        assert sorted(e.name for e in work.iterdir()) == ["out"]
        assert not [e.name for e in out.iterdir() if e.name.endswith(".tmp")]
        assert _set_version(out, refs) == "B"
    assert sum(k for k, _ in outcomes) >= 1, f"no kill landed while writing: {outcomes}"
    print("kill while writing -> folder held:", outcomes)


def test_replay_tells_a_summary_from_another_plans_waypoints(tmp_path: Path) -> None:
    from lrta_mav.cli import main
    from lrta_mav.errors import InputError
    from lrta_mav.replay.plan import load_plan

    text = (MISSIONS / "three_targets.yaml").read_text()
    for d, alt in (("a", 100), ("b", 120)):
        (tmp_path / d).mkdir()
        (tmp_path / d / "m.yaml").write_text(text.replace("altitude_m: 100", f"altitude_m: {alt}"))
        assert main(["plan", str(tmp_path / d / "m.yaml"), "-o", str(tmp_path / d / "out"), "--json"]) == 0
    summary = tmp_path / "a" / "out" / "m.summary.json"
    assert load_plan(str(summary)).name == "three_targets"
    # the mix a killed per-file writer used to leave: a new .waypoints beside the old summary
    shutil.copy(tmp_path / "b" / "out" / "m.waypoints", tmp_path / "a" / "out" / "m.waypoints")
    with pytest.raises(InputError, match="describes another mission than m.waypoints"):
        load_plan(str(summary))
