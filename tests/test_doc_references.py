"""Every cross-reference in the docs resolves (issue 11).

Checked: relative Markdown links in every ``*.md`` of the repository, and every path of the
repository named in a Markdown file or in the package's source (docstrings, help texts, messages):
a name that starts with one of the repository's top-level folders must exist. Paths under
``../shared/`` (the development checkout's neighbour, absent from a user's clone) may be cited by
the Markdown files as provenance only; the package itself never cites them (see
``tests/test_architecture.py``). Output folders a command creates (``out/``) and patterns with
wildcards or placeholders are not paths.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOP = ("docs", "lrta_mav", "tests", "missions", "scenarios", "sitl_fixtures", "benchmarks", "examples", ".ci")
_PATH = re.compile(r"(?<![\w./-])((?:{})/[\w./+-]*[\w/])".format("|".join(re.escape(t) for t in TOP)))
_OUTPUT_OPTION = re.compile(r"(?:(?:--out|--output|-o|--markdown|--plot|--record|--json-out)[ =]|default=[\"'])$")
#: Named before they were written, by work still under way; may only shrink.
KNOWN_MISSING: set[str] = set()
_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
_SKIP_DIRS = {".git", ".venv", "venv", "node_modules", ".hypothesis", ".xdg-cache", "build", "dist",
              ".pytest_cache", ".mypy_cache", ".ruff_cache"}  # tool caches: not the repository's documents


def _files(pattern: str) -> list[Path]:
    return sorted(p for p in ROOT.rglob(pattern) if not _SKIP_DIRS & set(p.relative_to(ROOT).parts))


def _exists(name: str) -> bool:
    name = name.rstrip("/.")
    if not name:
        return True
    # `lrta_mav/planner/tree.py::child_pose` or `module.py:123` style suffixes
    name = re.split(r"::|:(?=\d)", name)[0]
    p = ROOT / name
    if p.exists():
        return True
    # a module named with dots after its file (`lrta_mav/planner/tree.child_pose`)
    if (ROOT / (name.split(".")[0] + ".py")).exists() or (ROOT / name.split(".")[0]).is_dir():
        return True
    return False


def _named_paths(text: str) -> set[str]:
    found = set()
    for m in _PATH.finditer(text):
        name = m.group(1)
        following = text[m.end(): m.end() + 2]
        if any(c in name + following for c in "*{}<>$[") or name.startswith("out/"):
            continue
        if _OUTPUT_OPTION.search(text[max(0, m.start() - 16): m.start()]):
            continue  # a file a command is asked to write, not a reference
        found.add(name)
    return found


MARKDOWN = _files("*.md")
#: The package and the benchmark scripts (tests name temporary files of their own making).
SOURCES = [p for p in _files("*.py") if p.relative_to(ROOT).parts[0] in ("lrta_mav", "benchmarks")]


@pytest.mark.parametrize("md", MARKDOWN, ids=lambda p: str(p.relative_to(ROOT)))
def test_markdown_links_resolve(md: Path) -> None:
    text = md.read_text(encoding="utf-8")
    bad = []
    for target in _LINK.findall(text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        target = target.split("#")[0]
        if target.startswith("../shared/") or target.startswith("../../shared/"):
            continue
        if not (md.parent / target).exists():
            bad.append(target)
    assert not bad, f"{md.relative_to(ROOT)} links to missing files: {bad}"


@pytest.mark.parametrize("path", MARKDOWN + SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_named_repository_paths_exist(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    rel = path.relative_to(ROOT)
    missing = sorted(n for n in _named_paths(text) if not _exists(n) and f"{rel}: {n}" not in KNOWN_MISSING)
    assert not missing, f"{rel} names files that do not exist: {missing}"


def test_known_missing_files_are_still_missing() -> None:
    """The allowance above shrinks: a file that now exists is removed from it."""
    exist = sorted(k for k in KNOWN_MISSING if _exists(k.split(": ", 1)[1]))
    assert not exist, f"remove from KNOWN_MISSING: {exist}"


def test_planner_contract_is_cited_by_its_repository_path() -> None:
    """``PLANNER.md`` lives at ``docs/PLANNER.md``; a bare name sends a reader to ``../shared``."""
    assert (ROOT / "docs" / "PLANNER.md").is_file()
    bad = []
    for p in SOURCES:
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
            if re.search(r"(?<![\w/.-])PLANNER\.md", line):
                bad.append(f"{p.relative_to(ROOT)}:{i}")
    assert not bad, f"cite docs/PLANNER.md, not PLANNER.md: {bad}"
