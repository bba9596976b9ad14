"""The results CSV: exact round trip, interrupted writes dropped, resume rewrite."""

from __future__ import annotations

from pathlib import Path

import pytest

from lrta_mav.bench.log import format_row, open_log, read_rows
from lrta_mav.bench.runs import COLUMNS
from lrta_mav.errors import InputError


def _row(i: int) -> dict:
    return {
        "run_id": f"lrta_N3_dpsi0.2000_lb2_s{i}", "scenario_id": f"N3_s{i}", "seed": i, "n_targets": 3,
        "step": 0.2, "lookback": 2, "algorithm": "lrta", "heuristic": "mhp-reach", "engine": "compiled",
        "time_limit_s": 60.0, "length": 0.1 * (30 + i), "steps": 30 + i, "lower_bound": 0.1 * (29 + i),
        "converged": i % 2 == 0, "status": "converged" if i % 2 == 0 else "stopped:time",
        "node_visits": 1000 * i, "node_visits_to_best": 10 * i, "trials": i, "nodes_created": 5 * i,
        "peak_nodes": 4 * i, "initial_steps": 40, "search_time_s": 1 / 3 + i, "time_to_best_s": 0.1,
        "wall_time_s": 2 / 3 + i, "moves": "LSR" * i,
    }


def test_rows_round_trip_exactly(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    rows = [_row(i) for i in range(1, 6)]
    with open_log(path) as log:
        for r in rows:
            log.append(r)
    back, dropped = read_rows(path)
    assert dropped == 0
    assert back == rows  # floats written with repr come back identical


def test_cut_off_and_garbled_lines_are_dropped_and_resume_rewrites(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with open_log(path) as log:
        for i in range(1, 4):
            log.append(_row(i))
    text = path.read_text()
    partial = format_row(_row(4))[:-17]  # a write cut off mid-line (no newline)
    path.write_text(text + "garbage,line\n" + partial)
    rows, dropped = read_rows(path)
    assert [r["seed"] for r in rows] == [1, 2, 3]
    assert dropped == 2
    with open_log(path, rows, rewrite=True) as log:
        log.append(_row(4))
    rows2, dropped2 = read_rows(path)
    assert dropped2 == 0
    assert [r["seed"] for r in rows2] == [1, 2, 3, 4]


def test_duplicate_run_ids_keep_the_first(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with open_log(path) as log:
        log.append(_row(1))
        log.append({**_row(1), "length": 99.0})
    rows, _ = read_rows(path)
    assert len(rows) == 1 and rows[0]["length"] == _row(1)["length"]


def test_foreign_csv_is_refused_with_the_file_named(tmp_path: Path) -> None:
    path = tmp_path / "other.csv"
    path.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(InputError, match="other.csv"):
        read_rows(path)


def test_header_is_the_column_list(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    open_log(path).close()
    assert path.read_text().strip().split(",") == list(COLUMNS)
