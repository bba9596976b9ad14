"""Sweeps: reproducible on any number of workers, resumable, and losing no finished run when interrupted."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lrta_mav.bench.log import read_rows
from lrta_mav.bench.runs import RunSpec, execute
from lrta_mav.bench.sweep import SweepConfig, paper_settings, run_sweep
from lrta_mav.errors import InputError
from lrta_mav.planner import solve
from lrta_mav.planner.tree import replay_moves

#: Columns that are measurements of the machine, not results of the search.
TIMING = {"search_time_s", "time_to_best_s", "wall_time_s"}

SMALL = SweepConfig(scenarios=4, seed=40, settings=((1, 0.6), (2, 0.5), (2, 0.45)),
                    algorithms=("lrta", "nilrta"), time_limit_s=20.0)


def _results(rows: list[dict]) -> dict[str, dict]:
    return {r["run_id"]: {k: v for k, v in r.items() if k not in TIMING} for r in rows}


def _quiet() -> io.StringIO:
    return io.StringIO()


def test_paper_settings_are_the_two_series() -> None:
    s = paper_settings()
    assert [st for n, st in s if n == 3][:10] == [0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65]
    assert sorted(n for n, st in s if st == 0.25) == [1, 2, 3, 4, 5, 6, 7, 8]
    assert len(s) == 17  # (3, 0.25) is shared by both series
    assert paper_settings([2, 4], None) == ((2, 0.25), (4, 0.25))
    assert paper_settings(None, [0.3]) == ((3, 0.3),)


def test_rows_replay_and_are_the_same_on_any_number_of_workers(tmp_path: Path) -> None:
    one = run_sweep(SMALL, tmp_path / "w0", workers=0, progress_stream=_quiet())
    assert one.done == one.total == 24 and not one.failed
    rows0, _ = read_rows(tmp_path / "w0" / "results.csv")
    run_sweep(SMALL, tmp_path / "w2", workers=2, progress_stream=_quiet())
    rows2, _ = read_rows(tmp_path / "w2" / "results.csv")
    assert _results(rows0) == _results(rows2)
    assert len(rows0) == 24
    for r in rows0:
        spec = RunSpec(seed=r["seed"], n_targets=r["n_targets"], step=r["step"], algorithm=r["algorithm"])
        from lrta_mav.bench.scenarios import paper_scenario

        rep = replay_moves(paper_scenario(spec.seed, spec.n_targets, spec.step), r["moves"])
        assert rep.all_sensed
        assert r["steps"] == len(r["moves"]) and r["length"] == pytest.approx(r["steps"] * r["step"])
        assert r["lower_bound"] <= r["length"] + 1e-12
        if r["converged"]:
            assert r["lower_bound"] == pytest.approx(r["length"])


def test_rows_equal_a_direct_solve() -> None:
    from lrta_mav.bench.scenarios import paper_scenario
    from lrta_mav.planner.result import Limits

    row = execute(RunSpec(seed=3, n_targets=3, step=0.45, algorithm="lrta", time_limit_s=20.0))
    res = solve(paper_scenario(3, 3, 0.45), algorithm="lrta", limits=Limits(time_s=20.0))
    assert row["moves"] == res.moves and row["node_visits"] == res.stats.node_visits
    assert row["converged"] == res.converged


def test_resume_skips_finished_runs_and_refuses_changed_settings(tmp_path: Path) -> None:
    out = tmp_path / "r"
    first = run_sweep(SMALL, out, workers=0, progress_stream=_quiet())
    rows, _ = read_rows(out / "results.csv")
    # Lose the last 5 rows as an interruption would, with a half-written line.
    lines = (out / "results.csv").read_text().splitlines(keepends=True)
    (out / "results.csv").write_text("".join(lines[:-5]) + lines[-5][:20])
    with pytest.raises(InputError, match="resume=True"):
        run_sweep(SMALL, out, workers=0, progress_stream=_quiet())
    again = run_sweep(SMALL, out, workers=0, resume=True, progress_stream=_quiet())
    assert again.skipped == first.total - 5 and again.done == 5
    rows2, dropped = read_rows(out / "results.csv")
    assert dropped == 0 and _results(rows2) == _results(rows)
    bigger = SweepConfig(**{**SMALL.__dict__, "scenarios": 5})
    more = run_sweep(bigger, out, workers=0, resume=True, progress_stream=_quiet())
    assert more.done == 6 and more.skipped == 24
    changed = SweepConfig(**{**SMALL.__dict__, "time_limit_s": 1.0})
    with pytest.raises(InputError, match="time_limit_s"):
        run_sweep(changed, out, workers=0, resume=True, progress_stream=_quiet())


def killing_solve(scenario, **kwargs):  # type: ignore[no-untyped-def]
    """Stand-in solver: the worker solving seed 42 dies the first time (marker file from the env)."""
    marker = Path(os.environ["LRTA_TEST_KILL_MARKER"])
    if scenario.start.x == _seed42_x() and not marker.exists():
        marker.write_text("killed")
        os._exit(9)
    return solve(scenario, **kwargs)


def _seed42_x() -> float:
    from lrta_mav.bench.scenarios import paper_scenario

    return paper_scenario(42, 1, 0.6).start.x


def test_a_killed_worker_loses_no_finished_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LRTA_TEST_KILL_MARKER", str(tmp_path / "marker"))
    cfg = SweepConfig(scenarios=4, seed=40, settings=((1, 0.6), (2, 0.5)), algorithms=("lrta",),
                      time_limit_s=20.0, solver=f"{__name__}:killing_solve")
    err = io.StringIO()
    outcome = run_sweep(cfg, tmp_path / "k", workers=2, progress_stream=err)
    assert (tmp_path / "marker").exists()  # the worker really died
    assert "restarting the pool" in err.getvalue()
    rows, _ = read_rows(tmp_path / "k" / "results.csv")
    assert outcome.done == len(rows) == 8 and not outcome.failed
    ref = run_sweep(SweepConfig(**{**cfg.__dict__, "solver": "lrta_mav.planner:solve"}), tmp_path / "ref",
                    workers=0, progress_stream=_quiet())
    assert ref.done == 8
    assert _results(rows) == _results(read_rows(tmp_path / "ref" / "results.csv")[0])


def test_ctrl_c_keeps_finished_runs_and_resume_completes(tmp_path: Path) -> None:
    out = tmp_path / "c"
    cmd = [sys.executable, "-m", "lrta_mav", "bench", "--scenarios", "30", "--seed", "3", "--targets", "3",
           "--steps", "0.3", "--algorithms", "lrta", "--heuristic", "paper", "--time-limit", "20",
           "--workers", "1", "--out", str(out), "--progress-interval", "0.2"]
    # default SIGINT handling in the child even when this test runs from a background job (which
    # ignores SIGINT, and children inherit that)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    csv = out / "results.csv"
    deadline = time.monotonic() + 40
    while time.monotonic() < deadline:
        if csv.exists() and len(csv.read_text().splitlines()) >= 4:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=30)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    rows, dropped = read_rows(csv)
    assert 3 <= len(rows) < 30 and dropped == 0
    done = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    rows2, _ = read_rows(csv)
    assert len(rows2) == 30
    assert _results(rows) == {k: v for k, v in _results(rows2).items() if k in _results(rows)}
    assert (out / "summary.md").exists()
    assert not (out / "fig12_node_visits.png").exists()  # one step size: no curve to draw
