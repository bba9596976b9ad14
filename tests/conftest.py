"""Shared test fixtures."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from lrta_mav.mission import PlannedMission

# the first-sensing tables are cached per user; tests use a private cache so they never depend on
# (or pollute) the user's
os.environ.setdefault("XDG_CACHE_HOME", os.path.join(os.path.dirname(__file__), "..", ".pytest_cache", "xdg"))

#: Longest the kernel builds before the first test may take [s] (each, both at once).
PREBUILD_TIMEOUT_S = 900.0


def pytest_sessionstart(session: pytest.Session) -> None:
    """On a fresh checkout, build both kinds of compiled kernels at once before any test starts.

    The ahead-of-time build (about a minute, one core) runs under a lock: left to the tests, one
    worker builds while the other waits for it, and the just-in-time compile that
    ``tests/planner/test_kernels.py`` needs comes later, alone. Here the two run side by side in
    child processes, one per core, in the controller (before pytest-xdist starts its workers) or in
    the only process with ``-n 0``. Nothing runs when both caches exist; a failed build is left
    for the tests to report (they load the kernels themselves and say why).
    """
    import subprocess
    import sys

    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    from lrta_mav.planner.kernels import aot_buildable, is_cached

    modes = [m for m in ("jit", "aot") if not is_cached(m) and (m == "jit" or aot_buildable() is None)]
    if not modes:
        return
    import time

    t0 = time.monotonic()
    code = "import sys; from lrta_mav.planner.kernels import load; load(sys.argv[1])"
    procs = [subprocess.Popen([sys.executable, "-c", code, m], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for m in modes]
    for p in procs:
        try:
            p.wait(timeout=PREBUILD_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    # said apart, because pytest's own "passed in" time starts after this hook
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(f"built the compiled planner kernels ({', '.join(modes)}) in "
                            f"{time.monotonic() - t0:.0f} s before the tests")


@pytest.fixture(scope="session")
def planned_examples(tmp_path_factory: pytest.TempPathFactory) -> dict[str, PlannedMission]:
    """``name -> PlannedMission`` of every example mission, planned once in the whole session
    (shared by the workers: tests/helpers/planned.py)."""
    from tests.helpers.planned import PlannedOnFirstUse, session_root

    return PlannedOnFirstUse(session_root(tmp_path_factory.getbasetemp()) / "planned-examples")
