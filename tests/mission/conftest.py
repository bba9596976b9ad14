"""Fixtures: every example mission planned once per session (with the real planner)."""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.mission import PlannedMission, plan_mission_file

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
EXAMPLES = sorted(p.name for p in MISSIONS.glob("*.yaml"))


@pytest.fixture(scope="session")
def planned_examples() -> dict[str, PlannedMission]:
    return {name: plan_mission_file(MISSIONS / name, time_limit_s=15) for name in EXAMPLES}
