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


def test_eta_uses_each_settings_own_rate_and_the_line_names_the_setting() -> None:
    clock = FakeClock()
    out = io.StringIO()
    p = Progress(6, out, tty=False, interval_s=0.0, clock=clock, groups={"N3 fast": 4, "N8 slow": 2}, parallel=1)
    p.start("N3 fast")
    clock.t += 0.1
    p.update(group="N3 fast", duration_s=0.1)
    p.start("N8 slow")
    clock.t += 10.0
    p.update(group="N8 slow", duration_s=10.0)
    # left: 3 fast runs at 0.1 s and 1 slow run at 10 s = 10.3 s (one overall rate would say 20.2 s)
    assert p.eta_s() == 3 * 0.1 + 10.0
    p.start("N3 fast")
    assert "running N3 fast" in p.text() and "ETA 0:00:10" in p.text()
    p.start("N8 slow")
    assert "(+1 more)" in p.text()


def test_settings_not_started_use_the_overall_mean() -> None:
    clock = FakeClock()
    p = Progress(3, io.StringIO(), tty=False, clock=clock, groups={"a": 1, "b": 2}, parallel=2)
    p.start("a")
    clock.t += 4.0
    p.update(group="a", duration_s=4.0)
    assert p.eta_s() == 2 * 4.0 / 2
