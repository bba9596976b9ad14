"""Fixtures for the format tests: two planned example missions (planned once per session, for
all workers: tests/helpers/planned.py)."""

from __future__ import annotations

import pytest

from lrta_mav.mission import PlannedMission


@pytest.fixture(scope="session")
def planned_three(planned_examples: dict[str, PlannedMission]) -> PlannedMission:
    return planned_examples["three_targets.yaml"]


@pytest.fixture(scope="session")
def planned_camera(planned_examples: dict[str, PlannedMission]) -> PlannedMission:
    return planned_examples["camera_survey.yaml"]
