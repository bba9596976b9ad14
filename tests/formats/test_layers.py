"""Arrows run one way in the input/output layers (issue 11): base modules import only base
modules, ``formats`` imports no stage (the cycle formats/summary <-> mission/pipeline stays
gone), and nothing outside ``commands``/``cli`` imports argparse."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[2] / "lrta_mav"
STAGES = {"mission", "uplink", "sim", "mock", "replay", "bench", "commands", "cli"}
BASE = {"items", "geo", "errors", "fsutil", "docload"}


def _imports(path: Path) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


@pytest.mark.parametrize("name", sorted(BASE))
def test_base_imports_only_base(name: str) -> None:
    bad = [m for m in _imports(PKG / f"{name}.py") if m.startswith("lrta_mav.") and m.split(".")[1] not in BASE]
    assert not bad, f"lrta_mav/{name}.py imports {bad}"


@pytest.mark.parametrize("path", sorted((PKG / "formats").glob("*.py")), ids=lambda p: p.name)
def test_formats_import_no_stage(path: Path) -> None:
    bad = [m for m in _imports(path) if m.startswith("lrta_mav.") and m.split(".")[1] in STAGES]
    assert not bad, f"{path.relative_to(PKG.parent)} imports {bad}"


def test_only_the_command_line_imports_argparse() -> None:
    bad = [str(p.relative_to(PKG.parent)) for p in PKG.rglob("*.py")
           if "argparse" in _imports(p) and p.parent.name != "commands" and p.name != "cli.py"]
    assert not bad, f"argparse outside commands/ and cli.py: {bad}"
