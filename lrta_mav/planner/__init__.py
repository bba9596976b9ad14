"""The planner core: the LRTA* / NILRTA* tree search of Howlett, McLain & Goodrich, and an exact IDA*.

Public API::

    from lrta_mav.planner import Scenario, Pose, Footprint, Limits, solve, load_scenario
    result = solve(scenario, algorithm="lrta", limits=Limits(time_s=10))

or, to keep one-off work (kernel loading, table builds) out of a time budget::

    search = prepare(scenario, algorithm="nilrta")   # search.prepare_s says what it cost
    result = search.run(Limits(deadline=t_end))

The planner knows nothing of files (beyond scenario loading), MAVLink or metres: lengths are in
the scenario's own unit (that of ``turn_radius``). Semantics: docs/PLANNER.md. Importing the
package loads no compiled code and writes nothing.
"""

from lrta_mav.planner.result import Limits, PairBounds, SearchResult, SearchStats
from lrta_mav.planner.scenario import Footprint, Pose, Scenario, load_scenario, scenario_from_dict
from lrta_mav.planner.search import ALGORITHMS, DEFAULT_NI_TRIALS, PreparedSearch, prepare, solve
from lrta_mav.planner.tree import ground_track, move_track, replay_moves

__all__ = [
    "ALGORITHMS", "DEFAULT_NI_TRIALS", "Footprint", "Limits", "PairBounds", "Pose", "PreparedSearch",
    "Scenario", "SearchResult", "SearchStats", "ground_track", "load_scenario", "move_track", "prepare",
    "replay_moves", "scenario_from_dict", "solve",
]
