"""Targets are scored on the track between telemetry samples (``lrta_mav.replay.analysis.between_samples``):
the interpolation itself, and on a real ArduPlane SITL flight (``sitl_fixtures/flights/three_targets_tight.*``)
margins that no longer depend on the telemetry's rate and phase."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from lrta_mav.replay import analysis
from lrta_mav.replay.analysis import BETWEEN_SAMPLES_DEG, BETWEEN_SAMPLES_M, MAX_POSES_BETWEEN, between_samples, replay
from lrta_mav.replay.plan import load_plan
from lrta_mav.telemetry.tlog import read_tlog
from tests.helpers.tlog_records import join, msgid, records

FIX = Path(__file__).resolve().parents[2] / "sitl_fixtures" / "flights"
GLOBAL_POSITION_INT, ATTITUDE = 33, 30


def test_poses_between_samples_are_close_keep_the_samples_and_turn_the_short_way() -> None:
    poses = np.array([[0.0, 0.0, math.radians(1.0)], [2.0, 0.3, math.radians(359.0)], [4.0, 1.0, math.radians(10.0)]])
    t = np.array([0.0, 0.1, 0.2])
    p, ts = between_samples(poses, t, max_gap_s=0.25)
    for given, when in zip(poses, t, strict=True):  # the samples themselves, exactly
        assert np.any(np.all(p == given, axis=1) & (ts == when))
    assert np.all(np.diff(ts) > 0.0)
    step = np.hypot(np.diff(p[:, 0]), np.diff(p[:, 1]))
    turn = np.degrees(np.abs((np.diff(p[:, 2]) + math.pi) % (2 * math.pi) - math.pi))
    assert step.max() <= BETWEEN_SAMPLES_M + 1e-9 and turn.max() <= BETWEEN_SAMPLES_DEG + 1e-9
    first = p[(ts > 0.0) & (ts < 0.1)]  # 1 deg -> 359 deg goes through 0, not through 180
    assert np.all(np.cos(first[:, 2]) > math.cos(math.radians(1.01)))


def test_no_track_is_invented_across_a_telemetry_gap() -> None:
    poses = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 200.0, 0.0]])
    t = np.array([0.0, 0.1, 5.0])
    p, ts = between_samples(poses, t, max_gap_s=0.25)
    assert np.all(p[ts > 0.1] == poses[2]) and np.sum(ts > 0.1) == 1
    assert p.shape[0] == 1 + 4 + 1  # 2 m at 0.5 m, then the sample after the gap alone


def test_a_damaged_log_s_jump_gets_a_bounded_number_of_poses() -> None:
    """A 5 km jump and a NaN heading between samples 0.1 s apart: at most MAX_POSES_BETWEEN each."""
    poses = np.array([[0.0, 0.0, 0.0], [5000.0, 0.0, 3.0], [5000.0, 1.0, float("nan")], [5000.0, 2.0, 0.0]])
    t = np.array([0.0, 0.1, 0.2, 0.3])
    p, ts = between_samples(poses, t, max_gap_s=0.25)
    assert p.shape[0] <= 1 + 3 * MAX_POSES_BETWEEN and np.all(np.diff(ts) > 0.0)


def _at_5_hz(tmp_path: Path, phase: int) -> Path:
    """The SITL fixture's tlog with every other position and attitude message dropped."""
    count = {GLOBAL_POSITION_INT: 0, ATTITUDE: 0}
    out = []
    for t, frame in records((FIX / "three_targets_tight.tlog").read_bytes()):
        m = msgid(frame)
        if m in count:
            count[m] += 1
            if count[m] % 2 != phase:
                continue
        out.append((t, frame))
    path = tmp_path / f"five_hz_{phase}.tlog"
    path.write_bytes(join(out))
    return path


def _margins(log: Path) -> np.ndarray:
    rep = replay(read_tlog(log), load_plan(FIX / "three_targets_tight.summary.json"))
    return np.array([t.margin_m for t in rep.targets])


def test_margins_do_not_depend_on_the_telemetry_rate_or_phase(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The real flight at 10 Hz and at 5 Hz in both phases: every target's margin within 0.15 m
    (measured: 0.09 m); on the samples alone they spread by more than 0.3 m (measured: 0.56 m)."""
    logs = [FIX / "three_targets_tight.tlog", _at_5_hz(tmp_path, 0), _at_5_hz(tmp_path, 1)]
    between = np.array([_margins(p) for p in logs])
    assert float(np.ptp(between, axis=0).max()) <= 0.15
    monkeypatch.setattr(analysis, "between_samples", lambda poses, t, _gap: (poses, t))
    alone = np.array([_margins(p) for p in logs])
    assert float(np.ptp(alone, axis=0).max()) > 0.3
    assert np.all(between >= alone - 0.02)  # the track between adds poses: no margin falls
