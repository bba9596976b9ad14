"""The planned window's ends scored at the lines (``lrta_mav.replay.analysis.window_edges``), on a
real ArduPlane SITL flight (``sitl_fixtures/flights/three_targets_tight.*``): the edge poses lie on
the lines between the samples either side, and a target sensed at the path's end no longer loses
up to one telemetry sample of margin to the sampling phase."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from lrta_mav.mission.coverage import target_coverage
from lrta_mav.replay.analysis import _line_side, path_cross_track, replay, window_edges
from lrta_mav.replay.plan import load_plan
from lrta_mav.telemetry.resample import local_track
from lrta_mav.telemetry.tlog import read_tlog

FIX = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "flights"


def _load():  # type: ignore[no-untyped-def]
    plan = load_plan(FIX / "three_targets_tight.summary.json")
    track = read_tlog(FIX / "three_targets_tight.tlog")
    return plan, track, local_track(track, plan.frame)


def test_edges_lie_on_the_lines_between_the_samples_either_side() -> None:
    plan, track, lt = _load()
    _, in_win, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    start, end = window_edges(lt.x_m, lt.y_m, lt.heading_rad, lt.t_s, in_win, plan)
    assert start is not None and end is not None
    pos = np.flatnonzero(in_win)
    for edge, w in ((start, plan.path_waypoints[0]), (end, plan.path_waypoints[-1])):
        assert abs(float(_line_side(edge[:1], edge[1:2], plan, w)[0])) < 1e-6  # on the line
        b = int(np.searchsorted(lt.t_s, edge[3]))  # between two samples around the window ...
        assert pos[0] - 1 <= b - 1 and b <= pos[-1] + 1
        side = _line_side(lt.x_m[b - 1:b + 1], lt.y_m[b - 1:b + 1], plan, w)
        assert side[0] < 0.0 <= side[1]  # ... on either side of the line
        seg = np.hypot(lt.x_m[b] - lt.x_m[b - 1], lt.y_m[b] - lt.y_m[b - 1])
        assert np.hypot(edge[0] - lt.x_m[b - 1], edge[1] - lt.y_m[b - 1]) <= seg + 1e-9


def test_margins_at_the_lines_do_not_depend_on_the_sampling_phase() -> None:
    """Drop every other sample (5 Hz, two phases): scored to the last sample, the margins move with
    the phase; scored to the lines, the end edge is the same pose, so they move less."""
    plan, track, lt = _load()
    full = replay(track, plan)
    spread_lines, spread_samples = [], []
    for phase in (0, 1):
        keep = np.zeros(track.n_samples, dtype=bool)
        keep[phase::2] = True
        sub = replace(lt, x_m=lt.x_m[keep], y_m=lt.y_m[keep], heading_rad=lt.heading_rad[keep], t_s=lt.t_s[keep])
        _, in_win, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
        win = in_win[keep]
        edges = [e for e in window_edges(sub.x_m, sub.y_m, sub.heading_rad, sub.t_s, win, plan) if e is not None]
        poses = np.column_stack([sub.x_m, sub.y_m, sub.heading_rad])[win]
        with_edges = np.vstack([poses, *[e[None, :3] for e in edges]])
        spread_samples.append([target_coverage(poses, None, (t.x_m, t.y_m), plan.footprint_length_m,
                                               plan.footprint_width_m, plan.turn_radius_m).margin_m
                               for t in plan.targets])
        spread_lines.append([target_coverage(with_edges, None, (t.x_m, t.y_m), plan.footprint_length_m,
                                             plan.footprint_width_m, plan.turn_radius_m).margin_m
                             for t in plan.targets])
        # edges only add poses: never a smaller margin than the samples alone
        assert all(a >= b - 0.02 for a, b in zip(spread_lines[-1], spread_samples[-1], strict=True))
    d_samples = np.abs(np.subtract(*spread_samples))
    d_lines = np.abs(np.subtract(*spread_lines))
    assert float(d_lines.max()) <= float(d_samples.max()) + 0.02
    # replay itself scores to the lines: no margin below the window's samples alone
    _, in_win, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    poses = np.column_stack([lt.x_m, lt.y_m, lt.heading_rad])[in_win]
    for t, r in zip(plan.targets, full.targets, strict=True):
        alone = target_coverage(poses, None, (t.x_m, t.y_m), plan.footprint_length_m, plan.footprint_width_m,
                                plan.turn_radius_m).margin_m
        assert r.margin_m >= alone - 0.02 and r.seen
