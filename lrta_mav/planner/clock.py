"""The search's clock and limits: when to stop, and how much work to hand a compiled kernel per call."""

from __future__ import annotations

import dataclasses

from lrta_mav.planner.result import (
    STATUS_CALLBACK,
    STATUS_DEADLINE,
    STATUS_NODE_VISITS,
    STATUS_TIME,
    STATUS_TRIALS,
    Limits,
)

#: Aim of one compiled call's duration [s]: the clock and the stop callback are read between calls.
CALL_S = 0.02
#: Node visits of the first compiled call, and the smallest and largest later ones.
FIRST_CHUNK = 20_000
MIN_CHUNK = 2_000
MAX_CHUNK = 2_000_000


class SearchClock:
    """The limits of one search, read on ``limits.clock`` from ``t0`` (the search's start).

    Parameters
    ----------
    limits : Limits
        Time, deadline, node-visit, trial and callback stops.
    t0 : float
        The search's start on ``limits.clock`` [s].
    """

    def __init__(self, limits: Limits, t0: float) -> None:
        self.limits = limits
        self.t0 = t0
        self._rate = 0.0  # node visits per second, measured on the calls so far
        self._last_t = t0
        self._last_v = 0

    def after(self, visits: int, trials: int) -> SearchClock:
        """The clock for work that follows ``visits`` node visits and ``trials`` trials of this search.

        The same clock when only time (or the callback) stops the search; else one on the visit and
        trial limits that work leaves, with the same ``t0``.
        """
        lim = self.limits
        if lim.node_visits is None and lim.trials is None:
            return self
        left = dataclasses.replace(lim, node_visits=None if lim.node_visits is None else lim.node_visits - visits,
                                   trials=None if lim.trials is None else lim.trials - trials)
        return SearchClock(left, self.t0)

    def now(self) -> float:
        return self.limits.clock()

    def elapsed(self) -> float:
        """Seconds since the search started."""
        return self.limits.clock() - self.t0

    def exceeded(self, visits: int, trials: int) -> str | None:
        """The status of the first limit reached, or ``None``."""
        lim = self.limits
        if lim.time_s is not None or lim.deadline is not None:
            now = lim.clock()
            if lim.time_s is not None and now - self.t0 >= lim.time_s:
                return STATUS_TIME
            if lim.deadline is not None and now >= lim.deadline:
                return STATUS_DEADLINE
        if lim.node_visits is not None and visits >= lim.node_visits:
            return STATUS_NODE_VISITS
        if lim.trials is not None and trials >= lim.trials:
            return STATUS_TRIALS
        if lim.stop is not None and lim.stop():
            return STATUS_CALLBACK
        return None

    def chunk(self, visits: int) -> int:
        """Node visits for the next compiled call: about :data:`CALL_S` of work at the rate measured so far.

        Never more than the node-visit limit leaves (so the visit count stops exactly where a
        plain-Python search, which checks before every trial, stops).
        """
        now = self.limits.clock()
        dt = now - self._last_t
        dv = visits - self._last_v
        if dv > 0 and dt > 0:
            rate = dv / dt
            self._rate = rate if self._rate == 0.0 else 0.5 * (self._rate + rate)
        self._last_t = now
        self._last_v = visits
        n = FIRST_CHUNK if self._rate == 0.0 else int(min(MAX_CHUNK, max(MIN_CHUNK, self._rate * CALL_S)))
        lim = self.limits
        if lim.node_visits is not None:
            n = max(1, min(n, lim.node_visits - visits))
        return n
