"""Keep numba's on-disk cache of the planner honest across edits.

numba (``cache=True``) stamps a cached function with its own source file only. The search loops in
``compiled.py`` and ``reach.py`` inline the tree formulas and heuristics of ``tree.py`` and
``heuristics.py``, so after an edit of those files alone a stale compiled loop would be loaded.
:func:`refresh` hashes the planner's compiled sources and, when the hash differs from the one
recorded beside the cache, removes the cached planner functions so numba compiles them again.
It never raises: an unwritable cache folder simply stays as it is (an installed package gets new
files, hence new stamps, on every upgrade anyway).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

SOURCES = ("tree.py", "heuristics.py", "reach.py", "compiled.py")
STAMP = "lrta_mav_planner.sha1"


def _cache_dirs(src: Path) -> list[Path]:
    dirs = [src / "__pycache__"]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        # numba mirrors the source folder's absolute path below NUMBA_CACHE_DIR
        dirs.append(Path(env) / src.resolve().relative_to(src.resolve().anchor))
    return dirs


def refresh() -> None:
    """Drop cached planner machine code if any planner source changed since it was cached."""
    src = Path(__file__).resolve().parent
    h = hashlib.sha1()
    try:
        for name in SOURCES:
            h.update((src / name).read_bytes())
    except OSError:
        return
    digest = h.hexdigest()
    for d in _cache_dirs(src):
        stamp = d / STAMP
        try:
            if stamp.read_text() == digest:
                continue
        except OSError:
            pass
        if not d.is_dir():
            continue
        try:
            for stem in SOURCES:
                for f in d.glob(stem[:-3] + ".*.nb[ic]"):
                    f.unlink()
            stamp.write_text(digest)
        except OSError:
            continue
