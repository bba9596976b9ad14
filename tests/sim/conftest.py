from __future__ import annotations

import pytest

from lrta_mav.items import MissionItem
from tests.sim.helpers import square_mission


@pytest.fixture
def square() -> list[MissionItem]:
    return square_mission()
