"""No file of the repository names a path of the machine it was written on (the brief: "No
machine paths in the repository; name files by their path in the repo").

Checked: every text file under the repository's own folders (the tool caches and virtual
environments left aside), for an absolute path into a home, scratch or work folder. Benchmark
scripts record their command lines in ``benchmarks/results``; an output folder outside the
repository is recorded as ``<out>`` (``benchmarks/planner_bench.py``'s ``recorded_command``).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_SKIP_DIRS = {".git", ".venv", "venv", "node_modules", ".hypothesis", ".xdg-cache", "build", "dist",
              ".pytest_cache", ".mypy_cache", ".ruff_cache", "__pycache__"}
_TEXT = {".py", ".md", ".json", ".yaml", ".yml", ".toml", ".txt", ".cfg", ".ini", ".sh", ".waypoints",
         ".plan", ".kml", ".geojson", ".csv", ""}
# An absolute path into a machine's scratch, home or work folders (the names are split so that
# this file does not match itself).
_MACHINE_PATH = re.compile(r"(?<![\w.~-])/(?:t" r"mp|ho" r"me|ro" r"ot|wo" r"rk|Us" r"ers)/[\w.-]")


def _text_files() -> list[Path]:
    """The repository's files: git's list where this is a checkout, else every file but caches."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True,
                                timeout=60).stdout.decode().split("\0")
        files = [ROOT / name for name in listed if name]
    except (OSError, subprocess.SubprocessError):
        files = [p for p in ROOT.rglob("*") if not _SKIP_DIRS & set(p.relative_to(ROOT).parts)]
    return sorted(p for p in files if p.is_file() and p.suffix in _TEXT and p.stat().st_size < 5_000_000)


def test_no_file_names_a_machine_path() -> None:
    found = []
    for p in _text_files():
        try:
            text = p.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if _MACHINE_PATH.search(line):
                found.append(f"{p.relative_to(ROOT)}:{n}: {line.strip()[:120]}")
    assert not found, "machine paths in the repository:\n" + "\n".join(found[:20])


def test_the_pattern_finds_what_it_is_for() -> None:
    assert _MACHINE_PATH.search('"command": "python x.py --out /t' 'mp/p13/planner"')
    assert _MACHINE_PATH.search("see /ho" "me/user/x")
    assert not _MACHINE_PATH.search("benchmarks/results/planner.json and ../shared/sitl/README.md")
    assert not _MACHINE_PATH.search("https://example.org/tmp/x")
