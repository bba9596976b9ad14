"""Option values of the planner commands (``solve``, ``bench``, ``validate``), checked with one-line errors.

argparse's own type errors print the usage and a second line; these options are read as text and
checked here instead, so a bad value is one :class:`~lrta_mav.errors.InputError` line naming the
option and the value (exit 2), like every other bad input.
"""

from __future__ import annotations

import math
import re

from lrta_mav.errors import InputError

_WHOLE = re.compile(r"[+]?[0-9][0-9_]*")


def count(text: str | None, option: str, minimum: int = 1, maximum: int = 10**15) -> int | None:
    """A whole number ``>= minimum`` written with digits (``100000`` or ``100_000``; not ``1e5``)."""
    if text is None:
        return None
    t = str(text).strip()
    if not _WHOLE.fullmatch(t):
        raise InputError(f"must be a whole number written with digits, such as {max(minimum, 100_000)}",
                         field=option, value=text)
    v = int(t.replace("_", ""))
    if not minimum <= v <= maximum:
        raise InputError(f"must be in {minimum}..{maximum:,}", field=option, value=text)
    return v


def number(text: str | None, option: str, low: float, high: float, *, low_open: bool = False,
           unit: str = "") -> float | None:
    """A finite number in ``[low, high]`` (``(low, high]`` with ``low_open``)."""
    if text is None:
        return None
    try:
        v = float(str(text).strip())
    except ValueError:
        raise InputError("must be a number", field=option, value=text) from None
    bad = not math.isfinite(v) or v > high or v < low or (low_open and v == low)
    if bad:
        lo = "(" if low_open else "["
        raise InputError(f"must be in {lo}{low:g}, {high:g}]{(' ' + unit) if unit else ''}", field=option,
                         value=text)
    return v


def choice(text: str | None, option: str, choices: tuple[str, ...]) -> str | None:
    """One of ``choices``."""
    if text is None:
        return None
    if text not in choices:
        raise InputError(f"choose one of {', '.join(choices)}", field=option, value=text)
    return text


def numbers(text: str, option: str, low: float, high: float, *, low_open: bool = False, whole: bool = False,
            unit: str = "") -> list[float]:
    """A comma- (or space-) separated list of numbers, each checked like :func:`number` (or :func:`count`)."""
    parts = [p for p in str(text).replace(",", " ").split() if p]
    if not parts:
        raise InputError("give at least one value", field=option, value=text)
    out: list[float] = []
    for p in parts:
        if whole:
            v = count(p, option, int(low), int(high))
            assert v is not None
            out.append(v)
        else:
            f = number(p, option, low, high, low_open=low_open, unit=unit)
            assert f is not None
            out.append(f)
    return out
