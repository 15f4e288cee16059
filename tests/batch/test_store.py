"""The results store: logs straight from Python values, parts counted done only when whole."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from sumo_acc.batch.store import ResultStore, columns_table, load_trajectory, trajectory_table
from sumo_acc.controllers import IPO
from sumo_acc.experiment import com_episode
from sumo_acc.fileio import TMP_PREFIX
from sumo_acc.plants.com import COMConfig

ROWS = [
    {"t": 0.0, "e": 1.5, "leader": "lead"},
    {"t": 0.1, "e": float("nan"), "leader": None, "late": 2.0},  # a column the first row lacks
    {"t": 0.2, "e": -0.5, "leader": "cutter", "late": 3.0},
]


def test_a_log_reads_back_as_the_dataframe_of_its_rows(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    store.save({"episode_id": "arrow", "index": 0}, trajectory_table(ROWS))
    store.save({"episode_id": "pandas", "index": 1}, pd.DataFrame(ROWS))
    for eid in ("arrow", "pandas"):
        back = load_trajectory(store.dir, eid)
        expected = pd.DataFrame(ROWS)
        expected.insert(0, "episode_id", eid)
        pd.testing.assert_frame_equal(back, expected)


def test_a_part_without_its_footer_is_not_done(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    for i, eid in enumerate(("whole", "cut")):
        store.save({"episode_id": eid, "index": i, "cost": 1.0}, None)
    part = store.parts / "cut.parquet"
    part.write_bytes(part.read_bytes()[:-1])  # data that never fully reached the disk
    assert store.done() == {"whole"}
    (store.parts / "empty.parquet").write_bytes(b"")
    assert store.done() == {"whole"}


def test_consolidation_prefers_rows_in_memory_and_reads_the_others(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    rows = [{"episode_id": f"e{i}", "index": i, "cost": float(i)} for i in range(3)]
    for r in rows:
        store.save(r, None)
    known = {"e1": rows[1]}
    table = store.consolidate(["e0", "e1", "e2"], known)
    assert table.to_dict("records") == rows
    assert pd.read_parquet(store.dir / "episodes.parquet").equals(table)
    assert pq.read_table(store.parts / "e2.parquet").to_pylist() == [rows[2]]


@pytest.mark.parametrize("delay", [0.0, 0.2])
def test_a_log_by_column_is_the_table_of_its_rows(params, delay):
    res = com_episode(IPO(params), [5.0, 5.0, 0.0], COMConfig(delay=delay), params=params)
    by_column = columns_table(res.log_columns())  # before the rows are built: the log itself
    assert by_column.equals(trajectory_table(res.rows))
    assert by_column.schema.equals(trajectory_table(res.rows).schema)
    assert by_column.num_rows == params.n_steps and "u_applied" in by_column.column_names


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_parts_follow_the_umask_and_leave_no_temporary_file(tmp_path: Path, umask: int):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    old = os.umask(umask)
    try:
        store.save({"episode_id": "e0", "index": 0, "cost": 1.0}, trajectory_table(ROWS))
    finally:
        os.umask(old)
    for path in (store.parts / "e0.parquet", store.trajectories / "e0.parquet"):
        assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    assert not list(store.dir.rglob(f"{TMP_PREFIX}*"))
    assert store.done() == {"e0"}
    assert pq.read_table(store.parts / "e0.parquet").to_pylist() == [
        {"episode_id": "e0", "index": 0, "cost": 1.0}
    ]
