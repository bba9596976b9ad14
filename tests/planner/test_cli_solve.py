"""``lrta-mav solve`` as the console script and as ``python -m lrta_mav``."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from lrta_mav.cli import main
from lrta_mav.planner import scenario_from_dict
from lrta_mav.planner.check import check_claims
from tests.helpers.planner import load_conformance

CASE = load_conformance()[8]  # N3 dpsi 0.30


@pytest.fixture()
def scenario_file(tmp_path):
    p = tmp_path / "scn.json"
    p.write_text(json.dumps(CASE["scenario"]))
    return p


@pytest.mark.parametrize("alg", ["lrta", "nilrta", "astar"])
def test_json_result_replays(scenario_file, capsys, alg):
    assert main(["solve", str(scenario_file), "--algorithm", alg, "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    for key in ("length", "steps", "moves", "order", "node_visits", "trials", "converged", "lower_bound",
                "time_s", "status", "nodes_created", "peak_nodes", "node_visits_to_best", "first_sensed_depth"):
        assert key in res
    check_claims(scenario_from_dict(CASE["scenario"]), res, optimal_steps=CASE["exact"]["k"])
    if alg != "nilrta":
        assert res["converged"] and res["steps"] == CASE["exact"]["k"]


def test_human_output_and_plot(scenario_file, tmp_path, capsys):
    png = tmp_path / "p.png"
    assert main(["solve", str(scenario_file), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "proven optimal" in out and "node visits" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_console_script_and_module_agree(scenario_file):
    exe = shutil.which("lrta-mav") or str(__import__("pathlib").Path(sys.executable).parent / "lrta-mav")
    a = subprocess.run([exe, "solve", str(scenario_file), "--json"], capture_output=True, text=True, timeout=120)
    b = subprocess.run([sys.executable, "-m", "lrta_mav", "solve", str(scenario_file), "--json"],
                       capture_output=True, text=True, timeout=120)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    assert json.loads(a.stdout)["moves"] == json.loads(b.stdout)["moves"]


def test_bad_options_are_clear(scenario_file, capsys):
    assert main(["solve", str(scenario_file), "--time-limit", "-1"]) == 2
    assert "--time-limit" in capsys.readouterr().err
    assert main(["solve", str(scenario_file), "--heuristic", "magic"]) == 2
    assert main(["solve", str(scenario_file), "-a", "astar", "--heuristic", "paper"]) == 2


def test_plain_lrta_switch_and_bound_visits(scenario_file, capsys):
    assert main(["solve", str(scenario_file), "--no-pair-bounds", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["bound_visits"] == 0 and res["converged"]
    assert res["bound_visits"] <= res["node_visits"]


@pytest.mark.parametrize("argv,option", [
    (["--node-limit", "1e5"], "--node-limit"),
    (["--time-limit", "soon"], "--time-limit"),
    (["--max-nodes", "2"], "--max-nodes"),
    (["--algorithm", "dijkstra"], "--algorithm"),
    (["--engine", "gpu"], "--engine"),
    (["--plot", "/proc/x.png"], "--plot"),
    (["--out", "/proc/nope/r.json"], "--out"),
])
def test_bad_options_are_one_line_exit_2_before_any_work(scenario_file, tmp_path, argv, option):
    out = subprocess.run([sys.executable, "-m", "lrta_mav", "solve", str(scenario_file), *argv],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "Traceback" not in out.stderr, out.stderr
    assert out.stdout == ""


@pytest.mark.parametrize("flag", ["-o", "--out"])
def test_json_result_to_a_file(scenario_file, tmp_path, capsys, flag):
    dest = tmp_path / "r.json"
    assert main(["solve", str(scenario_file), flag, str(dest)]) == 0
    printed = capsys.readouterr().out
    assert "proven optimal" in printed and str(dest) in printed
    res = json.loads(dest.read_text())
    check_claims(scenario_from_dict(CASE["scenario"]), res, optimal_steps=CASE["exact"]["k"])
    assert res["kernels"] in ("aot", "jit") and res["prepare_s"] >= 0.0
