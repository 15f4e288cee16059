"""kill -9 in the middle of a batch, then the same command again: nothing lost, nothing doubled."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pandas as pd

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.batch.store import JOURNAL

from .conftest import KILL_BATCH, batch_cmd, n_parts


def test_kill_9_then_resume_equals_uninterrupted_run(write, tmp_path: Path, stable) -> None:
    path = write(KILL_BATCH)
    out = tmp_path / "killed"
    cmd = batch_cmd(path, out)
    proc = subprocess.Popen(
        cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    journal = out / "killme" / JOURNAL
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            if n_parts(journal) >= 3:
                break
            assert proc.poll() is None, proc.stderr.read().decode()
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGKILL)  # the batch and its workers, mid-episode
    finally:
        proc.wait(timeout=30)
        proc.stderr.close()
    n_killed = n_parts(journal)
    assert 3 <= n_killed < 12, "the kill must land mid-batch"

    resumed = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    spec = load_batch(path).reduced()
    after = pd.read_parquet(out / "killme" / "episodes.parquet")
    assert len(after) == 12 and after["episode_id"].is_unique
    assert not any(p.name.startswith(".tmp-") for p in (out / "killme").rglob("*"))
    assert sorted(p.name for p in journal.iterdir()) == ["0001.jsonl", "0002.jsonl"]
    assert len(after) == n_parts(journal)

    reference = run_batch(spec, tmp_path / "clean", workers=0, progress=False).table
    pd.testing.assert_frame_equal(stable(after), stable(reference))


def test_ctrl_c_stops_cleanly_and_resumes(write, tmp_path: Path) -> None:
    path = write(KILL_BATCH)
    out = tmp_path / "interrupted"
    cmd = batch_cmd(path, out)
    proc = subprocess.Popen(
        cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    journal = out / "killme" / JOURNAL
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if n_parts(journal) >= 2:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal does
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "run the same command again to resume" in err and "Traceback" not in err
    stored = len(pd.read_parquet(out / "killme" / "episodes.parquet"))
    assert 2 <= stored <= 12
    resumed = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{stored} already done" in resumed.stderr
    after = pd.read_parquet(out / "killme" / "episodes.parquet")
    assert len(after) == 12 and after["episode_id"].is_unique
