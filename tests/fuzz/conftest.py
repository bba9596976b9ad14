"""Fuzz suite settings: the default profile is bounded (a few hundred cases in about a minute); the
long profile is a separate command: ``LRTA_MAV_FUZZ=long python -m pytest tests/fuzz -s``."""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.helpers.fuzz import CliWorker


@pytest.fixture(scope="session")
def fuzz_dir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="lrta-fuzz-") as d:
        yield Path(d)


@pytest.fixture(scope="session")
def worker(fuzz_dir: Path) -> Iterator[CliWorker]:
    w = CliWorker(fuzz_dir)
    yield w
    w.close()
