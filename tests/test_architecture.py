"""The house rules of ``lrta_mav``, checked on the source (issue 11).

- Import arrows run one way: no cycle between the package's units (a top-level module or
  sub-package), nor between the modules inside one unit.
- Layers: ``commands`` / ``cli`` on top, then the stages, then the shared layers, then the base.
  A unit imports only units of its own layer or below; a few arrows inside a layer are forbidden
  outright (the mock is a vehicle: it knows neither the mission planner nor the ground station's
  uploader; the flight model and the replay are independent).
- The library knows nothing of the command line: only ``commands/`` and ``cli.py`` import
  ``argparse`` or name a command-line option.
- Importing any module has no side effects: no file is created, nothing is printed.

Imports under ``if TYPE_CHECKING:`` count too (an arrow is an arrow, even for the type checker).
"""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "lrta_mav"

#: Layer of each unit, lowest first. A unit not listed here fails the test: place it deliberately.
LAYERS: dict[str, int] = {}
for _rank, _units in enumerate(
    [
        # base: plain values, errors, files
        ("__init__", "errors", "items", "geo", "fsutil", "docload", "wire"),
        # shared layers used by the stages
        ("planner", "formats", "telemetry", "autopilots", "guidance", "dubins", "mapplot"),
        # stages
        ("sim", "mission", "uplink", "mock", "replay", "bench", "waypoints"),
        # the command line
        ("commands", "cli", "__main__"),
    ]
):
    for _u in _units:
        LAYERS[_u] = _rank

#: Violations present when this test was written, each owned by an open piece of work. The list
#: may only shrink: a new violation fails, and so does an entry here that no longer occurs.
KNOWN_CYCLES: set[frozenset[str]] = set()
KNOWN_BAD_ARROWS: set[str] = set()

KNOWN_OPTION_NAMES: set[str] = set()
KNOWN_OUTSIDE_CITATIONS: set[str] = set()

#: Arrows forbidden even where the layers would allow them: (importer unit, imported unit).
FORBIDDEN = {
    ("mock", "mission"),
    ("mock", "uplink"),
    ("mock", "replay"),
    ("sim", "replay"),
    ("replay", "sim"),
    ("sim", "mission"),
    ("formats", "mission"),
    ("formats", "planner"),
    ("telemetry", "replay"),
    ("telemetry", "sim"),
}


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _resolve(importer: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = importer.split(".")
    if not is_pkg:
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """Every ``lrta_mav`` module that ``name`` imports (the longest known prefix of each import)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()
    is_pkg = path.name == "__init__.py"
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mod = _resolve(name, is_pkg, node)
            targets = [f"{mod}.{a.name}" for a in node.names] + [mod]
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t.startswith("lrta_mav") and t != name:
                found.add(t)
    return found


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    known = set(mods)
    return {m: _imports(m, p, known) for m, p in mods.items()}


def _unit(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one member (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(10_000, sys.getrecursionlimit()))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_every_unit_has_a_layer() -> None:
    units = {_unit(m) for m in _modules()}
    assert not units - set(LAYERS), f"place these in LAYERS: {sorted(units - set(LAYERS))}"


def test_no_cycle_between_units() -> None:
    g = _graph()
    ug: dict[str, set[str]] = {}
    for m, deps in g.items():
        ug.setdefault(_unit(m), set()).update(_unit(d) for d in deps if _unit(d) != _unit(m))
    # the package's own __init__ may re-export; it is not a unit others depend on for cycles
    for deps in ug.values():
        deps.discard("__init__")
    assert not _cycles(ug), f"import cycles between units: {_cycles(ug)}"


def test_no_cycle_between_modules() -> None:
    g = _graph()
    # a package's __init__ re-exporting its children is not an arrow back from the children
    for m in g:
        g[m] = {d for d in g[m] if not m.startswith(d + ".")}
    found = {frozenset(c) for c in _cycles(g)}
    assert not found - KNOWN_CYCLES, f"new import cycles between modules: {sorted(map(sorted, found - KNOWN_CYCLES))}"
    assert not KNOWN_CYCLES - found, f"gone, remove from KNOWN_CYCLES: {sorted(map(sorted, KNOWN_CYCLES - found))}"


def test_arrows_point_down_the_layers() -> None:
    bad = []
    for m, deps in _graph().items():
        u = _unit(m)
        for d in deps:
            v = _unit(d)
            if v == "__init__" or v == u:
                continue
            if LAYERS.get(v, 99) > LAYERS.get(u, -1) or (u, v) in FORBIDDEN:
                bad.append(f"{m} -> {d}")
    new = sorted(set(bad) - KNOWN_BAD_ARROWS)
    assert not new, "arrows against the layers:\n" + "\n".join(new)
    assert not KNOWN_BAD_ARROWS - set(bad), f"gone, remove from KNOWN_BAD_ARROWS: {sorted(KNOWN_BAD_ARROWS - set(bad))}"


def _library_files() -> list[Path]:
    return [p for p in sorted(PKG.rglob("*.py")) if _unit(_module_name(p)) not in ("commands", "cli", "__main__")]


def test_the_library_does_not_import_argparse() -> None:
    bad = [str(p.relative_to(ROOT)) for p in _library_files() if "argparse" in _imports_raw(p)]
    assert not bad, f"argparse outside commands/ and cli.py: {bad}"


def _imports_raw(path: Path) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module.split(".")[0])
    return out


_OPTION = re.compile(r"(?<![\w-])--[a-z][a-z0-9]+(?:-[a-z0-9]+)*")


def test_the_library_names_no_command_line_option() -> None:
    """String constants of the library (messages, not docstrings) never name a CLI option."""
    bad = []
    for p in _library_files():
        tree = ast.parse(p.read_text(encoding="utf-8"))
        docstrings = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                body = node.body
                if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                    docstrings.add(id(body[0].value))
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
                for opt in _OPTION.findall(node.value):
                    bad.append(f"{p.relative_to(ROOT)}: {opt}")
    new = sorted(set(bad) - KNOWN_OPTION_NAMES)
    assert not new, "command-line options named in the library:\n" + "\n".join(new)
    assert not KNOWN_OPTION_NAMES - set(bad), f"gone, remove: {sorted(KNOWN_OPTION_NAMES - set(bad))}"


def test_importing_any_module_has_no_side_effects(tmp_path: Path) -> None:
    home = tmp_path / "home"
    cwd = tmp_path / "cwd"
    home.mkdir()
    cwd.mkdir()
    names = sorted(m for m in _modules() if not m.endswith("__main__"))
    code = "import importlib, sys\nfor n in sys.argv[1:]:\n    importlib.import_module(n)\n"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("XDG_", "LRTA_MAV"))}
    env.update(HOME=str(home), XDG_CACHE_HOME=str(home / ".cache"), XDG_DATA_HOME=str(home / ".local/share"),
               PYTHONPATH=str(ROOT), MPLCONFIGDIR=str(tmp_path / "mpl"), PYTHONDONTWRITEBYTECODE="1",
               NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    r = subprocess.run([sys.executable, "-c", code, *names], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout == "" and r.stderr == "", (r.stdout + r.stderr)[-2000:]
    created = [str(p.relative_to(tmp_path)) for p in [*home.rglob("*"), *cwd.rglob("*")]]
    assert not created, f"importing the package created files: {created}"


def test_the_package_cites_no_file_outside_the_repository() -> None:
    """A user's clone has no ``../shared``: the package's docs name files of the repository only."""
    bad = {f"{p.relative_to(ROOT)}: {marker}" for p in PKG.rglob("*.py")
           for marker in ("sitl_recordings", "../shared", "shared/design")
           if marker in p.read_text(encoding="utf-8")}
    assert not bad - KNOWN_OUTSIDE_CITATIONS, f"named outside the repository: {sorted(bad - KNOWN_OUTSIDE_CITATIONS)}"
    assert not KNOWN_OUTSIDE_CITATIONS - bad, f"gone, remove: {sorted(KNOWN_OUTSIDE_CITATIONS - bad)}"


def test_tests_import_helpers_not_conftests() -> None:
    """Tests share code through the ``tests/helpers`` package or fixtures, never a conftest module."""
    bad = []
    for path in sorted((ROOT / "tests").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([node.module or ""] if isinstance(node, ast.ImportFrom)
                     else [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            bad += [f"{path.relative_to(ROOT)}: {n}" for n in names if n.split(".")[-1] == "conftest"]
    assert not bad, bad
