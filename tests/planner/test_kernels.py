"""The compiled kernels: ahead-of-time and just-in-time builds of the same sources give identical searches,
and a warm ``lrta-mav solve`` with the ahead-of-time kernels runs without importing numba."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, solve
from lrta_mav.planner.kernels import MODES, aot_buildable, load, source_digest

CASES = [(seed, n, step) for seed in range(3) for n, step in ((3, 0.3), (4, 0.25), (3, 0.6))]


def _aot_or_skip():
    why = aot_buildable()
    if why is not None:
        pytest.skip(f"ahead-of-time kernels cannot be built here: {why}")
    return load("aot")


def test_modes_and_digest():
    assert MODES == ("auto", "aot", "jit")
    d = source_digest()
    assert len(d) == 40 and d == source_digest()
    with pytest.raises(ValueError, match="unknown kernel mode"):
        load("fast")


@pytest.mark.parametrize(("seed", "n", "step"), CASES)
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_aot_and_jit_agree(seed, n, step, algorithm):
    aot = _aot_or_skip()
    assert aot.mode == "aot"
    scn = paper_scenario(700 + seed, n, step)
    lim = Limits(node_visits=400_000)
    a = solve(scn, algorithm, limits=lim, ni_trials=500, kernels="aot")
    b = solve(scn, algorithm, limits=lim, ni_trials=500, kernels="jit")
    assert (a.stats.kernels, b.stats.kernels) == ("aot", "jit")
    assert (a.moves, a.status, a.lower_bound_steps) == (b.moves, b.status, b.lower_bound_steps)
    sa, sb = a.stats, b.stats
    assert (sa.node_visits, sa.trials, sa.nodes_created, sa.peak_nodes, sa.bound_visits) == (
        sb.node_visits, sb.trials, sb.nodes_created, sb.peak_nodes, sb.bound_visits)


def test_warm_solve_does_not_import_numba_or_plotting(tmp_path):
    _aot_or_skip()
    p = tmp_path / "s.json"
    p.write_text(json.dumps(paper_scenario(5, 3, 0.3).to_dict()))
    code = ("import sys, io, contextlib\nfrom lrta_mav.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n    rc = main(['solve', sys.argv[1], '--json'])\n"
            "print(rc, sorted(m for m in ('numba', 'matplotlib', 'pymavlink', 'scipy') if m in sys.modules))\n"
            "print(buf.getvalue())")
    out = subprocess.run([sys.executable, "-c", code, str(p)], capture_output=True, text=True, timeout=300,
                         env={**__import__("os").environ, "LRTA_MAV_KERNELS": "aot"})
    assert out.returncode == 0, out.stderr
    first, rest = out.stdout.split("\n", 1)
    assert first == "0 []", first
    assert json.loads(rest)["kernels"] == "aot"


def test_aot_build_runs_from_this_package_not_the_working_directory(tmp_path, monkeypatch):
    """``python -m`` puts the working directory first on the path: a build started inside another
    checkout compiled that checkout's sources under this one's digest (its records then did not match:
    a segmentation fault at the first search). The build child now runs from the package's own folder."""
    import lrta_mav
    import lrta_mav.planner.kernels as kernels

    calls = []

    def fake_run(cmd, **kw):
        calls.append(kw)
        return subprocess.CompletedProcess(cmd, 1, "", "refused by the test")

    decoy = tmp_path / "other_checkout"
    (decoy / "lrta_mav").mkdir(parents=True)
    monkeypatch.chdir(decoy)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setattr(subprocess, "run", fake_run)
    assert kernels._build_aot("0" * 40) is None  # the fake build failed: remembered, no module
    assert len(calls) == 1
    root = calls[0]["cwd"]
    assert root == kernels.package_root()
    assert (root / "lrta_mav" / "__init__.py").resolve() == Path(lrta_mav.__file__).resolve()


def test_is_cached_looks_in_the_cache_folder_of_todays_sources(tmp_path, monkeypatch):
    import lrta_mav.planner.kernels as kernels

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    assert not kernels.is_cached("aot") and not kernels.is_cached("jit")
    aot = kernels._aot_path(source_digest())
    aot.parent.mkdir(parents=True)
    aot.write_bytes(b"")
    (tmp_path / "lrta-mav" / f"jit-{source_digest()[:16]}").mkdir()
    assert kernels.is_cached("aot") and kernels.is_cached("jit")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    assert not kernels.is_cached("jit")  # numba's own folder: not known
    with pytest.raises(ValueError, match="unknown kernel mode"):
        kernels.is_cached("auto")


def test_two_jit_loads_at_once_compile_one_after_the_other(tmp_path, monkeypatch):
    """The just-in-time compile holds a lock per source digest: a second process (here a thread
    with its own open file, which ``flock`` treats alike) waits instead of compiling alongside."""
    import threading
    import time

    import lrta_mav.planner.kernels as kernels
    import lrta_mav.planner.kernels.jit as jit

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    inside, overlaps, done = [0], [], []
    guard = threading.Lock()

    def fake_compile(cache_dir):
        with guard:
            inside[0] += 1
            overlaps.append(inside[0])
        time.sleep(0.3)
        with guard:
            inside[0] -= 1
        return {}

    monkeypatch.setattr(jit, "compile_entry_points", fake_compile)
    monkeypatch.setattr(kernels, "_entry", lambda ns, mode, t0, warm: done.append(mode))
    threads = [threading.Thread(target=kernels._load_jit, args=(source_digest(), 0.0)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=30)
    assert done == ["jit", "jit"]
    assert overlaps == [1, 1], overlaps  # never two compiles at once
    assert (tmp_path / "lrta-mav" / f"jit-{source_digest()[:16]}.lock").exists()
