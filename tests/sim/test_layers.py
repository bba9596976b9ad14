"""Arrows run one way in the flight area (issue 11): the shared layers (guidance, telemetry)
import no stage, and the flight model and the replay do not import each other."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[2] / "lrta_mav"
STAGES = ("mission", "uplink", "sim", "mock", "replay", "bench", "commands", "cli")


def _imports(path: Path) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m.startswith("lrta_mav")}


def _files(sub: str) -> list[Path]:
    p = PKG / sub
    return sorted(p.rglob("*.py")) if p.is_dir() else [p.with_suffix(".py")]


@pytest.mark.parametrize("layer", ["guidance", "telemetry"])
def test_shared_flight_layers_import_no_stage(layer: str) -> None:
    for f in _files(layer):
        bad = [m for m in _imports(f) if m.split(".")[1] in STAGES]
        assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


@pytest.mark.parametrize("stage, other", [("sim", "replay"), ("replay", "sim")])
def test_sim_and_replay_do_not_import_each_other(stage: str, other: str) -> None:
    for f in _files(stage):
        bad = [m for m in _imports(f) if m.startswith(f"lrta_mav.{other}")]
        assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


def test_the_flight_library_names_no_command_line_option() -> None:
    for sub in ("sim", "replay", "telemetry", "guidance", "mock/flight"):
        for f in _files(sub):
            text = f.read_text(encoding="utf-8")
            for opt in ("--airspeed", "--roll-limit", "--wind-speed", "--speedup", "--navl1-period"):
                assert f'"{opt}"' not in text, f"{f.relative_to(PKG.parent)} names {opt}"
