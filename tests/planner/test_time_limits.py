"""Time limits are honoured whatever the input, and one-off preparation is not charged to them.

Issue 10: ``solve --time-limit 5`` ran 55-180 s on far or degenerate scenarios, and on a cold run
table builds and compilation counted against the search budget. Wall-clock assertions here are
generous (the documented tolerance is 0.25 s plus 5 %; the tests allow seconds) so that a loaded
machine does not fail them; what they catch is a limit ignored for a whole phase.
"""

from __future__ import annotations

import time

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.errors import PlanningError
from lrta_mav.planner import Footprint, Limits, Pose, Scenario, kernels, prepare, reach

LIMIT_S = 0.5
SLACK_S = 3.0  # far above the documented tolerance: only a limit ignored for a whole phase fails

FAR = Scenario(targets=((300.0, 0.0), (0.5, 0.5), (-200.0, 100.0), (150.0, -250.0)), start=Pose(0.0, 0.0, 0.0),
               step=0.2)
#: A footprint far smaller than a move at a large step: pursuit steps over the targets and the
#: exact leg search for one target is long.
DEGENERATE = Scenario(targets=((3.0, 2.0), (0.5, 0.5), (-2.0, 1.0)), start=Pose(0.0, 0.0, 0.0), step=1.2,
                      lookback=0, footprint=Footprint(0.003, 0.003))
MANY = paper_scenario(77, 16, 0.25, wind=(0.2, 0.1))


@pytest.mark.parametrize("scenario", [FAR, DEGENERATE, MANY], ids=["far", "degenerate", "16-targets-wind"])
@pytest.mark.parametrize("algorithm", ["lrta", "nilrta", "astar"])
def test_the_search_stops_near_its_time_limit(scenario, algorithm):
    search = prepare(scenario, algorithm)
    t0 = time.monotonic()
    try:
        res = search.run(Limits(time_s=LIMIT_S))
    except PlanningError as exc:  # no feasible path (within the leg's depth, or before the limit): said so
        assert "no feasible path" in str(exc)
    else:
        assert res.status in ("stopped:time", "converged", "no_improvement")
        assert res.stats.time_s <= LIMIT_S + SLACK_S
    assert time.monotonic() - t0 <= LIMIT_S + SLACK_S


def test_table_builds_happen_before_the_search_clock(tmp_path, monkeypatch):
    kernels.load()  # the kernels stay loaded; only the table cache is fresh
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    scn = paper_scenario(11, 3, 0.37)  # a step no other test uses: its table is built here
    try:
        reach.first_sensing_table.cache_clear()
        t0 = time.monotonic()
        reach.first_sensing_table(0.37, 1.2, 0.5, 2)
        build_s = time.monotonic() - t0
        reach.cache_path(0.37, 1.2, 0.5, 2).unlink()
        reach.first_sensing_table.cache_clear()
        limit = max(0.02, build_s / 5)  # a budget the build alone would eat five times over
        res = prepare(scn, "lrta").run(Limits(time_s=limit))
    finally:
        reach.first_sensing_table.cache_clear()
    assert res.converged  # the search had its whole budget (it needs a few milliseconds)
    assert res.stats.prepare_s > limit
    assert res.stats.time_s < res.stats.prepare_s
