"""Shared test fixtures."""

from __future__ import annotations

import os
import subprocess
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from lrta_mav.mission import PlannedMission

# the first-sensing tables are cached per user; tests use a private cache so they never depend on
# (or pollute) the user's
os.environ.setdefault("XDG_CACHE_HOME", os.path.join(os.path.dirname(__file__), "..", ".pytest_cache", "xdg"))

#: Longest the kernel builds may take [s] (each, both at once); the session's end waits for them.
PREBUILD_TIMEOUT_S = 900.0
#: Test folders (and files) that never load the compiled kernels, or only in a handful of tests:
#: collected first, so that on a fresh checkout the workers run them while the kernels build.
KERNEL_FREE_FIRST = ("tests/uplink/", "tests/mock/", "tests/sim/", "tests/geo/", "tests/dubins/", "tests/fsutil/",
                     "tests/cli/", "tests/docload/", "tests/test_doc_references.py")

#: The kernel builds running beside the tests: (mode, child process).
_prebuild: list[tuple[str, subprocess.Popen[str]]] = []


def pytest_sessionstart(session: pytest.Session) -> None:
    """On a fresh checkout, start building both kinds of compiled kernels at once, beside the tests.

    The ahead-of-time build (about 47 CPU s) and the just-in-time compile that
    ``tests/planner/test_kernels.py`` needs (about 41 CPU s) run side by side in two child processes
    of the controller (or of the only process with ``-n 0``), started before pytest-xdist starts its
    workers. The tests do not wait for them: the kernel-free tests come first
    (:data:`KERNEL_FREE_FIRST`; the uplink tests mostly wait on real peers' timers), and a test that
    needs a kernel meanwhile waits on the build's lock (both builds take one, in
    lrta_mav/planner/kernels/__init__.py) and then loads what was built. Nothing runs when both
    caches exist; a failed build is left for the tests to report (they load the kernels themselves
    and say why).
    """
    import sys

    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    from lrta_mav.planner.kernels import aot_buildable, is_cached

    modes = [m for m in ("jit", "aot") if not is_cached(m) and (m == "jit" or aot_buildable() is None)]
    if not modes:
        return
    code = ("import sys, time; t0 = time.monotonic(); from lrta_mav.planner.kernels import load; "
            "load(sys.argv[1]); print(f'{time.monotonic() - t0:.0f}')")
    _prebuild.extend((m, subprocess.Popen([sys.executable, "-c", code, m], stdout=subprocess.PIPE,
                                          stderr=subprocess.DEVNULL, text=True)) for m in modes)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Kernel-free tests first (:data:`KERNEL_FREE_FIRST`), each group in collection order. The order
    is the same in every worker (pytest-xdist requires it), with or without a build running."""

    def late(item: pytest.Item) -> bool:
        return not item.nodeid.startswith(KERNEL_FREE_FIRST)

    items.sort(key=late)  # stable


def pytest_sessionfinish(session: pytest.Session) -> None:
    """Wait for the kernel builds started at the session's start and say how long they took."""
    if not _prebuild:
        return
    took = []
    for mode, p in _prebuild:
        try:
            out, _ = p.communicate(timeout=PREBUILD_TIMEOUT_S)
            took.append(f"{mode} {out.strip() or '?'} s" if p.returncode == 0 else f"{mode} failed")
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            took.append(f"{mode} timed out")
    _prebuild.clear()
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(f"built the compiled planner kernels beside the tests ({', '.join(took)} of wall time)")


@pytest.fixture(scope="session")
def planned_examples(tmp_path_factory: pytest.TempPathFactory) -> dict[str, PlannedMission]:
    """``name -> PlannedMission`` of every example mission, planned once in the whole session
    (shared by the workers: tests/helpers/planned.py)."""
    from tests.helpers.planned import PlannedOnFirstUse, session_root

    return PlannedOnFirstUse(session_root(tmp_path_factory.getbasetemp()) / "planned-examples")
