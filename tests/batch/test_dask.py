"""The same batch on a Dask cluster (a LocalCluster of 2 single-thread worker processes)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from dask import distributed

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.errors import UserInputError


def test_dask_local_cluster_equals_serial(small_batch: Path, tmp_path: Path, stable) -> None:
    spec = load_batch(small_batch)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        dask_rep = run_batch(
            spec, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False
        )
        again = run_batch(
            spec, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False
        )
    serial = run_batch(spec, tmp_path / "serial", workers=0, progress=False).table
    assert dask_rep.ran == 8 and dask_rep.failed == 0
    assert again.ran == 0 and len(again.table) == 8  # resume works the same way
    pd.testing.assert_frame_equal(stable(dask_rep.table), stable(serial))


def test_unreachable_scheduler_is_a_user_error(small_batch: Path, tmp_path: Path) -> None:
    with pytest.raises(UserInputError, match="cannot reach the Dask scheduler"):
        run_batch(load_batch(small_batch), tmp_path, scheduler="tcp://127.0.0.1:1", progress=False)
