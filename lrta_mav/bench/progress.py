"""Sweep progress: a one-line bar with an ETA on a terminal, plain periodic lines otherwise."""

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
    """

    def __init__(self, total: int, stream: TextIO, *, tty: bool | None = None, interval_s: float = 10.0,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.total = total
        self.done = 0
        self.failed = 0
        self._stream = stream
        self._tty = stream.isatty() if tty is None else tty
        self._interval = interval_s if not self._tty else 0.1
        self._clock = clock
        self._t0 = clock()
        self._last = -1e300

    def text(self) -> str:
        """The current status line (no newline)."""
        elapsed = self._clock() - self._t0
        n = self.done + self.failed
        pct = 100.0 * n / self.total if self.total else 100.0
        rate = n / elapsed if elapsed > 0 else 0.0
        eta = (self.total - n) / rate if rate > 0 else float("nan")
        eta_text = _clock(eta) if eta == eta else "?"
        fail = f", {self.failed} failed" if self.failed else ""
        line = (f"{n}/{self.total} runs ({pct:5.1f} %){fail}, {rate:.2f} runs/s, elapsed {_clock(elapsed)}, "
                f"ETA {eta_text}")
        if self._tty:
            width = 24
            filled = int(width * n / self.total) if self.total else width
            line = f"[{'#' * filled}{'.' * (width - filled)}] " + line
        return line

    def update(self, ok: bool = True) -> None:
        """Count one finished (``ok``) or failed run and report if it is time to."""
        if ok:
            self.done += 1
        else:
            self.failed += 1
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
