"""``lrta-mav bench`` on the command line: a small sweep end to end, and one-line errors for bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.bench.log import read_rows
from lrta_mav.cli import main


def test_small_sweep_writes_csv_summary_and_all_three_figures(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "o"
    rc = main(["bench", "--scenarios", "2", "--targets", "1,3", "--steps", "0.25,0.6", "--time-limit", "20",
               "--workers", "0", "--out", str(out)])
    assert rc == 0
    rows, _ = read_rows(out / "results.csv")
    assert len(rows) == 2 * 2 * 2 * 2  # scenarios x targets x steps x algorithms
    for name in ("fig11_path_length.png", "fig12_node_visits.png", "fig13_targets.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = (out / "summary.md").read_text()
    assert "8,000,000 (10 s)" in summary
    assert "Step-size series" in summary and "Target-count series" in summary
    assert "16 runs done, 0 already done" in capsys.readouterr().out
    # Re-running without --resume refuses to clobber; with --resume nothing is left to do.
    assert main(["bench", "--scenarios", "2", "--targets", "1,3", "--steps", "0.25,0.6", "--time-limit", "20",
                 "--workers", "0", "--out", str(out)]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["bench", "--scenarios", "2", "--targets", "1,3", "--steps", "0.25,0.6", "--time-limit", "20",
                 "--workers", "0", "--out", str(out), "--resume"]) == 0
    assert "0 runs done, 16 already done" in capsys.readouterr().out
    (out / "summary.md").unlink()
    assert main(["bench", "--out", str(out), "--report-only"]) == 0
    assert "Command: `lrta-mav " in (out / "summary.md").read_text()  # kept from the sweep's own run


@pytest.mark.parametrize("argv, needle", [
    (["--targets", "0"], "--targets"),
    (["--steps", "2.0"], "--steps"),
    (["--algorithms", "dijkstra"], "dijkstra"),
    (["--heuristic", "magic"], "magic"),
    (["--algorithms", "astar", "--heuristic", "paper"], "admissible"),
    (["--scenarios", "0"], "--scenarios"),
    (["--time-limit", "-1"], "--time-limit"),
])
def test_bad_options_are_one_line_errors(argv: list[str], needle: str, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["bench", "--out", str(tmp_path / "x"), *argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert needle in err and len(err.splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "x" / "results.csv").exists()


def test_report_only_without_results_names_the_file(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "--out", str(tmp_path / "none"), "--report-only"]) == 2
    assert "results.csv" in capsys.readouterr().err


def test_out_that_is_a_file_is_one_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["bench", "--scenarios", "1", "--steps", "0.6", "--targets", "1", "--workers", "0",
                 "--out", str(f)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "not a folder" in err and str(f) in err and len(err.strip().splitlines()) == 1
    assert main(["validate", "--scenarios", "1", "--steps", "0.6", "--out", str(f / "sub")]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and str(f) in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command,argv,option", [
    ("bench", ["--scenarios", "1e3"], "--scenarios"),
    ("bench", ["--steps", "0.2,x"], "--steps"),
    ("bench", ["--targets", "0"], "--targets"),
    ("bench", ["--algorithms", "lrta,bfs"], "--algorithms"),
    ("bench", ["--out", "/proc/x"], "--out"),
    ("validate", ["--scenarios", "1e3"], "--scenarios"),
    ("validate", ["--pin-size", "0"], "--pin-size"),
    ("validate", ["-o", "/proc/x"], "--out"),
])
def test_bad_bench_and_validate_options_are_one_line_exit_2(command, argv, option):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "lrta_mav", command, *argv], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "Traceback" not in out.stderr, out.stderr
