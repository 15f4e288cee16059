"""No orphans: a kill -9 of ``sumo-acc batch`` takes its workers, fork server and tracker along."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from sumo_acc.batch._lifetime import die_with, set_parent_death_signal
from sumo_acc.batch.store import JOURNAL

from .conftest import KILL_BATCH, batch_cmd, n_parts


def _stat(pid: int) -> list[str] | None:
    """Fields of /proc/<pid>/stat after the command name (state first), or None if gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()


def _live(pid: int) -> bool:
    fields = _stat(pid)
    return fields is not None and fields[0] not in ("Z", "X")  # a zombie has ended


def _processes() -> dict[int, list[str]]:
    found = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (fields := _stat(int(entry.name))) is not None:
            found[int(entry.name)] = fields
    return found


def _descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` in the parent tree."""
    procs = _processes()
    found: set[int] = set()
    todo = [pid]
    while todo:
        parent = todo.pop()
        kids = {p for p, f in procs.items() if int(f[1]) == parent and f[0] != "Z"}
        todo.extend(kids - found)
        found |= kids
    return found


def _in_session(sid: int) -> set[int]:
    """Live processes of session ``sid`` (the batch was started as a session leader)."""
    return {p for p, f in _processes().items() if int(f[3]) == sid and f[0] != "Z"}


def test_kill_9_of_the_batch_leaves_no_process_behind(write, tmp_path: Path) -> None:
    path = write(KILL_BATCH)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        batch_cmd(path, out),
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    try:
        # mid-batch: a result stored, both workers (grandchildren, under the fork server) busy
        while time.monotonic() < deadline:
            below = _descendants(proc.pid)
            workers = below - {p for p, f in _processes().items() if int(f[1]) == proc.pid}
            if n_parts(out / "killme" / JOURNAL) >= 1 and len(workers) >= 2:
                break
            assert proc.poll() is None, "the batch ended before it could be killed"
            time.sleep(0.02)
        assert len(below) >= 4, below  # fork server, resource tracker, 2 workers
        os.kill(proc.pid, signal.SIGKILL)  # the batch process only, not its group
    finally:
        proc.wait(timeout=30)
    assert n_parts(out / "killme" / JOURNAL) < 12, "the kill must land mid-batch"
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and (any(_live(p) for p in below) or _in_session(proc.pid)):
        time.sleep(0.05)
    survivors = {p for p in below if _live(p)} | _in_session(proc.pid)
    for pid in survivors:  # do not leave them to the next test
        os.kill(pid, signal.SIGKILL)
    assert not survivors, f"still alive 5 s after the kill: {sorted(survivors)}"


def _watchdog() -> None:
    die_with(os.getppid())  # the parent is the watched process: the watchdog thread only


def _kernel() -> None:
    assert set_parent_death_signal()


@pytest.mark.parametrize("guard", [_watchdog, _kernel], ids=["watchdog", "pdeathsig"])
def test_a_guarded_process_ends_with_its_parent(tmp_path: Path, guard) -> None:
    # A middle process forks a guarded child, then is killed: the child must end too.
    pid_file = tmp_path / "child.pid"
    middle = os.fork()
    if middle == 0:
        try:
            if os.fork() == 0:
                guard()
                pid_file.write_text(str(os.getpid()))
            while True:
                time.sleep(1)
        finally:
            os._exit(0)
    try:
        deadline = time.monotonic() + 10
        while not pid_file.exists() or not pid_file.read_text():
            assert time.monotonic() < deadline
            time.sleep(0.01)
        child = int(pid_file.read_text())
        assert _live(child)
    finally:
        os.kill(middle, signal.SIGKILL)
        os.waitpid(middle, 0)
    deadline = time.monotonic() + 5
    while _live(child) and time.monotonic() < deadline:
        time.sleep(0.01)
    assert not _live(child)
