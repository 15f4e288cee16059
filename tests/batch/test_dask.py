"""The same batch on a Dask cluster (a LocalCluster of 2 single-thread worker processes)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest
from dask import distributed

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.store import load_vehicles
from sumo_acc.errors import UserInputError
from sumo_acc.paths import data_dir

# Kind platoon on both scenes: a COM platoon behind a dip (two sizes) and a SUMO platoon route
# (its cars' controllers from the route's params), two seeds each: 6 episodes, 20 vehicle rows.
PLATOON = """
[batch]
name = "platoon_dask"
seeds = [0, 1]
trajectories = true
[params]
episode_s = 5.0  # the route's MPC car plans 5 s ahead; the episodes are shorter
[[scenarios]]
name = "com_dip"
kind = "platoon"
n = [2, 3]
duration_s = 2.0
disturbance = {{kind = "dip", depth = 2.0, start = 0.5, length = 1.0}}
sensor = {{v2v_delay = 0.2, v2v_loss = 0.2}}
[[scenarios]]
name = "sumo_dip"
kind = "platoon"
route = "{route}"
duration_s = 1.0
[[controllers]]
kind = "linear"
"""


@pytest.fixture(scope="module")
def scheduler() -> Iterator[str]:
    """The address of one LocalCluster shared by this module's tests (its start costs seconds)."""
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        yield cluster.scheduler_address


def test_dask_local_cluster_equals_serial(
    small_batch: Path, tmp_path: Path, stable, scheduler: str
) -> None:
    spec = load_batch(small_batch)
    dask_rep = run_batch(spec, tmp_path / "dask", scheduler=scheduler, progress=False)
    again = run_batch(spec, tmp_path / "dask", scheduler=scheduler, progress=False)
    serial = run_batch(spec, tmp_path / "serial", workers=0, progress=False).table
    assert dask_rep.ran == 8 and dask_rep.failed == 0
    assert again.ran == 0 and len(again.table) == 8  # resume works the same way
    pd.testing.assert_frame_equal(stable(dask_rep.table), stable(serial))


def test_dask_platoon_batch_equals_serial(write, tmp_path: Path, stable, scheduler: str) -> None:
    """Kind platoon (COM and a SUMO route) on Dask: episodes, vehicles and trajectories equal."""
    route = data_dir("routes") / "platoon5_dip.rou.xml"
    spec = load_batch(write(PLATOON.format(route=route)))
    dask_rep = run_batch(spec, tmp_path / "dask", scheduler=scheduler, progress=False)
    serial = run_batch(spec, tmp_path / "serial", workers=0, progress=False)
    assert dask_rep.ran == serial.ran == len(spec.episodes()) == 6
    assert dask_rep.failed == 0 and set(dask_rep.table["status"]) == {"ok"}
    pd.testing.assert_frame_equal(stable(dask_rep.table), stable(serial.table))
    key = ["episode_id", "vehicle_index"]
    vd, vs = (
        load_vehicles(Path(r.out_dir)).sort_values(key).reset_index(drop=True)
        for r in (dask_rep, serial)
    )
    assert len(vd) == (2 + 3) * 2 + 5 * 2  # every car of every episode, once
    pd.testing.assert_frame_equal(stable(vd), stable(vs))
    for eid in serial.table["episode_id"]:
        td, ts = (
            pd.read_parquet(Path(r.out_dir) / "trajectories" / f"{eid}.parquet")
            for r in (dask_rep, serial)
        )
        pd.testing.assert_frame_equal(td, ts)


def test_unreachable_scheduler_is_a_user_error(small_batch: Path, tmp_path: Path) -> None:
    with pytest.raises(UserInputError, match="cannot reach the Dask scheduler"):
        run_batch(load_batch(small_batch), tmp_path, scheduler="tcp://127.0.0.1:1", progress=False)
