"""Fixtures: every example mission planned once per session (with the real planner), on first use."""

from __future__ import annotations

import pytest

from lrta_mav.mission import PlannedMission, plan_mission_file
from tests.helpers.missions import EXAMPLES, MISSIONS


class _PlannedOnFirstUse(dict[str, PlannedMission]):
    """``name -> PlannedMission`` of ``missions/NAME``, planned when first asked for: a test
    worker plans only the examples its tests use (the suite runs on two workers)."""

    def __missing__(self, name: str) -> PlannedMission:
        if name not in EXAMPLES:
            raise KeyError(name)
        pm = self[name] = plan_mission_file(MISSIONS / name, time_limit_s=15)
        return pm


@pytest.fixture(scope="session")
def planned_examples() -> dict[str, PlannedMission]:
    return _PlannedOnFirstUse()
