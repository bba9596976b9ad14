"""The planner core: the LRTA* / NILRTA* tree search of Howlett, McLain & Goodrich, and an exact IDA*.

Public API::

    from lrta_mav.planner import Scenario, Pose, Footprint, Limits, solve, load_scenario
    result = solve(scenario, algorithm="lrta", limits=Limits(time_s=10))

The planner knows nothing of files (beyond scenario loading), MAVLink or metres: lengths are in
the scenario's own unit (that of ``turn_radius``).
"""

from lrta_mav.planner import _numba_cache

_numba_cache.refresh()

from lrta_mav.planner.result import Limits, SearchResult, SearchStats  # noqa: E402
from lrta_mav.planner.scenario import Footprint, Pose, Scenario, load_scenario, scenario_from_dict  # noqa: E402
from lrta_mav.planner.search import ALGORITHMS, DEFAULT_NI_TRIALS, solve  # noqa: E402
from lrta_mav.planner.tree import replay_moves  # noqa: E402

__all__ = [
    "ALGORITHMS", "DEFAULT_NI_TRIALS", "Footprint", "Limits", "Pose", "Scenario", "SearchResult",
    "SearchStats", "load_scenario", "replay_moves", "scenario_from_dict", "solve",
]
