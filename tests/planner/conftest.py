"""Planner fixtures: the conformance set."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

DATA = Path(__file__).parent / "data"


def load_conformance() -> list[dict[str, Any]]:
    with open(DATA / "conformance.json") as f:
        return json.load(f)["scenarios"]


@pytest.fixture(scope="session")
def conformance() -> list[dict[str, Any]]:
    return load_conformance()
