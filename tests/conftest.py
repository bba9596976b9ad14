"""Shared test fixtures."""

from __future__ import annotations

import os

# the first-sensing tables are cached per user; tests use a private cache so they never depend on
# (or pollute) the user's
os.environ.setdefault("XDG_CACHE_HOME", os.path.join(os.path.dirname(__file__), "..", ".pytest_cache", "xdg"))
