"""The example missions of ``missions/``, each planned once per test session for all workers.

The suite runs on several xdist workers; a session-scoped fixture alone plans an example once
per worker that asks for it (``three_targets_tight`` costs about 18 CPU s). :class:`PlannedOnFirstUse`
plans it in the first worker that asks and pickles it into the session's shared temporary folder
under an exclusive ``flock``; the other workers wait for the lock and load the pickle. The folder
belongs to this session only, so the cache never outlives the code that planned it.
"""

from __future__ import annotations

import fcntl
import os
import pickle
from pathlib import Path

from lrta_mav.mission import PlannedMission, plan_mission_file
from tests.helpers.missions import EXAMPLES, MISSIONS

#: The search limit the shared plans use [s] (every example converges or stops long before it).
TIME_LIMIT_S = 15.0


def session_root(basetemp: Path) -> Path:
    """The folder every worker of this session shares: the parent of an xdist worker's
    ``basetemp`` (``.../pytest-N/popen-gwK``), else ``basetemp`` itself."""
    return basetemp.parent if os.environ.get("PYTEST_XDIST_WORKER") else basetemp


class PlannedOnFirstUse(dict[str, PlannedMission]):
    """``name -> PlannedMission`` of ``missions/NAME``, planned on first use in the whole session.

    Parameters
    ----------
    cache_dir : Path
        The session's shared folder for the pickles (created if needed).
    """

    def __init__(self, cache_dir: Path) -> None:
        super().__init__()
        self.cache_dir = cache_dir
        cache_dir.mkdir(parents=True, exist_ok=True)

    def __missing__(self, name: str) -> PlannedMission:
        if name not in EXAMPLES:
            raise KeyError(name)
        pickled = self.cache_dir / f"{name}.pickle"
        with open(self.cache_dir / f"{name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # the first worker plans; the others wait here
            if pickled.exists():
                pm = pickle.loads(pickled.read_bytes())
            else:
                pm = plan_mission_file(MISSIONS / name, time_limit_s=TIME_LIMIT_S)
                tmp = pickled.with_suffix(".tmp")
                tmp.write_bytes(pickle.dumps(pm))
                tmp.replace(pickled)
        assert isinstance(pm, PlannedMission)
        self[name] = pm
        return pm
