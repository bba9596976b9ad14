"""The command line: argument errors, unusable output paths, one-line errors (issue 10 arguments,
issue 11 scaffolding)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from lrta_mav import cli

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "missions" / "three_targets.yaml"


def _run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "lrta_mav", *args], capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL)


def _scenario(tmp_path: Path) -> Path:
    p = tmp_path / "s.yaml"
    p.write_text("turn_radius: 1\nstep: 0.3\nfootprint: {length: 1.2, width: 0.5}\n"
                 "start: {x: 0, y: 0, heading: 0}\ntargets: [[0.5, 2.0]]\n")
    return p


def test_bad_value_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    try:  # argparse's type error (SystemExit) or the command's own check (InputError, returned)
        code = cli.main(["solve", str(_scenario(tmp_path)), "--node-limit", "1e5"])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "--node-limit" in err and "'1e5'" in err and "usage" not in err


def test_unknown_argument_prints_the_subcommands_usage(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["plan", "--bogus", str(MISSION)])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert "usage: lrta-mav plan" in err and "COMMAND ..." not in err
    assert err.strip().splitlines()[-1] == "lrta-mav plan: error: unrecognized arguments: --bogus"


def test_missing_command_module_is_not_skipped(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "COMMAND_MODULES", (*cli.COMMAND_MODULES, "no_such_command"))
    with pytest.raises(ModuleNotFoundError):
        cli.build_parser()


def test_error_line_escapes_control_characters() -> None:
    assert cli.one_line("a\nb\x1b[31mc\x00") == "a / b\\x1b[31mc\\x00"


def test_every_command_takes_o_and_out() -> None:
    parser = cli.build_parser()
    missing = []
    for action in parser._actions:
        if hasattr(action, "choices") and isinstance(action.choices, dict):
            for name, sub in action.choices.items():
                flags = {s for a in sub._actions for s in a.option_strings}
                writes = {"-o", "--out", "--output"} & flags
                if writes and not {"-o", "--out"} <= flags:
                    missing.append(name)
    assert not missing, f"commands with an output but not both -o and --out: {missing}"


def _unusable_cases(tmp_path: Path) -> list[tuple[str, list[str]]]:
    scen = str(_scenario(tmp_path))
    wpl = tmp_path / "m.waypoints"
    wpl.write_text("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t-35.36\t149.16\t584\t1\n")
    cases = []
    for bad in ("/proc/x/out.png", str(tmp_path), str(tmp_path / ("x" * 300 + ".png"))):
        cases += [
            ("plan -o", ["plan", str(MISSION), "-o", bad if bad != str(tmp_path) else str(wpl)]),
            ("solve --plot", ["solve", scen, "--plot", bad]),
            ("download -o", ["download", "--connect", "udpout:127.0.0.1:9", "-o",
                             bad.replace(".png", ".waypoints") if bad.endswith(".png") else bad]),
            ("simulate -o", ["simulate", str(MISSION), "-o", bad.replace(".png", ".tlog")]),
            ("bench --out", ["bench", "--out", bad if bad != str(tmp_path) else str(wpl), "--scenarios", "1"]),
            ("validate --out", ["validate", "--out", bad if bad != str(tmp_path) else str(wpl)]),
        ]
    return cases


@pytest.mark.parametrize("index", range(18))
def test_unusable_output_path_is_one_line_exit_2(tmp_path: Path, index: int,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    if not os.path.isdir("/proc/self"):
        pytest.skip("no /proc")
    label, argv = _unusable_cases(tmp_path)[index]
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert code == 2, f"{label} {argv[-1][:40]}: exit {code}: {err[-300:]}"
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, f"{label}: {err[-500:]}"


def test_a_command_loads_only_its_own_module(tmp_path: Path) -> None:
    """`lrta-mav solve` builds the parser of `solve` alone: no other command module is imported
    (issue 13: the solve path pays only for what solve uses)."""
    code = ("import sys\nfrom lrta_mav import cli\n"
            f"code = cli.main(['solve', {str(_scenario(tmp_path))!r}, '--json'])\n"
            "print(sorted(m for m in sys.modules if m.rpartition('.')[2] in cli.COMMAND_MODULES))\n"
            "sys.exit(code)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                       stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr
    loaded = r.stdout.strip().splitlines()[-1]
    assert loaded == "['lrta_mav.commands.solve']", loaded


def test_help_still_lists_every_command() -> None:
    text = cli.build_parser().format_help()
    for name in cli.COMMAND_MODULES:
        assert name.replace("_", "-") in text


_THREADS_CODE = """
import os, sys
from lrta_mav.cli import main
rc = main(["solve", sys.argv[1], "--json"])
import numpy  # already imported by solve
print(os.environ.get("OPENBLAS_NUM_THREADS"), rc)
"""


def test_the_command_line_caps_openblas_to_one_thread_unless_the_user_set_it() -> None:
    scenario = str(Path(__file__).resolve().parents[2] / "scenarios" / "three_targets.yaml")
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    r = subprocess.run([sys.executable, "-c", _THREADS_CODE, scenario], capture_output=True, text=True,
                       timeout=300, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "1 0"
    r = subprocess.run([sys.executable, "-c", _THREADS_CODE, scenario], capture_output=True, text=True,
                       timeout=300, env={**env, "OPENBLAS_NUM_THREADS": "2"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "2 0"
