"""Dubins paths: the shortest curvature-bounded paths between two poses (six words, sampling).

Used by the validation (``lrta-mav validate``) to compare the discrete-step tree with a
continuous brute-force search, as the paper's Figure 10 does.

Frame: the project's planner frame, ``x`` East, ``y`` North, heading ``psi`` clockwise from
North [rad]; ``L`` is a left (counter-clockwise, ``psi`` decreasing) turn, ``R`` a right turn.
Internally the formulas work in the usual mathematical frame, ``theta = pi/2 - psi``
counter-clockwise from East, where they are written in the literature (Shkel & Lumelsky 2001,
"Classification of the Dubins set"). All six words are computed by one vectorised function,
:func:`word_segments`, so that the scalar path objects and the array search share one set of
formulas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

#: The six Dubins words, in the order :func:`word_segments` indexes them.
WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")

_TWO_PI = 2.0 * math.pi
#: Rounding slack of the closed forms: a segment within this of zero (or of a full turn) is a
#: degenerate zero-length segment, and a square or cosine this far outside its range is on the edge.
_SLACK = 1e-10
#: A straight shorter than this (in turn radii) between two same-direction arcs is merged away.
_MERGE = 1e-6


def _mod2pi(a: np.ndarray) -> np.ndarray:
    # An angle a rounding error below zero must be 0, not a full circle.
    r = np.mod(a, _TWO_PI)
    return np.where(r > _TWO_PI - _SLACK, 0.0, r)


def _sqrt_edge(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.where((x < 0.0) & (x > -_SLACK), 0.0, x))


def _acos_edge(c: np.ndarray) -> np.ndarray:
    return np.arccos(np.where(np.abs(c) <= 1.0 + _SLACK, np.clip(c, -1.0, 1.0), np.nan))


def word_segments(word: str, alpha: ArrayLike, beta: ArrayLike, d: ArrayLike
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normalised segment lengths ``(t, p, q)`` of one Dubins word (vectorised).

    Parameters
    ----------
    word : str
        One of :data:`WORDS`.
    alpha, beta : array_like
        Start and end headings in the normalised frame (the mathematical frame rotated so the
        goal lies on the positive x axis) [rad].
    d : array_like
        Distance between the two positions divided by the turn radius [-].

    Returns
    -------
    t, p, q : numpy.ndarray
        Segment lengths in turn-radius units (arc angles [rad] for turns, length / radius for a
        straight); NaN where the word has no solution.

    Raises
    ------
    ValueError
        ``word`` is not one of the six.
    """
    a = np.asarray(alpha, dtype=np.float64)
    b = np.asarray(beta, dtype=np.float64)
    dd = np.asarray(d, dtype=np.float64)
    sa, sb, ca, cb = np.sin(a), np.sin(b), np.cos(a), np.cos(b)
    c_ab = np.cos(a - b)
    with np.errstate(invalid="ignore"):
        if word == "LSL":
            p_sq = 2.0 + dd * dd - 2.0 * c_ab + 2.0 * dd * (sa - sb)
            tmp = np.arctan2(cb - ca, dd + sa - sb)
            t = _mod2pi(tmp - a)
            p = _sqrt_edge(p_sq)
            q = _mod2pi(b - tmp)
        elif word == "RSR":
            p_sq = 2.0 + dd * dd - 2.0 * c_ab + 2.0 * dd * (sb - sa)
            tmp = np.arctan2(ca - cb, dd - sa + sb)
            t = _mod2pi(a - tmp)
            p = _sqrt_edge(p_sq)
            q = _mod2pi(tmp - b)
        elif word == "LSR":
            p_sq = -2.0 + dd * dd + 2.0 * c_ab + 2.0 * dd * (sa + sb)
            p = _sqrt_edge(p_sq)
            tmp = np.arctan2(-ca - cb, dd + sa + sb) - np.arctan2(-2.0, p)
            t = _mod2pi(tmp - a)
            q = _mod2pi(tmp - b)
        elif word == "RSL":
            p_sq = -2.0 + dd * dd + 2.0 * c_ab - 2.0 * dd * (sa + sb)
            p = _sqrt_edge(p_sq)
            tmp = np.arctan2(ca + cb, dd - sa - sb) - np.arctan2(2.0, p)
            t = _mod2pi(a - tmp)
            q = _mod2pi(b - tmp)
        elif word == "RLR":
            c = (6.0 - dd * dd + 2.0 * c_ab + 2.0 * dd * (sa - sb)) / 8.0
            p = _mod2pi(_TWO_PI - _acos_edge(c))
            t = _mod2pi(a - np.arctan2(ca - cb, dd - sa + sb) + 0.5 * p)
            q = _mod2pi(a - b - t + p)
        elif word == "LRL":
            c = (6.0 - dd * dd + 2.0 * c_ab + 2.0 * dd * (sb - sa)) / 8.0
            p = _mod2pi(_TWO_PI - _acos_edge(c))
            t = _mod2pi(-a - np.arctan2(ca - cb, dd + sa - sb) + 0.5 * p)
            q = _mod2pi(b - a - t + p)
        else:
            raise ValueError(f"unknown Dubins word {word!r}; expected one of {', '.join(WORDS)}")
    if word in ("LSL", "RSR"):
        # When the straight vanishes (both poses on one turning circle) its direction is atan2 of two
        # rounding errors and t, q are garbage, though their sum is not: t + q = b - a (LSL) or a - b
        # (RSR). p_sq's rounding error of 1e-16 makes p up to 1e-8, hence the wider threshold; merging
        # moves the end by at most _MERGE * turn_radius.
        merge = np.isfinite(p) & (p < _MERGE)
        total = _mod2pi(b - a) if word == "LSL" else _mod2pi(a - b)
        t = np.where(merge, total, t)
        p = np.where(merge, 0.0, p)
        q = np.where(merge, 0.0, q)
    bad = ~np.isfinite(p)
    t = np.where(bad, np.nan, t)
    q = np.where(bad, np.nan, q)
    return t, p, q


def _normalise(x0: ArrayLike, y0: ArrayLike, psi0: ArrayLike, x1: ArrayLike, y1: ArrayLike,
               psi1: ArrayLike, turn_radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``alpha, beta, d`` of the normalised problem from planner-frame poses."""
    dx = np.asarray(x1, dtype=np.float64) - np.asarray(x0, dtype=np.float64)
    dy = np.asarray(y1, dtype=np.float64) - np.asarray(y0, dtype=np.float64)
    d = np.hypot(dx, dy) / turn_radius
    phi = np.arctan2(dy, dx)
    th0 = 0.5 * math.pi - np.asarray(psi0, dtype=np.float64)
    th1 = 0.5 * math.pi - np.asarray(psi1, dtype=np.float64)
    return _mod2pi(th0 - phi), _mod2pi(th1 - phi), d


def shortest_lengths(x0: ArrayLike, y0: ArrayLike, psi0: ArrayLike, x1: ArrayLike, y1: ArrayLike,
                     psi1: ArrayLike, turn_radius: float = 1.0) -> np.ndarray:
    """Length of the shortest Dubins path between pose arrays (broadcast, vectorised).

    Parameters
    ----------
    x0, y0, psi0 : array_like
        Start poses: East, North [length units], heading clockwise from North [rad].
    x1, y1, psi1 : array_like
        End poses, same units.
    turn_radius : float
        Minimum turn radius [length units], > 0.

    Returns
    -------
    numpy.ndarray
        Shortest path lengths [length units], broadcast shape of the inputs.
    """
    alpha, beta, d = _normalise(x0, y0, psi0, x1, y1, psi1, turn_radius)
    best = np.full(np.broadcast(alpha, beta, d).shape, np.inf)
    for w in WORDS:
        t, p, q = word_segments(w, alpha, beta, d)
        total = t + p + q
        best = np.where(np.isfinite(total) & (total < best), total, best)
    return best * turn_radius


@dataclass(frozen=True)
class DubinsPath:
    """One Dubins path: a start pose, a word and its three segment lengths.

    Attributes
    ----------
    start : tuple of float
        ``(x, y, psi)``: East, North [length units], heading clockwise from North [rad].
    word : str
        One of :data:`WORDS`.
    segments : tuple of float
        Segment lengths in turn-radius units (arc angle [rad] of a turn, length / radius of a
        straight).
    turn_radius : float
        Turn radius [length units].
    """

    start: tuple[float, float, float]
    word: str
    segments: tuple[float, float, float]
    turn_radius: float

    @property
    def length(self) -> float:
        """Total path length [length units]."""
        return float(sum(self.segments)) * self.turn_radius

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """Pose ``(x, y, psi)`` after arc length ``s`` [length units] from the start (clamped)."""
        r = self.turn_radius
        x, y, psi = self.start
        th = 0.5 * math.pi - psi
        remaining = min(max(s, 0.0), self.length) / r
        for letter, seg in zip(self.word, self.segments, strict=True):
            u = min(seg, remaining)
            x, y, th = _advance(x, y, th, letter, u, r)
            remaining -= u
            if remaining <= 0.0:
                break
        return x, y, 0.5 * math.pi - th

    @property
    def end(self) -> tuple[float, float, float]:
        """Pose at the end of the path (heading as ``0.5 pi - theta``, not wrapped)."""
        return self.pose_at(self.length)

    def sample(self, spacing: float) -> np.ndarray:
        """Poses every ``spacing`` of arc length, the end included.

        Parameters
        ----------
        spacing : float
            Arc length between samples [length units], > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            ``x, y, psi`` rows from the start to the end.
        """
        if spacing <= 0:
            raise ValueError(f"spacing must be positive (got {spacing!r})")
        n = max(1, math.ceil(self.length / spacing))
        return np.array([self.pose_at(self.length * i / n) for i in range(n + 1)])


def _advance(x: float, y: float, th: float, letter: str, u: float, r: float) -> tuple[float, float, float]:
    """Move along one segment by ``u`` (turn-radius units) in the mathematical frame."""
    if letter == "S":
        return x + u * r * math.cos(th), y + u * r * math.sin(th), th
    if letter == "L":
        th1 = th + u
        return x + r * (math.sin(th1) - math.sin(th)), y - r * (math.cos(th1) - math.cos(th)), th1
    th1 = th - u
    return x - r * (math.sin(th1) - math.sin(th)), y + r * (math.cos(th1) - math.cos(th)), th1


def dubins_word(start: tuple[float, float, float], end: tuple[float, float, float], word: str,
                turn_radius: float = 1.0) -> DubinsPath | None:
    """The path of one word from ``start`` to ``end``, or None when the word has no solution.

    Parameters
    ----------
    start, end : tuple of float
        ``(x, y, psi)`` poses, planner frame [length units, rad clockwise from North].
    word : str
        One of :data:`WORDS`.
    turn_radius : float
        Turn radius [length units], > 0.
    """
    if turn_radius <= 0:
        raise ValueError(f"turn_radius must be positive (got {turn_radius!r})")
    alpha, beta, d = _normalise(start[0], start[1], start[2], end[0], end[1], end[2], turn_radius)
    t, p, q = word_segments(word, alpha, beta, d)
    if not (np.isfinite(t) and np.isfinite(p) and np.isfinite(q)):
        return None
    return DubinsPath(start=(float(start[0]), float(start[1]), float(start[2])), word=word,
                      segments=(float(t), float(p), float(q)), turn_radius=turn_radius)


def all_words(start: tuple[float, float, float], end: tuple[float, float, float],
              turn_radius: float = 1.0) -> list[DubinsPath]:
    """Every word with a solution between two poses, shortest first."""
    paths = [p for w in WORDS if (p := dubins_word(start, end, w, turn_radius)) is not None]
    return sorted(paths, key=lambda p: p.length)


def shortest_path(start: tuple[float, float, float], end: tuple[float, float, float],
                  turn_radius: float = 1.0) -> DubinsPath:
    """The shortest Dubins path between two poses (planner frame).

    Raises
    ------
    ValueError
        ``turn_radius`` is not positive.
    """
    paths = all_words(start, end, turn_radius)
    if not paths:  # pragma: no cover - LSL/RSR always exist for d > 0 or equal poses
        raise ValueError("no Dubins word connects the poses")
    return paths[0]
