"""Planner scenarios: the frozen input of every search, and the scenario-file loader.

A scenario holds lengths in the unit of ``turn_radius`` (``R_t`` units when it is 1, metres when
the mission layer passes metres), ``step`` is the heading change per primitive ``dpsi`` [rad] and
the primitive arc length is ``dS = step * turn_radius``. See the planner contract (PLANNER.md,
"Scenario and result files").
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


def default_lookback(step_rad: float) -> int:
    """PLANNER.md default look-back: 2 for ``dpsi < 0.5`` rad, 0 (the full tree) otherwise."""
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
    """Vehicle pose: ``x`` East, ``y`` North [turn-radius units], ``heading`` [rad] clockwise from North."""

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
        ``dpsi`` [rad], in (0, pi/2].
    footprint : Footprint
        Sensor footprint.
    turn_radius : float
        Minimum turn radius ``R_t`` (the unit of all lengths here).
    lookback : int or None
        Look-back ``n``; ``None`` means the default for ``step``.
    max_depth : int or None
        Depth limit ``D``; ``None`` means the depth of the initial feasible path.
    """

    targets: tuple[tuple[float, float], ...]
    start: Pose
    step: float
    footprint: Footprint = field(default_factory=Footprint)
    turn_radius: float = 1.0
    lookback: int | None = None
    max_depth: int | None = None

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

    def to_dict(self) -> dict[str, Any]:
        """The scenario-file form (PLANNER.md)."""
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
        return d


_KNOWN_KEYS = {"turn_radius", "step", "lookback", "footprint", "start", "targets", "max_depth"}


def _num(d: Mapping[str, Any], key: str, path: str, source: str, *, default: float | None = None,
         positive: bool = False) -> float:
    if key not in d:
        if default is not None:
            return default
        raise InputError("missing field", source=source, field=path)
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError("must be a number", source=source, field=path, value=v)
    f = float(v)
    if not math.isfinite(f):
        raise InputError("must be a finite number", source=source, field=path, value=v)
    if positive and f <= 0:
        raise InputError("must be positive", source=source, field=path, value=v)
    return f


def _int(d: Mapping[str, Any], key: str, path: str, source: str, minimum: int) -> int | None:
    if key not in d or d[key] is None:
        return None
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, int):
        raise InputError("must be an integer", source=source, field=path, value=v)
    if v < minimum:
        raise InputError(f"must be >= {minimum}", source=source, field=path, value=v)
    return v


def _mapping(d: Mapping[str, Any], key: str, source: str) -> Mapping[str, Any]:
    v = d.get(key)
    if not isinstance(v, Mapping):
        if key not in d:
            raise InputError("missing field", source=source, field=key)
        raise InputError("must be a mapping", source=source, field=key, value=v)
    return v


def scenario_from_dict(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a scenario-file mapping and build a :class:`Scenario`.

    Raises
    ------
    InputError
        Naming the field and value: unknown or missing fields, wrong types, NaN or infinite
        numbers, non-positive sizes, no targets, ``step`` outside (0, pi/2].
    """
    if not isinstance(data, Mapping):
        raise InputError("a scenario must be a mapping of fields", source=source, value=type(data).__name__)
    unknown = sorted(set(map(str, data)) - _KNOWN_KEYS)
    if unknown:
        raise InputError("unknown field", source=source, field=unknown[0])
    turn_radius = _num(data, "turn_radius", "turn_radius", source, default=1.0, positive=True)
    step = _num(data, "step", "step", source)
    if not (0.0 < step <= math.pi / 2):
        raise InputError("step (dpsi, radians) must be in (0, pi/2]", source=source, field="step", value=step)
    lookback = _int(data, "lookback", "lookback", source, 0)
    max_depth = _int(data, "max_depth", "max_depth", source, 1)
    if "footprint" in data:
        fp = _mapping(data, "footprint", source)
        extra = sorted(set(map(str, fp)) - {"length", "width"})
        if extra:
            raise InputError("unknown field", source=source, field=f"footprint.{extra[0]}")
        footprint = Footprint(_num(fp, "length", "footprint.length", source, positive=True),
                              _num(fp, "width", "footprint.width", source, positive=True))
    else:
        footprint = Footprint(PAPER_FOOTPRINT_LENGTH * turn_radius, PAPER_FOOTPRINT_WIDTH * turn_radius)
    st = _mapping(data, "start", source)
    extra = sorted(set(map(str, st)) - {"x", "y", "heading"})
    if extra:
        raise InputError("unknown field", source=source, field=f"start.{extra[0]}")
    start = Pose(_num(st, "x", "start.x", source), _num(st, "y", "start.y", source),
                 _num(st, "heading", "start.heading", source))
    if "targets" not in data:
        raise InputError("missing field", source=source, field="targets")
    raw = data["targets"]
    if not isinstance(raw, list) or not raw:
        raise InputError("must be a non-empty list of [x, y] pairs", source=source, field="targets", value=raw)
    if len(raw) > 16:
        raise InputError("at most 16 targets are supported", source=source, field="targets", value=len(raw))
    targets = []
    for i, t in enumerate(raw):
        if isinstance(t, Mapping):
            pair = [t.get("x"), t.get("y")]
        else:
            pair = t
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise InputError("a target must be [x, y]", source=source, field=f"targets[{i}]", value=t)
        xy = []
        for j, v in enumerate(pair):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
                raise InputError("must be a finite number", source=source, field=f"targets[{i}][{j}]", value=v)
            xy.append(float(v))
        targets.append((xy[0], xy[1]))
    return Scenario(targets=tuple(targets), start=start, step=step, footprint=footprint,
                    turn_radius=turn_radius, lookback=lookback, max_depth=max_depth)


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
