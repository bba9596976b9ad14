"""The first-sensing table's disk cache: a damaged file is rebuilt with one warning, never a crash.

Issue 10: a damaged ``~/.cache/lrta-mav/*.npz`` made every later ``solve`` and ``plan`` fail with
BadZipFile. Cache files now carry their format version, the digest of the sources that built them
and a checksum of their contents.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

from lrta_mav.planner import kernels, reach

STEP, LENGTH, WIDTH, LOOKBACK = 0.65, 1.2, 0.5, 0


@pytest.fixture()
def fresh_cache(tmp_path, monkeypatch):
    kernels.load()  # loaded (or built) in the real cache before the folder is switched
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    reach.first_sensing_table.cache_clear()
    yield tmp_path
    reach.first_sensing_table.cache_clear()


def _table():
    return reach.first_sensing_table(STEP, LENGTH, WIDTH, LOOKBACK)


def test_a_table_is_cached_with_version_builder_and_checksum(fresh_cache):
    tab = _table()
    path = reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK)
    assert path.is_relative_to(fresh_cache)
    with np.load(path) as z:
        assert int(z["version"]) == reach.TABLE_VERSION
        assert str(z["checksum"]) and str(z["builder"]) and str(z["key"]).startswith(f"v{reach.TABLE_VERSION}|")
        assert np.array_equal(z["table"], tab.table)


@pytest.mark.parametrize("damage", ["garbage", "truncated", "contents"])
def test_a_damaged_table_is_rebuilt_with_one_warning(fresh_cache, caplog, damage):
    good = _table()
    path = reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK)
    raw = path.read_bytes()
    if damage == "garbage":
        path.write_bytes(b"not a zip file at all")
    elif damage == "truncated":
        path.write_bytes(raw[: len(raw) // 2])
    else:  # a valid file whose table no longer matches its checksum
        with np.load(path) as z:
            fields = {k: z[k] for k in z.files}
        fields["table"] = fields["table"].copy()
        fields["table"][0, 0] += 1
        np.savez(path, **fields)
    reach.first_sensing_table.cache_clear()
    with caplog.at_level(logging.WARNING, logger="lrta_mav.planner.reach"):
        again = _table()
    warnings = [r for r in caplog.records if r.name == "lrta_mav.planner.reach"]
    assert len(warnings) == 1 and "damaged" in warnings[0].getMessage() and "rebuilding" in warnings[0].getMessage()
    assert np.array_equal(again.table, good.table)
    reach.first_sensing_table.cache_clear()
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="lrta_mav.planner.reach"):
        third = _table()  # the rewritten file loads cleanly
    assert not [r for r in caplog.records if r.name == "lrta_mav.planner.reach"]
    assert np.array_equal(third.table, good.table)


def test_a_table_built_by_other_sources_is_rebuilt_quietly(fresh_cache, caplog):
    _table()
    path = reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK)
    with np.load(path) as z:
        fields = {k: z[k] for k in z.files}
    fields["builder"] = np.array("an older planner")
    np.savez(path, **fields)
    reach.first_sensing_table.cache_clear()
    with caplog.at_level(logging.WARNING, logger="lrta_mav.planner.reach"):
        _table()
    assert not [r for r in caplog.records if r.name == "lrta_mav.planner.reach"]
    with np.load(path) as z:
        assert str(z["builder"]) != "an older planner"


def test_solve_survives_a_damaged_cache(fresh_cache, caplog):
    from lrta_mav.bench.scenarios import paper_scenario
    from lrta_mav.planner import solve

    scn = paper_scenario(3, 2, STEP)
    solve(scn, "lrta")
    reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK).write_bytes(b"\x00" * 100)
    reach.first_sensing_table.cache_clear()
    with caplog.at_level(logging.WARNING):
        r = solve(scn, "lrta")
    assert r.converged


def test_two_builders_sharing_a_cache_keep_a_table_each(fresh_cache, monkeypatch):
    """Two installed versions used to rebuild each other's table on every run (one file name)."""
    _table()
    mine = reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK)
    monkeypatch.setattr(reach, "_builder_digest", lambda: "another planner version")
    reach.first_sensing_table.cache_clear()
    _table()
    theirs = reach.cache_path(STEP, LENGTH, WIDTH, LOOKBACK)
    assert theirs != mine and mine.exists() and theirs.exists()
    with np.load(mine) as z:
        assert str(z["builder"]) != "another planner version"
