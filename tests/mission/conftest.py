"""Fixtures: every example mission planned once per session (with the real planner)."""

from __future__ import annotations

import pytest

from lrta_mav.mission import PlannedMission, plan_mission_file
from tests.helpers.missions import EXAMPLES, MISSIONS


@pytest.fixture(scope="session")
def planned_examples() -> dict[str, PlannedMission]:
    return {name: plan_mission_file(MISSIONS / name, time_limit_s=15) for name in EXAMPLES}
