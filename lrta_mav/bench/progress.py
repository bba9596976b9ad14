"""Sweep progress: a one-line bar on a terminal, plain periodic lines otherwise, naming the setting running.

The ETA adds up, setting by setting, the runs left times the mean duration of that setting's
finished runs (settings not started yet use the mean over every finished run), divided by the
number of runs in flight at once: settings differ by orders of magnitude in cost (a 3-target run at
0.65 rad takes milliseconds, an 8-target one at 0.25 rad seconds), so one overall rate misleads.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TextIO


def _clock(seconds: float) -> str:
    s = int(round(max(seconds, 0.0)))
    return f"{s // 3600:d}:{s // 60 % 60:02d}:{s % 60:02d}"


class Progress:
    """Report how far a sweep is.

    Parameters
    ----------
    total : int
        Runs to do in this invocation (resumed ones excluded).
    stream : TextIO
        Where to write (normally ``sys.stderr``).
    tty : bool or None
        Draw a redrawn bar (True) or print plain lines (False); None asks ``stream.isatty()``.
    interval_s : float
        Seconds between plain lines (the bar redraws at most 10 times a second) [s].
    clock : callable
        Monotonic time source [s]; injectable for tests.
    groups : dict of str to int, optional
        Runs to do per setting (names as shown, e.g. ``N3 dpsi0.20 lrta``); enables the per-setting
        ETA and the name of the setting running.
    parallel : int
        Runs in flight at once (worker processes), for the ETA.
    """

    def __init__(self, total: int, stream: TextIO, *, tty: bool | None = None, interval_s: float = 10.0,
                 clock: Callable[[], float] = time.monotonic, groups: dict[str, int] | None = None,
                 parallel: int = 1) -> None:
        self.total = total
        self.done = 0
        self.failed = 0
        self._stream = stream
        self._tty = stream.isatty() if tty is None else tty
        self._interval = interval_s if not self._tty else 0.1
        self._clock = clock
        self._t0 = clock()
        self._last = -1e300
        self._left = dict(groups or {})
        self._spent: dict[str, float] = {}
        self._finished: dict[str, int] = {}
        self._running: dict[str, int] = {}
        self._started: dict[str, float] = {}
        self._parallel = max(1, parallel)

    def start(self, group: str) -> None:
        """A run of ``group`` was handed to a worker."""
        self._running[group] = self._running.get(group, 0) + 1
        self._started.setdefault(group, self._clock())

    def abandon(self, group: str) -> None:
        """A run of ``group`` came back unfinished (its worker died; it will be handed out again)."""
        if self._running.get(group, 0) > 0:
            self._running[group] -= 1

    def eta_s(self) -> float | None:
        """Seconds left (``None`` before anything finished)."""
        n = self.done + self.failed
        if n == 0:
            return None
        if not self._left:
            elapsed = self._clock() - self._t0
            return (self.total - n) * elapsed / n
        runs = sum(self._finished.values())
        if runs == 0:
            return None
        overall = sum(self._spent.values()) / runs
        work = 0.0
        for g, left in self._left.items():
            k = self._finished.get(g, 0)
            work += left * (self._spent[g] / k if k else overall)
        return work / self._parallel

    def running(self) -> str:
        """The setting of the oldest run in flight (and how many other settings are in flight)."""
        live = [g for g, c in self._running.items() if c > 0]
        if not live:
            return ""
        live.sort(key=lambda g: self._started.get(g, 0.0))
        more = f" (+{len(live) - 1} more)" if len(live) > 1 else ""
        return f"running {live[0]}{more}"

    def text(self) -> str:
        """The current status line (no newline)."""
        elapsed = self._clock() - self._t0
        n = self.done + self.failed
        pct = 100.0 * n / self.total if self.total else 100.0
        rate = n / elapsed if elapsed > 0 else 0.0
        eta = self.eta_s()
        eta_text = _clock(eta) if eta is not None else "?"
        fail = f", {self.failed} failed" if self.failed else ""
        run = self.running()
        run = f", {run}" if run else ""
        line = (f"{n}/{self.total} runs ({pct:5.1f} %){fail}, {rate:.2f} runs/s, elapsed {_clock(elapsed)}, "
                f"ETA {eta_text}{run}")
        if self._tty:
            width = 24
            filled = int(width * n / self.total) if self.total else width
            line = f"[{'#' * filled}{'.' * (width - filled)}] " + line
        return line

    def update(self, ok: bool = True, group: str | None = None, duration_s: float | None = None) -> None:
        """Count one finished (``ok``) or failed run (of ``group``, taking ``duration_s``) and report if due."""
        if ok:
            self.done += 1
        else:
            self.failed += 1
        if group is not None:
            if self._running.get(group, 0) > 0:
                self._running[group] -= 1
            if group in self._left:
                self._left[group] = max(0, self._left[group] - 1)
            if duration_s is not None:
                self._spent[group] = self._spent.get(group, 0.0) + duration_s
                self._finished[group] = self._finished.get(group, 0) + 1
        self.tick()

    def tick(self) -> None:
        """Report if the interval has passed (call it while waiting, too)."""
        now = self._clock()
        if now - self._last < self._interval:
            return
        self._last = now
        self._emit()

    def _emit(self) -> None:
        if self._tty:
            self._stream.write("\r\x1b[K" + self.text())
        else:
            self._stream.write(self.text() + "\n")
        self._stream.flush()

    def finish(self) -> None:
        """Final report (ends the bar's line)."""
        self._emit()
        if self._tty:
            self._stream.write("\n")
            self._stream.flush()
