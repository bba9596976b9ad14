"""Progress: a redrawn bar with an ETA on a terminal, plain periodic lines otherwise."""

from __future__ import annotations

import io

from lrta_mav.bench.progress import Progress


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_plain_lines_are_periodic_and_carry_an_eta() -> None:
    clock = FakeClock()
    out = io.StringIO()
    p = Progress(10, out, tty=False, interval_s=5.0, clock=clock)
    for _ in range(4):
        clock.t += 1.0
        p.update()
    lines = out.getvalue().splitlines()
    assert len(lines) == 1  # first update prints, the next three are within 5 s
    clock.t += 5.0
    p.update()
    lines = out.getvalue().splitlines()
    assert len(lines) == 2
    # 5 runs in 9 s -> 5 left at 0.556 runs/s -> 9 s
    assert "5/10 runs" in lines[-1] and "ETA 0:00:09" in lines[-1]
    assert "\r" not in out.getvalue()


def test_tty_bar_redraws_in_place() -> None:
    clock = FakeClock()
    out = io.StringIO()
    p = Progress(4, out, tty=True, clock=clock)
    for _ in range(4):
        clock.t += 1.0
        p.update()
    p.finish()
    text = out.getvalue()
    assert text.count("\r") >= 4
    assert "[" + "#" * 24 + "]" in text and text.endswith("\n")
    assert "4/4 runs" in text


def test_failures_are_counted() -> None:
    out = io.StringIO()
    p = Progress(3, out, tty=False, interval_s=0.0, clock=FakeClock())
    p.update(ok=False)
    assert "1 failed" in out.getvalue()
