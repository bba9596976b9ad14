"""The search clock's share of the limits for work that follows other work (NILRTA*'s seeds)."""

from __future__ import annotations

from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.result import STATUS_NODE_VISITS, STATUS_TRIALS, Limits


def test_after_leaves_what_the_work_so_far_did_not_use():
    t = [5.0]
    clock = SearchClock(Limits(node_visits=1000, trials=50, time_s=9.0, clock=lambda: t[0]), t0=5.0)
    later = clock.after(400, 20)
    assert later is not clock
    assert (later.limits.node_visits, later.limits.trials, later.limits.time_s, later.t0) == (600, 30, 9.0, 5.0)
    assert later.exceeded(599, 29) is None
    assert later.exceeded(600, 0) == STATUS_NODE_VISITS
    assert later.exceeded(0, 30) == STATUS_TRIALS
    only_visits = SearchClock(Limits(node_visits=10), t0=0.0).after(4, 7)
    assert (only_visits.limits.node_visits, only_visits.limits.trials) == (6, None)


def test_after_keeps_the_clock_when_only_time_stops_the_search():
    clock = SearchClock(Limits(time_s=2.0), t0=0.0)
    assert clock.after(10_000, 300) is clock
