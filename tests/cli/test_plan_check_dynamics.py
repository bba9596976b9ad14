"""``lrta-mav plan --check-dynamics``: the option reaches the placement, the report names the model
flown, and a mission the SITL plane port cannot fly is checked with the point mass, with a warning."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import pytest
import yaml

from lrta_mav import cli
from lrta_mav.commands import plan as plan_command
from tests.helpers.missions import MISSIONS


def _one_target(tmp_path: Path, airspeed_m_s: float) -> Path:
    """three_targets' first target alone (a short plan) at ``airspeed_m_s`` AIRSPEED_CRUISE."""
    d: dict[str, Any] = yaml.safe_load((MISSIONS / "three_targets.yaml").read_text())
    d["vehicle"]["airspeed_m_s"] = airspeed_m_s
    d["targets"] = d["targets"][:1]
    d["planner"]["time_limit_s"] = 2
    d["sensor"]["planning_margin_m"] = 20
    p = tmp_path / "one_target.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def test_no_trim_plans_with_the_point_mass_and_warns(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # 35 m/s AIRSPEED_CRUISE (37.5 m/s true): the port has no trim, so the point mass flies
    mission = _one_target(tmp_path, 35.0)
    assert cli.main(["plan", str(mission), "--check-dynamics", "sitl_plane", "-o", str(tmp_path / "out")]) == 0
    cap = capsys.readouterr()
    assert "warning: the SITL plane port cannot fly" in cap.err and "--check-dynamics point_mass" in cap.err
    assert "flight model of the placement and checks: point-mass model (point_mass) in place of sitl_plane" \
        in cap.out
    assert "point-mass model" in next(line for line in cap.out.splitlines() if "margin planned" in line)
    assert "instead of the sitl_plane asked for" in cap.out  # the note
    summary = json.loads((tmp_path / "out" / "one_target.summary.json").read_text())
    assert summary["check_dynamics"] == "point_mass"


def test_the_default_flies_the_point_mass_without_a_warning(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    mission = _one_target(tmp_path, 35.0)
    assert cli.main(["plan", str(mission), "-o", str(tmp_path / "out")]) == 0
    cap = capsys.readouterr()
    assert "warning" not in cap.err
    assert "flight model of the placement and checks: point-mass model (point_mass)\n" in cap.out


def test_the_report_names_the_port(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from lrta_mav.mission import load_mission, plan_mission

    m = load_mission(_one_target(tmp_path, 22.0))
    ref = plan_mission(m)
    pm = plan_mission(m, moves=ref.moves, check_dynamics="sitl_plane", deadline=time.monotonic())  # one flight
    plan_command._report(pm, tmp_path, [])
    out = capsys.readouterr().out
    assert "flight model of the placement and checks: SITL-plane port (sitl_plane)\n" in out
    margins = next(line for line in out.splitlines() if "margin planned" in line)
    assert "SITL-plane port" in margins and "point-mass" not in margins


def test_an_unknown_model_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["plan", str(MISSIONS / "three_targets.yaml"), "--check-dynamics", "rigid", "-o", str(tmp_path)])
    assert exc.value.code == 2
    assert "point_mass" in capsys.readouterr().err
