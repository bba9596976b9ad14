"""Fixtures for the format tests: one planned example mission (planned once per session)."""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.mission import PlannedMission, plan_mission_file

MISSIONS = Path(__file__).resolve().parents[2] / "missions"


@pytest.fixture(scope="session")
def planned_three() -> PlannedMission:
    return plan_mission_file(MISSIONS / "three_targets.yaml", time_limit_s=10)


@pytest.fixture(scope="session")
def planned_camera() -> PlannedMission:
    return plan_mission_file(MISSIONS / "camera_survey.yaml", time_limit_s=10)
