"""The results store: logs straight from Python values, journal lines counted only when whole."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from sumo_acc.batch.store import (
    ResultStore,
    columns_table,
    encode_trajectory,
    load_trajectory,
    read_journal,
    trajectory_table,
)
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


def _journal_file(store: ResultStore) -> Path:
    [path] = store.journal.iterdir()
    return path


@pytest.mark.parametrize("cut", [1, 40], ids=["newline", "mid-line"])
def test_a_torn_journal_tail_is_not_done_and_the_rerun_appends_after_it(tmp_path: Path, cut):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    for i, eid in enumerate(("whole", "cut")):
        store.save({"episode_id": eid, "index": i, "cost": 1.0}, None)
    store.close()
    path = _journal_file(store)
    path.write_bytes(path.read_bytes()[:-cut])  # the last line never fully reached the disk
    again = ResultStore(tmp_path, "b")
    again.prepare()
    assert again.done() == {"whole"}
    again.save({"episode_id": "cut", "index": 1, "cost": 2.0}, None)  # the rerun of that one
    again.close()
    costs = {eid: row["cost"] for eid, (row, _) in read_journal(store.journal).items()}
    assert costs == {"whole": 1.0, "cut": 2.0}
    assert sorted(p.name for p in store.journal.iterdir()) == ["0001.jsonl", "0002.jsonl"]


def test_a_damaged_journal_line_is_not_done(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    for i in range(3):
        store.save({"episode_id": f"e{i}", "index": i, "cost": 1.0}, None)
    store.close()
    path = _journal_file(store)
    data = bytearray(path.read_bytes())
    data[data.index(b'"e1"') + 2] = ord("7")  # a flipped byte: "e7" fails the line's CRC
    path.write_bytes(bytes(data))
    assert set(read_journal(store.journal)) == {"e0", "e2"}


def test_a_later_run_replaces_an_episodes_earlier_line(tmp_path: Path):
    for cost in (1.0, 2.0):  # a failure, then its retry
        store = ResultStore(tmp_path, "b")
        store.prepare()
        store.save({"episode_id": "e0", "index": 0, "cost": cost}, None)
        store.close()
    fresh = ResultStore(tmp_path, "b")
    fresh.prepare()
    assert fresh.consolidate(["e0"])["cost"].tolist() == [2.0]


# Cells of every type a row holds, the awkward floats and strings included.
ODD_ROW = {
    "episode_id": "odd",
    "index": 0,
    "nan": float("nan"),
    "inf": -float("inf"),
    "zero": -0.0,
    "tiny": 5e-324,
    "third": 1 / 3,
    "big": 2**62 + 1,
    "flag": True,
    "none": None,
    "text": 'ü\nline two\t"quoted"',
    "np_float": np.float64(0.1) + np.float64(0.2),
    "np_int": np.int64(-7),
}


def _plain(value):
    return value.item() if isinstance(value, np.generic) else value


def test_the_journal_gives_back_the_rows_cells_exactly(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    store.save(ODD_ROW, None)
    store.close()
    [(row, vehicles)] = read_journal(store.journal).values()
    assert vehicles is None and list(row) == list(ODD_ROW)
    for key, value in ODD_ROW.items():
        back, want = row[key], _plain(value)
        assert type(back) is type(want), key
        if isinstance(want, float):
            assert np.float64(back).tobytes() == np.float64(want).tobytes(), key
        else:
            assert back == want, key
    plain = {k: _plain(v) for k, v in ODD_ROW.items()}
    store.consolidate(["odd"], {"odd": plain})  # this run's rows, in memory
    from_memory = (store.dir / "episodes.parquet").read_bytes()
    ResultStore(tmp_path, "b").consolidate(["odd"])  # a later run's: from the journal
    assert (store.dir / "episodes.parquet").read_bytes() == from_memory


def test_consolidation_prefers_rows_in_memory_and_reads_the_others(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    rows = [{"episode_id": f"e{i}", "index": i, "cost": float(i)} for i in range(3)]
    for r in rows:
        store.save(r, None)
    store.close()
    known = {"e1": rows[1]}
    table = store.consolidate(["e0", "e1", "e2"], known)
    assert table.to_dict("records") == rows
    assert pd.read_parquet(store.dir / "episodes.parquet").equals(table)
    written = (store.dir / "episodes.parquet").read_bytes()
    resumed = ResultStore(tmp_path, "b")  # a later run: every row from the journal
    resumed.prepare()
    assert resumed.consolidate(["e0", "e1", "e2"]).equals(table)
    assert (store.dir / "episodes.parquet").read_bytes() == written


def test_a_log_encoded_by_a_worker_is_the_file_the_store_writes(tmp_path: Path):
    store = ResultStore(tmp_path, "b")
    store.prepare()
    store.save({"episode_id": "e0", "index": 0}, trajectory_table(ROWS))
    direct = (store.trajectories / "e0.parquet").read_bytes()
    store.save({"episode_id": "e0", "index": 0}, encode_trajectory(trajectory_table(ROWS), "e0"))
    assert (store.trajectories / "e0.parquet").read_bytes() == direct
    ids = pq.read_table(store.trajectories / "e0.parquet").column("episode_id").to_pylist()
    assert ids == ["e0"] * len(ROWS)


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
    store.close()
    for path in (_journal_file(store), store.trajectories / "e0.parquet"):
        assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    assert not list(store.dir.rglob(f"{TMP_PREFIX}*"))
    assert store.done() == {"e0"}
    assert [row for row, _ in read_journal(store.journal).values()] == [
        {"episode_id": "e0", "index": 0, "cost": 1.0}
    ]
