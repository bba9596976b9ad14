"""Planner fixtures: the conformance set."""

from __future__ import annotations

from typing import Any

import pytest

from tests.helpers.planner import load_conformance


@pytest.fixture(scope="session")
def conformance() -> list[dict[str, Any]]:
    return load_conformance()
