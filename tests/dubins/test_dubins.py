"""Dubins paths against two independent references: OMPL's DubinsStateSpace and numerical integration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.dubins import WORDS, all_words, dubins_word, shortest_lengths, shortest_path, word_segments


def _random_pairs(seed: int, n: int, span: float = 3.0) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        a = (*rng.uniform(-span, span, 2), rng.uniform(0, 2 * math.pi))
        b = (*rng.uniform(-span, span, 2), rng.uniform(0, 2 * math.pi))
        out.append((tuple(map(float, a)), tuple(map(float, b))))
    return out


def _integrate(start: tuple[float, float, float], word: str, segments: tuple[float, ...], r: float,
               n: int = 400) -> tuple[float, float, float]:
    """RK4 of the planner-frame kinematics x' = sin psi, y' = cos psi, psi' = -1/r (L), 0 (S), +1/r (R)."""
    x, y, psi = start
    for letter, seg in zip(word, segments, strict=True):
        k = {"L": -1.0 / r, "S": 0.0, "R": 1.0 / r}[letter]
        h = seg * r / n

        def f(p: float, k: float = k) -> tuple[float, float, float]:
            return math.sin(p), math.cos(p), k

        for _ in range(n):
            a = f(psi)
            b = f(psi + 0.5 * h * a[2])
            c = f(psi + 0.5 * h * b[2])
            d = f(psi + h * c[2])
            x += h / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0])
            y += h / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
            psi += h / 6 * (a[2] + 2 * b[2] + 2 * c[2] + d[2])
    return x, y, psi


def _angle_diff(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


def test_shortest_length_matches_ompl() -> None:
    try:
        from ompl import base as ob
    except ImportError as exc:  # pragma: no cover - reported, never silently passed
        pytest.skip(f"OMPL's Python wheel does not import here ({exc}); the integration test still runs")
    for r in (1.0, 0.7):
        space = ob.DubinsStateSpace(r)
        s0, s1 = space.allocState(), space.allocState()
        for a, b in _random_pairs(3, 400):
            # OMPL works in the mathematical frame: yaw counter-clockwise from East.
            s0.setX(a[0]), s0.setY(a[1]), s0.setYaw(math.pi / 2 - a[2])
            s1.setX(b[0]), s1.setY(b[1]), s1.setYaw(math.pi / 2 - b[2])
            assert float(shortest_lengths(*a, *b, r)) == pytest.approx(space.distance(s0, s1), abs=1e-9)


def test_every_word_reaches_its_goal_under_numerical_integration() -> None:
    count = 0
    for a, b in _random_pairs(5, 60):
        for p in all_words(a, b, 1.3):
            x, y, psi = _integrate(a, p.word, p.segments, 1.3)
            assert math.hypot(x - b[0], y - b[1]) < 1e-6
            assert _angle_diff(psi, b[2]) < 1e-6
            ex, ey, epsi = p.end  # the closed-form sampler agrees too
            assert math.hypot(ex - b[0], ey - b[1]) < 1e-9 and _angle_diff(epsi, b[2]) < 1e-9
            count += 1
    assert count > 200  # most pairs have four to six solutions


def test_simple_closed_forms() -> None:
    # Straight ahead (North): the length is the distance.
    assert shortest_path((0.0, 0.0, 0.0), (0.0, 5.0, 0.0)).length == pytest.approx(5.0)
    p = shortest_path((0.0, 0.0, 0.0), (0.0, 5.0, 0.0))
    assert p.word in ("LSL", "RSR") and p.segments[1] == pytest.approx(5.0)
    # A quarter circle to the right: heading North to East around a centre at (r, 0).
    r = 2.0
    q = shortest_path((0.0, 0.0, 0.0), (r, r, math.pi / 2), r)
    assert q.length == pytest.approx(math.pi * r / 2)
    mid = q.pose_at(q.length / 2)
    assert mid[0] == pytest.approx(r - r * math.cos(math.pi / 4)) and mid[1] == pytest.approx(r * math.sin(math.pi / 4))
    # That case is degenerate (RSR with zero straight and zero final arc): rounding must not drop
    # the word nor turn a zero arc into a full circle.
    rsr = dubins_word((0.0, 0.0, 0.0), (r, r, math.pi / 2), "RSR", r)
    assert rsr is not None and rsr.length == pytest.approx(math.pi * r / 2)


def test_poses_on_one_turning_circle_are_joined_by_the_arc() -> None:
    # The discrete-step tree's nodes lie exactly on such arcs: the degenerate case must be exact.
    rng = np.random.default_rng(13)
    for _ in range(300):
        start = (float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(0, 2 * math.pi)))
        turn = float(rng.uniform(0.01, math.pi - 0.01))
        for word in ("LSL", "RSR"):
            arc = dubins_word(start, start, word, 1.0)  # a zero-length path to read pose_at from
            assert arc is not None and arc.length == pytest.approx(0.0, abs=1e-9)
            from lrta_mav.dubins import DubinsPath

            end = DubinsPath(start, word, (turn, 0.0, 0.0), 1.0).end
            assert float(shortest_lengths(*start, *end)) == pytest.approx(turn, abs=1e-6)


def test_vectorised_lengths_equal_scalar_minimum_and_bound_below_by_distance() -> None:
    pairs = _random_pairs(9, 200)
    a = np.array([p[0] for p in pairs])
    b = np.array([p[1] for p in pairs])
    vec = shortest_lengths(a[:, 0], a[:, 1], a[:, 2], b[:, 0], b[:, 1], b[:, 2], 0.8)
    for i, (p0, p1) in enumerate(pairs):
        assert vec[i] == pytest.approx(shortest_path(p0, p1, 0.8).length, abs=1e-12)
        assert vec[i] >= math.hypot(p1[0] - p0[0], p1[1] - p0[1]) - 1e-12


def test_sampling_is_continuous_and_respects_the_turn_radius() -> None:
    for a, b in _random_pairs(11, 20):
        p = shortest_path(a, b, 1.0)
        pts = p.sample(0.05)
        assert np.allclose(pts[0], a) and math.hypot(*(pts[-1][:2] - np.array(b[:2]))) < 1e-9
        steps = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1]))
        assert steps.max() <= 0.05 + 1e-12
        arc = p.length / (len(pts) - 1)  # samples are equally spaced in arc length
        assert np.all(steps <= arc + 1e-12)
        assert np.all(np.abs(np.diff(pts[:, 2])) <= arc / 1.0 + 1e-9)  # curvature <= 1 / r


def test_unknown_word_and_bad_radius() -> None:
    with pytest.raises(ValueError, match="unknown Dubins word"):
        word_segments("LLL", 0.0, 0.0, 1.0)
    with pytest.raises(ValueError):
        dubins_word((0, 0, 0), (1, 1, 0), "LSL", 0.0)
    assert len(WORDS) == 6 and len(set(WORDS)) == 6
