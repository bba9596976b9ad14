"""The learned tree's store kept between searches (lrta_mav/planner/lrta.py) changes no result."""

from __future__ import annotations

import dataclasses

import numpy as np

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, prepare, solve
from lrta_mav.planner import lrta as lrta_driver
from lrta_mav.planner.hvalue import TABLE_DTYPE
from lrta_mav.planner.scenario import scenario_from_dict
from tests.helpers.planner import load_conformance

HARD = next(c for c in load_conformance() if c["id"] == "N6_dpsi0.25_lb2_s1707")


def _signature(res) -> tuple:
    s = res.stats
    return (res.moves, res.status, res.lower_bound_steps, s.node_visits, s.trials, s.nodes_created, s.peak_nodes,
            s.prunes)


def test_a_reused_store_gives_the_results_of_a_fresh_one():
    first = paper_scenario(40_014, 8, 0.25)  # NILRTA* grows the store past its first size
    second = paper_scenario(40_007, 5, 0.25)
    lrta_driver.release_memory()
    fresh = {alg: _signature(solve(second, alg)) for alg in ("nilrta", "lrta")}
    for alg in ("nilrta", "lrta"):
        # without the coarse seed (its tighter first bound keeps this store within its first size)
        solve(first, "nilrta", coarse_trials=0)
        kept = lrta_driver._pool[0]
        assert kept.px.shape[0] > lrta_driver.FIRST_SLOTS  # the grown store was kept, with first's nodes in it
        assert int(kept.ctr[2]) > 0
        assert _signature(solve(second, alg)) == fresh[alg]


def test_a_kept_store_larger_than_the_cap_is_not_used():
    big = paper_scenario(40_014, 8, 0.25)
    small = scenario_from_dict(HARD["scenario"])
    lim = Limits(max_nodes=3_001, trials=3_000)  # pruned at a cap that is no multiple of 3
    lrta_driver.release_memory()
    fresh = _signature(solve(small, "lrta", limits=lim))
    solve(big, "nilrta")
    assert lrta_driver._pool[0].px.shape[0] > 3_001
    again = solve(small, "lrta", limits=lim)
    assert _signature(again) == fresh
    assert again.stats.prunes > 0


def test_the_store_is_released_on_request():
    solve(paper_scenario(40_007, 5, 0.25), "nilrta")
    assert lrta_driver._pool
    lrta_driver.release_memory()
    assert not lrta_driver._pool


def test_the_first_sensing_table_keeps_its_values_in_its_narrower_type():
    p = prepare(paper_scenario(40_007, 3, 0.25), "nilrta")
    assert p.heur.table.dtype == TABLE_DTYPE
    wide = dataclasses.replace(p, heur=p.heur._replace(table=p.heur.table.astype(np.int32)))
    from lrta_mav.planner.reach import first_sensing_table

    tab = first_sensing_table(0.25, 1.2, 0.5, p.scenario.effective_lookback, p.kernels)
    assert np.array_equal(p.heur.table, tab.table)
    # the Python engine reads either type: the same search
    a = prepare(p.scenario, "nilrta", engine="python")
    b = dataclasses.replace(a, heur=wide.heur)
    lim = Limits(trials=300)
    assert _signature(a.run(lim)) == _signature(b.run(lim))
