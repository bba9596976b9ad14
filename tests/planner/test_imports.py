"""The planner's house (issue 11): a shared layer that imports no stage, no import cycle among its
modules (lazy imports inside functions included), no side effects at import, one home for the
move letters, and docs that exist in the repository."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "lrta_mav"
PLANNER = PKG / "planner"
STAGES = ("mission", "uplink", "sim", "mock", "replay", "bench", "commands", "cli", "formats", "waypoints")


def _module(path: Path) -> str:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Every lrta_mav module ``path`` imports, at module level or inside functions."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)  # "from pkg import module"
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m.startswith("lrta_mav")}


def _graph() -> dict[str, set[str]]:
    files = {_module(f): f for f in PLANNER.rglob("*.py")}
    return {m: {i for i in _imports(f) if i in files and i != m} for m, f in files.items()}


def test_the_planner_imports_no_stage():
    for f in PLANNER.rglob("*.py"):
        bad = [m for m in _imports(f) if m.split(".")[1] in STAGES]
        assert not bad, f"{f.relative_to(PKG.parent)} imports {bad}"


def test_no_import_cycle_in_the_planner():
    g = _graph()
    # a package's __init__ re-exporting its modules is not an arrow back from them
    for m in g:
        g[m] = {i for i in g[m] if not m.startswith(i + ".")}
    state: dict[str, int] = {}

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for n in sorted(g[m]):
            if n.startswith(m + "."):
                continue  # a package importing its own submodules
            if state.get(n) == 1:
                raise AssertionError("import cycle: " + " -> ".join(path[path.index(n):] + [n]))
            if n not in state:
                visit(n, path + [n])
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m, [m])


def test_importing_the_planner_loads_no_compiler_and_writes_nothing(tmp_path):
    code = ("import sys\nimport lrta_mav.planner, lrta_mav.planner.search, lrta_mav.planner.kernels, "
            "lrta_mav.planner.reach, lrta_mav.planner.exact, lrta_mav.planner.initial\n"
            "print(sorted(m for m in ('numba', 'matplotlib', 'scipy', 'pymavlink') if m in sys.modules))")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(XDG_CACHE_HOME=str(tmp_path / "cache"), PYTHONDONTWRITEBYTECODE="1")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    assert not (tmp_path / "cache").exists()


def test_the_move_letters_have_one_home():
    for f in PKG.rglob("*.py"):
        if f == PLANNER / "tree.py" or f == PKG / "dubins.py":  # dubins: path words, another fact
            continue
        assert '"LSR"' not in f.read_text(encoding="utf-8"), f"{f.relative_to(PKG.parent)} spells LSR"


def test_planner_docs_cite_only_files_in_the_repository():
    repo = PKG.parent
    assert (repo / "docs" / "PLANNER.md").is_file()
    pattern = re.compile(r"(?<![\w/.])((?:docs|scenarios|benchmarks|tests|lrta_mav)/[\w./-]+\.(?:md|py|yaml|json))")
    for f in [*PLANNER.rglob("*.py"), *(PKG / "commands").glob("*.py"), *(PKG / "bench").glob("*.py")]:
        text = f.read_text(encoding="utf-8")
        assert "../shared" not in text and "shared/design" not in text, f
        assert not re.search(r"(?<!docs/)PLANNER\.md", text), f"{f.relative_to(repo)} cites PLANNER.md without docs/"
        for ref in pattern.findall(text):
            assert (repo / ref).exists(), f"{f.relative_to(repo)} cites {ref}, which does not exist"
