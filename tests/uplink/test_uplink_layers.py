"""Arrows run one way in the uplink area (issue 11): the shared layers (autopilots, wire, formats)
import no stage; the uplink imports neither the mission layer nor the commands; the mock's protocol
side imports neither the mission layer nor the uplink (the ground station's code); no library module
of the uplink area names a command-line option or imports argparse."""

from __future__ import annotations

import ast
import re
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
    return out


def _files(*subs: str) -> list[Path]:
    out: list[Path] = []
    for sub in subs:
        p = PKG / sub
        out += sorted(p.rglob("*.py")) if p.is_dir() else [p.with_suffix(".py")]
    return out


@pytest.mark.parametrize("f", _files("autopilots", "wire", "formats"), ids=lambda f: f.name)
def test_shared_layers_import_no_stage(f: Path) -> None:
    bad = [m for m in _imports(f) if m.startswith("lrta_mav.") and m.split(".")[1] in STAGES]
    assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


@pytest.mark.parametrize("f", _files("uplink"), ids=lambda f: f.name)
def test_uplink_imports_no_mission_or_commands(f: Path) -> None:
    bad = [m for m in _imports(f) if m.startswith(("lrta_mav.mission", "lrta_mav.commands", "lrta_mav.cli",
                                                   "lrta_mav.mock", "argparse"))]
    assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


@pytest.mark.parametrize("f", [f for f in _files("mock") if f.name != "flight.py"], ids=lambda f: f.name)
def test_mock_protocol_imports_neither_mission_nor_uplink(f: Path) -> None:
    bad = [m for m in _imports(f) if m.startswith(("lrta_mav.mission", "lrta_mav.uplink", "lrta_mav.commands"))]
    assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


@pytest.mark.parametrize("f", _files("uplink", "mock", "autopilots", "wire", "formats"), ids=lambda f: f.name)
def test_library_names_no_command_line_option(f: Path) -> None:
    text = f.read_text(encoding="utf-8")
    assert "argparse" not in _imports(f)
    options = re.findall(r'"(--[a-z][a-z-]+)', text)
    assert not options, f"{f.relative_to(PKG.parent)} names {options}"
