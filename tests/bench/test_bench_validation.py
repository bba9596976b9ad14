"""The Figure 10 validation: brute-force Dubins fly-over and the tree comparisons."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.bench.validation import (
    flyover_dubins,
    markdown,
    pinpoint,
    run_validation,
    summarise,
)
from lrta_mav.cli import main
from lrta_mav.dubins import shortest_lengths
from lrta_mav.planner import solve
from lrta_mav.planner.tree import replay_moves


def test_dynamic_programme_equals_full_enumeration() -> None:
    k = 12
    h = np.arange(k) * (2 * math.pi / k)
    combos = np.array(list(itertools.product(range(k), repeat=3)))  # every heading at every target
    for seed in (1, 2, 3):
        sc = paper_scenario(seed, 3, 0.3)
        s = sc.start
        t = sc.targets
        best = math.inf
        for order in itertools.permutations(range(3)):
            hh = h[combos]
            (x0, y0), (x1, y1), (x2, y2) = (t[o] for o in order)
            total = (shortest_lengths(s.x, s.y, s.heading, x0, y0, hh[:, 0])
                     + shortest_lengths(x0, y0, hh[:, 0], x1, y1, hh[:, 1])
                     + shortest_lengths(x1, y1, hh[:, 1], x2, y2, hh[:, 2]))
            best = min(best, float(total.min()))
        fly = flyover_dubins(sc, k)
        assert fly.length == pytest.approx(best, abs=1e-12)
        # The reported order and headings rebuild that length.
        assert [p[:2] for p in fly.poses] == [t[o] for o in fly.order]  # exactly through the targets
        poses = [(s.x, s.y, s.heading), *fly.poses]
        rebuilt = sum(float(shortest_lengths(*a, *b)) for a, b in itertools.pairwise(poses))
        assert rebuilt == pytest.approx(fly.length, abs=1e-12)


def test_more_headings_never_lengthen_the_flyover() -> None:
    sc = paper_scenario(4, 3, 0.3)
    assert flyover_dubins(sc, 72).length <= flyover_dubins(sc, 36).length + 1e-12  # 36 is a subset of 72


def test_tolerant_flyover_passes_where_the_pin_footprint_senses_and_is_never_longer() -> None:
    from lrta_mav.planner.tree import sensed_bits

    for seed in (1, 6):
        sc = paper_scenario(seed, 3, 0.3)
        exact = flyover_dubins(sc, 12)
        tol = flyover_dubins(sc, 12, tolerance=0.05, offsets=3)
        assert tol.length <= exact.length + 1e-12  # the exact poses are among the candidates
        tx = np.array([t[0] for t in sc.targets])
        ty = np.array([t[1] for t in sc.targets])
        for o, (x, y, psi) in zip(tol.order, tol.poses, strict=True):
            assert (sensed_bits(x, y, psi, tx, ty, 0.05, 0.05, 1e-9) >> o) & 1


def test_pinpoint_tree_paths_pass_close_to_every_target_and_compare_sanely() -> None:
    rows = run_validation(3, [0.65, 0.55], seed=21, pin_size=0.2, headings=18, time_limit_s=10.0)
    assert len(rows) == 6
    for r in rows:
        assert r.pin_tree is not None and r.paper_tree is not None, "searches at these steps are fast"
        # The paper footprint contains the pin-point one: its optimum can never be longer.
        assert r.paper_tree <= r.pin_tree + 1e-12
        # The tree path is a flyable path through points the pin footprint senses from: only the
        # sampling of headings and offsets lets the reference exceed it, and only slightly.
        assert r.pin_tree >= 0.97 * r.dubins_pin
        assert r.dubins_pin <= r.dubins_exact + 1e-12
    sc = pinpoint(paper_scenario(21, 3, 0.65), 0.2)
    res = solve(sc, algorithm="astar")
    rep = replay_moves(sc, res.moves)
    for d, i in zip(rep.first_sensed_depth, range(3), strict=True):
        x, y, psi = rep.poses[d]
        tx, ty = sc.targets[i]
        assert abs((tx - x) * math.cos(psi) - (ty - y) * math.sin(psi)) <= 0.1 + 1e-9  # cross-track
        assert abs((tx - x) * math.sin(psi) + (ty - y) * math.cos(psi)) <= 0.1 + 1e-9  # along-track
    s = summarise(rows)
    assert s["ratio_pin"]["all"].n == 6 and s["ratio_pin"]["all"].max >= s["ratio_pin"]["all"].mean
    md = markdown(rows, pin_size=0.2, headings=18)
    assert "| 0.65 | 3 |" in md and "Footprint benefit" in md


def test_validate_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "--scenarios", "2", "--steps", "0.65", "--headings", "12", "--pin-size", "0.2",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "Pin-point tree optimum over brute-force Dubins" in out
    assert (tmp_path / "validation.md").read_text().strip() == out.strip()
    assert len((tmp_path / "validation.csv").read_text().splitlines()) == 3
    for name in ("fig10_example.png", "fig10_distributions.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
    assert main(["validate", "--pin-size", "0"]) == 2
    assert "--pin-size" in capsys.readouterr().err


def test_dubins_through_the_trees_own_sensing_poses_is_never_longer_than_the_tree() -> None:
    # The tree's branch is a flyable arc path through its nodes, so the shortest Dubins path through
    # the nodes where it first senses each target can only be shorter: a cross-check of the Dubins
    # code against the tree formulas (tree.py), independent of the validation's sampling.
    for seed, step in ((21, 0.65), (22, 0.45), (3, 0.3)):
        sc = pinpoint(paper_scenario(seed, 3, step), 0.2)
        res = solve(sc, algorithm="lrta")
        rep = replay_moves(sc, res.moves)
        depths = sorted({d for d in rep.first_sensed_depth if d})
        poses = [tuple(rep.poses[0])] + [tuple(rep.poses[d]) for d in depths]
        dub = sum(float(shortest_lengths(*a, *b)) for a, b in itertools.pairwise(poses))
        assert dub <= depths[-1] * sc.ds + 1e-9
        assert dub >= math.dist(poses[0][:2], poses[1][:2])  # and Dubins is no shorter than straight lines


def test_fig10_histogram_counts_have_whole_number_ticks(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    import matplotlib.pyplot as plt

    closed = []
    real_close = plt.close
    monkeypatch.setattr(plt, "close", lambda fig=None: (closed.append(fig), real_close(fig)))
    assert main(["validate", "--scenarios", "2", "--steps", "0.65", "--headings", "12", "--pin-size", "0.2",
                 "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    hist_axes = [f.axes[1] for f in closed if f is not None and len(f.axes) == 2]
    assert hist_axes
    ticks = hist_axes[-1].get_yticks()
    assert len(ticks) >= 2 and all(float(t).is_integer() for t in ticks)
