"""The results store: logs straight from Python values, parts counted done only when whole."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

from sumo_acc.batch.store import ResultStore, load_trajectory, trajectory_table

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
