"""Planner scenarios: the frozen input of every search, the scenario-file loader and its ranges.

A scenario holds lengths in the unit of ``turn_radius`` (``R_t`` units when it is 1), ``step`` is
the heading change per primitive ``dpsi`` [rad] and the primitive arc length is
``dS = step * turn_radius``. ``wind`` is the wind velocity divided by the airspeed (East, North;
the direction it blows *to*), dimensionless. The file format, every field's range and the derived
budgets are described in docs/PLANNER.md ("Scenario files"); :data:`RANGES` is their one home.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lrta_mav.docload import read_json, read_yaml
from lrta_mav.errors import InputError

#: Paper default footprint [R_t]: 1.2 along the heading, 0.5 across.
PAPER_FOOTPRINT_LENGTH = 1.2
PAPER_FOOTPRINT_WIDTH = 0.5

#: Most targets a scenario may hold (sets of sensed targets are bit masks; the ordering bound
#: keeps a table of 2**n * n entries).
MAX_TARGETS = 16
#: Largest wind speed over airspeed |w| (beyond it an upwind leg barely makes way).
MAX_WIND = 0.8
#: Most moves a tree may need: the estimated depth of the initial path (nearest-neighbour tour
#: over ``dS``, longer against the wind) must stay below it, and so must ``max_depth``.
MAX_TREE_DEPTH = 20_000


@dataclass(frozen=True)
class Range:
    """The allowed closed interval of one numeric scenario field, with its unit (for messages and docs)."""

    low: float
    high: float
    unit: str

    def text(self) -> str:
        return f"[{self.low:g}, {self.high:g}] {self.unit}".rstrip()


#: Every numeric field's range. Lengths other than ``turn_radius`` are in turn radii (R_t) and are
#: checked after dividing by ``turn_radius``.
RANGES: dict[str, Range] = {
    "turn_radius": Range(1e-6, 1e9, "length units"),
    "step": Range(0.01, math.pi / 2, "rad"),
    "lookback": Range(0, 100, "moves"),
    "max_depth": Range(1, MAX_TREE_DEPTH, "moves"),
    "footprint": Range(1e-3, 100.0, "R_t"),
    "position": Range(-1000.0, 1000.0, "R_t"),
    "heading": Range(-100.0, 100.0, "rad"),
    "wind": Range(0.0, MAX_WIND, "x airspeed"),
}


def default_lookback(step_rad: float) -> int:
    """The default look-back: 2 for ``dpsi < 0.5`` rad, 0 (the full tree) otherwise (the paper's tests)."""
    return 2 if step_rad < 0.5 else 0


@dataclass(frozen=True)
class Footprint:
    """Rectangular sensor footprint centred beneath the vehicle.

    Attributes
    ----------
    length : float
        Extent along the heading [turn-radius units].
    width : float
        Extent across the heading [turn-radius units].
    """

    length: float = PAPER_FOOTPRINT_LENGTH
    width: float = PAPER_FOOTPRINT_WIDTH

    @property
    def reach(self) -> float:
        """``rho``: the farthest a sensed target can be from the vehicle (half-diagonal)."""
        return math.hypot(self.length / 2.0, self.width / 2.0)


@dataclass(frozen=True)
class Pose:
    """Vehicle pose: ``x`` East, ``y`` North [turn-radius units], ``heading`` [rad] clockwise from North.

    In wind the heading is the air heading (where the nose, and the body-fixed footprint, point).
    """

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class Scenario:
    """One planning problem.

    Attributes
    ----------
    targets : tuple of (x, y)
        Target positions, East/North [turn-radius units].
    start : Pose
        Start pose.
    step : float
        ``dpsi`` [rad].
    footprint : Footprint
        Sensor footprint.
    turn_radius : float
        Minimum turn radius ``R_t`` (the unit of all lengths here).
    lookback : int or None
        Look-back ``n``; ``None`` means the default for ``step``.
    max_depth : int or None
        Depth limit ``D``; ``None`` means the depth of the initial feasible path.
    wind : (float, float)
        Wind velocity over airspeed, East and North (the direction it blows to); ``(0, 0)`` is
        still air. The ground drift of one move is ``dS * wind``.
    """

    targets: tuple[tuple[float, float], ...]
    start: Pose
    step: float
    footprint: Footprint = field(default_factory=Footprint)
    turn_radius: float = 1.0
    lookback: int | None = None
    max_depth: int | None = None
    wind: tuple[float, float] = (0.0, 0.0)

    @property
    def ds(self) -> float:
        """Primitive arc length ``dS = step * turn_radius``."""
        return self.step * self.turn_radius

    @property
    def effective_lookback(self) -> int:
        """The look-back in force (explicit, or the default for ``step``)."""
        return default_lookback(self.step) if self.lookback is None else self.lookback

    @property
    def n_targets(self) -> int:
        return len(self.targets)

    @property
    def wind_speed(self) -> float:
        """``|w|``, the wind speed over the airspeed."""
        return math.hypot(self.wind[0], self.wind[1])

    def to_dict(self) -> dict[str, Any]:
        """The scenario-file form (docs/PLANNER.md); ``wind`` only when it is not still air."""
        d: dict[str, Any] = {
            "turn_radius": self.turn_radius,
            "step": self.step,
            "lookback": self.effective_lookback,
            "footprint": {"length": self.footprint.length, "width": self.footprint.width},
            "start": {"x": self.start.x, "y": self.start.y, "heading": self.start.heading},
            "targets": [[x, y] for x, y in self.targets],
        }
        if self.max_depth is not None:
            d["max_depth"] = self.max_depth
        if self.wind != (0.0, 0.0):
            d["wind"] = [self.wind[0], self.wind[1]]
        return d


_KNOWN_KEYS = {"turn_radius", "step", "lookback", "footprint", "start", "targets", "max_depth", "wind"}


class _Shown:
    """A value shown abbreviated in an error message (a 400-digit integer stays one readable line)."""

    def __init__(self, value: Any) -> None:
        self.text = repr(value)

    def __repr__(self) -> str:
        if len(self.text) <= 40:
            return self.text
        return f"{self.text[:16]}...({len(self.text)} characters)"


def _shown(v: Any) -> Any:
    return v if len(repr(v)) <= 40 else _Shown(v)


def _finite(v: Any, path: str, source: str) -> float:
    """``v`` as a float, or an :class:`InputError` (not a number, too large for a float, NaN or infinite)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError("must be a number", source=source, field=path, value=_shown(v))
    if isinstance(v, int) and abs(v) > 10**15:
        raise InputError("is out of range", source=source, field=path, value=_shown(v))
    f = float(v)
    if not math.isfinite(f):
        raise InputError("must be a finite number", source=source, field=path, value=v)
    return f


def _in_range(f: float, rng: Range, path: str, source: str, value: Any, scale: float = 1.0) -> float:
    if not (rng.low <= f / scale <= rng.high):
        extra = "" if scale == 1.0 else " (after dividing by turn_radius)"
        raise InputError(f"must be in {rng.text()}{extra}", source=source, field=path, value=_shown(value))
    return f


def _num(d: Mapping[str, Any], key: str, path: str, source: str, rng: Range, *, default: float | None = None,
         scale: float = 1.0, positive: bool = False) -> float:
    if key not in d:
        if default is not None:
            return default
        raise InputError("missing field", source=source, field=path)
    v = d[key]
    f = _finite(v, path, source)
    if positive and f <= 0:
        raise InputError("must be positive", source=source, field=path, value=v)
    return _in_range(f, rng, path, source, v, scale)


def _int(d: Mapping[str, Any], key: str, path: str, source: str, rng: Range) -> int | None:
    if key not in d or d[key] is None:
        return None
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, int):
        raise InputError("must be an integer", source=source, field=path, value=_shown(v))
    if not (rng.low <= v <= rng.high):
        raise InputError(f"must be in {rng.text()}", source=source, field=path, value=_shown(v))
    return v


def _mapping(d: Mapping[str, Any], key: str, source: str) -> Mapping[str, Any]:
    v = d.get(key)
    if not isinstance(v, Mapping):
        if key not in d:
            raise InputError("missing field", source=source, field=key)
        raise InputError("must be a mapping", source=source, field=key, value=_shown(v))
    return v


def estimated_depth(scenario: Scenario) -> int:
    """A cheap estimate of the initial path's depth [moves]: the nearest-neighbour tour from the start.

    The tour's length (less the footprint reach per leg) over ``dS``, divided by ``1 - |w|`` in wind
    (the slowest ground speed). Used to refuse scenarios whose tree would be absurdly deep before
    any work starts (:func:`check_budget`).
    """
    rho = scenario.footprint.reach
    x, y = scenario.start.x, scenario.start.y
    left = list(scenario.targets)
    length = 0.0
    while left:
        k = min(range(len(left)), key=lambda i: math.hypot(left[i][0] - x, left[i][1] - y))
        tx, ty = left.pop(k)
        length += max(0.0, math.hypot(tx - x, ty - y) - rho)
        x, y = tx, ty
    return int(math.ceil(length / scenario.ds / (1.0 - scenario.wind_speed)))


def check_budget(scenario: Scenario, source: str = "<scenario>") -> None:
    """Refuse a scenario whose tree would need more than :data:`MAX_TREE_DEPTH` moves.

    Raises
    ------
    InputError
        Naming the estimated depth, the budget and what to change.
    """
    est = estimated_depth(scenario)
    if est > MAX_TREE_DEPTH:
        raise InputError(
            f"the targets need about {est:,} moves of {scenario.ds:.6g} (step {scenario.step:.6g} rad x "
            f"turn radius), more than the planner's budget of {MAX_TREE_DEPTH:,} moves: use a larger step, "
            f"a larger turn radius unit, or targets closer together", source=source, field="targets")
    if scenario.max_depth is not None and scenario.max_depth > MAX_TREE_DEPTH:
        raise InputError(f"must be in {RANGES['max_depth'].text()}", source=source, field="max_depth",
                         value=scenario.max_depth)


def scenario_from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a scenario-file mapping and build a :class:`Scenario`.

    Every numeric field is checked against its range in :data:`RANGES` before anything else is
    done, and the estimated tree depth against :data:`MAX_TREE_DEPTH` (:func:`check_budget`).

    Raises
    ------
    InputError
        Naming the field and value: unknown or missing fields, wrong types, NaN, infinite or
        out-of-range numbers, no targets or too many, a tree too deep for the budget.
    """
    if not isinstance(data, Mapping):
        raise InputError("a scenario must be a mapping of fields", source=source, value=type(data).__name__)
    unknown = sorted(set(map(str, data)) - _KNOWN_KEYS)
    if unknown:
        raise InputError("unknown field", source=source, field=unknown[0])
    turn_radius = _num(data, "turn_radius", "turn_radius", source, RANGES["turn_radius"], default=1.0,
                       positive=True)
    step = _num(data, "step", "step", source, RANGES["step"])
    lookback = _int(data, "lookback", "lookback", source, RANGES["lookback"])
    max_depth = _int(data, "max_depth", "max_depth", source, RANGES["max_depth"])
    r = turn_radius
    if "footprint" in data:
        fp = _mapping(data, "footprint", source)
        extra = sorted(set(map(str, fp)) - {"length", "width"})
        if extra:
            raise InputError("unknown field", source=source, field=f"footprint.{extra[0]}")
        footprint = Footprint(_num(fp, "length", "footprint.length", source, RANGES["footprint"], scale=r,
                                   positive=True),
                              _num(fp, "width", "footprint.width", source, RANGES["footprint"], scale=r,
                                   positive=True))
    else:
        footprint = Footprint(PAPER_FOOTPRINT_LENGTH * turn_radius, PAPER_FOOTPRINT_WIDTH * turn_radius)
    st = _mapping(data, "start", source)
    extra = sorted(set(map(str, st)) - {"x", "y", "heading"})
    if extra:
        raise InputError("unknown field", source=source, field=f"start.{extra[0]}")
    start = Pose(_num(st, "x", "start.x", source, RANGES["position"], scale=r),
                 _num(st, "y", "start.y", source, RANGES["position"], scale=r),
                 _num(st, "heading", "start.heading", source, RANGES["heading"]))
    wind = (0.0, 0.0)
    if "wind" in data:
        raw_w = data["wind"]
        if not isinstance(raw_w, (list, tuple)) or len(raw_w) != 2:
            raise InputError("must be [w_east, w_north] (wind velocity over airspeed)", source=source,
                             field="wind", value=_shown(raw_w))
        we = _finite(raw_w[0], "wind[0]", source)
        wn = _finite(raw_w[1], "wind[1]", source)
        if math.hypot(we, wn) > MAX_WIND:
            raise InputError(f"wind speed over airspeed |w| must be in {RANGES['wind'].text()}", source=source,
                             field="wind", value=[we, wn])
        wind = (we, wn)
    if "targets" not in data:
        raise InputError("missing field", source=source, field="targets")
    raw = data["targets"]
    if not isinstance(raw, list) or not raw:
        raise InputError("must be a non-empty list of [x, y] pairs", source=source, field="targets",
                         value=_shown(raw))
    if len(raw) > MAX_TARGETS:
        raise InputError(f"at most {MAX_TARGETS} targets are supported", source=source, field="targets",
                         value=len(raw))
    targets = []
    for i, t in enumerate(raw):
        pair = [t.get("x"), t.get("y")] if isinstance(t, Mapping) else t
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise InputError("a target must be [x, y]", source=source, field=f"targets[{i}]", value=_shown(t))
        xy = [_in_range(_finite(v, f"targets[{i}][{j}]", source), RANGES["position"], f"targets[{i}][{j}]",
                        source, v, scale=r) for j, v in enumerate(pair)]
        targets.append((xy[0], xy[1]))
    scenario = Scenario(targets=tuple(targets), start=start, step=step, footprint=footprint,
                        turn_radius=turn_radius, lookback=lookback, max_depth=max_depth, wind=wind)
    check_budget(scenario, source)
    return scenario


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario file (YAML or JSON) and validate it.

    Raises
    ------
    InputError
        The file cannot be read or parsed, or a field is bad (see :func:`scenario_from_dict`).
    """
    p = Path(path)
    data = read_json(p) if p.suffix.lower() == ".json" else read_yaml(p)
    return scenario_from_dict(data, source=str(path))
