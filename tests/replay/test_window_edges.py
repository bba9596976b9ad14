"""The planned window's ends at the lines (``lrta_mav.replay.analysis.window_edges``), on a real
ArduPlane SITL flight (``sitl_fixtures/flights/three_targets_tight.*``): the window is cut at the
end line even where ArduPlane reported the last waypoint after it (samples past the line are after
the window), the edge poses lie on the lines between the samples either side, and a target sensed
at the path's end no longer loses up to one telemetry sample of margin to the sampling phase."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.mission.coverage import target_coverage
from lrta_mav.planner.tree import SENSE_EPS, sensed_bits
from lrta_mav.replay import analysis
from lrta_mav.replay.analysis import _line_side, active_legs, path_cross_track, replay, window_edges
from lrta_mav.replay.plan import PlanTarget, load_plan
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


def test_window_is_cut_at_the_end_line_where_the_report_came_after_it() -> None:
    """In this flight ArduPlane reported the last path waypoint a sample after the track crossed
    its line: that sample is flown on the last leg but is after the window."""
    plan, track, lt = _load()
    path = plan.path_waypoints
    legs, _ = active_legs(track, path)
    _, in_win, win = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    side = _line_side(lt.x_m, lt.y_m, plan, path[-1])
    last = int(np.flatnonzero(in_win)[-1])
    assert side[last] < 0.0 <= side[last + 1]  # the window's last sample is the last short of the line
    past = np.flatnonzero((legs == len(path) - 1) & (side >= 0.0) & (np.arange(legs.size) > last))
    assert past.size >= 1 and not in_win[past].any()  # reported later, still outside the window
    assert win.complete and win.end_s == lt.t_s[last]
    _, end = window_edges(lt.x_m, lt.y_m, lt.heading_rad, lt.t_s, in_win, plan)
    assert end is not None and lt.t_s[last] < end[3] < lt.t_s[last + 1]  # the end edge: on the line, between


def test_a_target_sensed_only_past_the_end_line_is_seen_after_the_window() -> None:
    """A target just inside the front of the footprint at the first sample past the end line (and
    outside it at the end edge, on the line): not seen in the window, seen outside it."""
    plan, track, lt = _load()
    path = plan.path_waypoints
    legs, _ = active_legs(track, path)
    side = _line_side(lt.x_m, lt.y_m, plan, path[-1])
    on_last = np.flatnonzero(legs == len(path) - 1)
    k = int(on_last[-1])  # the last sample before ArduPlane's report ...
    while side[k - 1] >= 0.0:
        k -= 1  # ... back to the first one past the line
    assert side[k] >= 0.0
    _, in_win, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    hl, hw = plan.footprint_length_m / 2.0, plan.footprint_width_m / 2.0
    psi = float(lt.heading_rad[k])
    ahead = hl - 0.3
    tgt = PlanTarget("ahead", float(lt.x_m[k]) + ahead * np.sin(psi), float(lt.y_m[k]) + ahead * np.cos(psi))
    eps = SENSE_EPS * plan.turn_radius_m
    tx, ty = np.array([tgt.x_m]), np.array([tgt.y_m])
    assert sensed_bits(float(lt.x_m[k]), float(lt.y_m[k]), psi, tx, ty, hl, hw, eps) == 1
    _, end = window_edges(lt.x_m, lt.y_m, lt.heading_rad, lt.t_s, in_win, plan)
    assert end is not None and sensed_bits(*(float(v) for v in end[:3]), tx, ty, hl, hw, eps) == 0
    r = replay(track, replace(plan, targets=(*plan.targets, tgt)))
    ahead_r = r.targets[-1]
    assert not ahead_r.seen and ahead_r.margin_m is not None and ahead_r.margin_m < 0.0
    assert ahead_r.seen_outside and ahead_r.margin_outside_m is not None and ahead_r.margin_outside_m > 0.0
    assert not r.achieved
    assert [t.seen for t in r.targets[:-1]] == [True] * len(plan.targets)


def test_a_start_reported_after_its_line_gives_the_same_window(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the autopilot reports the start waypoint after the track crossed its line, the
    samples between the line and the report are the path's, not the lead-in's: the window, its
    start edge and every margin are those of the log that reported it in time. Made from the real
    flight by moving the start's report 3 samples past the line."""
    plan, track, lt = _load()
    path = plan.path_waypoints
    legs, _ = active_legs(track, path)
    _, in_win, _ = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    first = int(np.flatnonzero(in_win)[0])
    side = _line_side(lt.x_m, lt.y_m, plan, path[0])
    assert side[first - 1] < 0.0 <= side[first]  # in time: the window starts at the line
    late = legs.copy()
    late[(np.arange(late.size) < first + 3) & (late == 1)] = 0  # reported 3 samples (0.3 s) after the line
    assert np.flatnonzero(late == 1)[0] == first + 3
    assert np.all(side[first:first + 3] >= 0.0)
    r = replay(track, plan)
    monkeypatch.setattr(analysis, "active_legs", lambda _track, _path: (late, "MISSION_CURRENT"))
    _, in_late, win = path_cross_track(track, plan, lt.x_m, lt.y_m, lt.t_s, [])
    r_late = replay(track, plan)
    assert np.array_equal(in_late, in_win) and win.start_s == lt.t_s[first]
    assert [t.margin_m for t in r_late.targets] == [t.margin_m for t in r.targets]
    assert r_late.xtrack_rms_m == r.xtrack_rms_m
