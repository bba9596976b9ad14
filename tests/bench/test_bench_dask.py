"""A real local Dask cluster (scheduler and worker processes on loopback) gives the local pool's results."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from lrta_mav.bench.log import read_rows
from lrta_mav.bench.sweep import SweepConfig, run_sweep
from lrta_mav.errors import LrtaMavError

distributed = pytest.importorskip("distributed", reason="Dask is the optional extra lrta-mav[cluster]")

TIMING = {"search_time_s", "time_to_best_s", "wall_time_s"}
CONFIG = SweepConfig(scenarios=4, seed=900, settings=((2, 0.6), (3, 0.55)), algorithms=("lrta", "nilrta"),
                     time_limit_s=20.0)


def _results(path: Path) -> dict[str, dict]:
    rows, dropped = read_rows(path)
    assert dropped == 0
    return {r["run_id"]: {k: v for k, v in r.items() if k not in TIMING} for r in rows}


def test_dask_cluster_equals_local_pool(tmp_path: Path) -> None:
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        dask_out = run_sweep(CONFIG, tmp_path / "dask", scheduler=address, progress_stream=io.StringIO())
    local_out = run_sweep(CONFIG, tmp_path / "local", workers=2, progress_stream=io.StringIO())
    assert dask_out.done == local_out.done == 16 and not dask_out.failed
    assert _results(tmp_path / "dask" / "results.csv") == _results(tmp_path / "local" / "results.csv")


def test_unreachable_scheduler_is_one_clear_error(tmp_path: Path) -> None:
    import socket

    with socket.socket() as s:  # a free loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    from lrta_mav.bench import sweep

    with pytest.raises(LrtaMavError, match="cannot reach the Dask scheduler"):
        with sweep.dask_executor(f"tcp://127.0.0.1:{port}", CONFIG, timeout_s=1.0):
            pass
