"""The results store records its layout version and refuses to mix layouts."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from sumo_acc.batch.store import (
    JOURNAL,
    SCHEMA,
    SCHEMA_VERSION,
    ResultStore,
    load_episodes,
    read_journal,
)
from sumo_acc.errors import UserInputError

ROOT = Path(__file__).resolve().parents[2]


def _store_one(tmp_path: Path) -> ResultStore:
    store = ResultStore(tmp_path, "b")
    store.prepare()
    store.save({"episode_id": "e1", "index": 0, "cost": 1.0}, None)
    store.consolidate(["e1"])
    return store


def test_new_store_records_its_version_and_resumes(tmp_path):
    store = _store_one(tmp_path)
    assert json.loads((store.dir / SCHEMA).read_text()) == {"schema_version": SCHEMA_VERSION}
    ResultStore(tmp_path, "b").prepare()  # the same layout resumes
    assert load_episodes(store.dir)["cost"].tolist() == [1.0]


@pytest.mark.parametrize("old", [None, SCHEMA_VERSION - 1, SCHEMA_VERSION + 1])
def test_other_layout_is_refused_with_what_to_do(tmp_path, old):
    store = _store_one(tmp_path)
    if old is None:  # written before the version was recorded
        (store.dir / SCHEMA).unlink()
    else:
        (store.dir / SCHEMA).write_text(json.dumps({"schema_version": old}))
    found = 1 if old is None else old
    for action in (ResultStore(tmp_path, "b").prepare, lambda: load_episodes(store.dir)):
        with pytest.raises(UserInputError, match=f"layout version {found}.*rerun") as err:
            action()
        assert "\n" not in str(err.value)
    assert read_journal(store.dir / JOURNAL)["e1"][0]["cost"] == 1.0  # nothing deleted


def test_report_on_an_old_layout_is_one_line_and_exit_2(tmp_path):
    store = ResultStore(tmp_path, "sec4_1_single")
    store.prepare()
    store.save({"episode_id": "e1", "index": 0, "cost": 1.0, "status": "ok"}, None)
    store.consolidate(["e1"])
    (store.dir / SCHEMA).unlink()
    proc = subprocess.run(
        [sys.executable, str(ROOT / "analysis" / "report.py"), "--results", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "layout version 1" in proc.stderr


def test_batch_resume_into_an_old_layout_is_one_line_and_exit_2(tmp_path):
    batch = tmp_path / "one.toml"
    batch.write_text(
        '[batch]\nname = "one"\n[[scenarios]]\nname = "s"\nkind = "com"\nx0 = [5.0, 5.0, 0.0]\n'
        '[[controllers]]\nkind = "mpc"\n[[plants]]\nkind = "com"\n'
    )
    cmd = ["sumo-acc", "batch", str(batch), "--out", str(tmp_path / "r"), "--workers", "1"]
    assert subprocess.run(cmd, capture_output=True, text=True).returncode == 0
    (tmp_path / "r" / "one" / SCHEMA).unlink()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "layout version 1" in proc.stderr
