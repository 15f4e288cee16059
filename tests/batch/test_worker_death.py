"""A worker killed mid-episode costs that episode one attempt, and no other episode anything.

The victim is a SUMO episode whose route file becomes a named pipe once the batch is loaded:
the episode function blocks reading it, so the pipe having a reader is the victim's own signal
that its worker is inside the episode, and the worker stays there (the killer holds the pipe's
write end open, writing nothing) until it is killed. No timer is raced. The run that is let
through reads the route's text from the pipe, then the regular file again.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import threading
import time
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.batch import WorkerPool, load_batch, run_batch
from sumo_acc.paths import data_dir

from .conftest import KILL_BATCH

WAIT_S = 120.0  # the longest the killer waits for any one condition [s]
NETWORK = "../networks/highway.net.xml"  # the route file's network, relative to data_dir


class RouteGate:
    """A route file replaced by a named pipe: an episode reading it waits until let through."""

    def __init__(self, route: Path) -> None:
        self.route, self.text = route, route.read_bytes()
        self.fifo = route.with_name(route.name + ".fifo")
        os.mkfifo(self.fifo)
        route.unlink()
        os.link(self.fifo, route)  # the same pipe under the route's name

    def reader(self, deadline: float) -> int | None:
        """The pipe's write end once an episode has opened the route (None at ``deadline``).

        While this end is open and nothing is written, the episode waits in its read.
        """
        while time.monotonic() < deadline:
            try:
                return os.open(self.fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError as exc:
                if exc.errno != errno.ENXIO:  # ENXIO: no reader yet
                    raise
            time.sleep(0.001)
        return None

    def restore(self, fd: int | None) -> None:
        """The route a regular file again; the reader of ``fd`` (if any) gets the route's text."""
        tmp = self.route.with_name(self.route.name + ".tmp")
        tmp.write_bytes(self.text)
        os.replace(tmp, self.route)  # before the text: what the episode opens next is regular
        if fd is not None:
            os.set_blocking(fd, True)
            os.write(fd, self.text)
            os.close(fd)


class Killer(threading.Thread):
    """Kill -9 the worker running ``victim`` while it reads the gated route, ``kills`` times.

    The first kill waits until two episodes are stored (the other worker ran them meanwhile);
    each further kill hits the victim again, in the new worker that reruns it. After the last
    kill the victim's rerun (if any) is let through.
    """

    def __init__(
        self, pool: WorkerPool, stored: list[str], kills: int, gate: RouteGate, victim: str
    ) -> None:
        super().__init__(daemon=True)
        self.pool, self.stored, self.kills = pool, stored, kills
        self.gate, self.victim = gate, victim
        self.killed: list[tuple[int, str]] = []  # (pid, episode id)

    def _kill_one(self, deadline: float) -> bool:
        fd = self.gate.reader(deadline)
        if fd is None:
            return False
        try:
            while not self.killed and len(self.stored) < 2 and time.monotonic() < deadline:
                time.sleep(0.001)
            dead = {pid for pid, _ in self.killed}
            running = self.pool.running().items()
            pid = next(p for p, ep in running if ep == self.victim and p not in dead)
            os.kill(pid, signal.SIGKILL)
            self.killed.append((pid, self.victim))
            # the pool drops a dead worker once it has exited: its end of the pipe is closed,
            # so the next reader the gate sees is the rerun's
            while pid in self.pool.pids():
                if time.monotonic() > deadline:
                    return False
                time.sleep(0.001)
            return True
        finally:
            os.close(fd)

    def run(self) -> None:
        deadline = time.monotonic() + WAIT_S
        fd = None
        try:
            while len(self.killed) < self.kills:
                if not self._kill_one(deadline):
                    return
            if self.kills < 2:  # the rerun in a new worker: let it through
                fd = self.gate.reader(deadline)
        finally:
            self.gate.restore(fd)  # also when a wait failed: the batch then ends, no hang


def _killable_batch(tmp_path: Path) -> str:
    """KILL_BATCH with a SUMO victim first (worker 1 takes it, worker 2 the COM episodes)."""
    routes = data_dir("routes")
    text = (routes / "constant.rou.xml").read_text(encoding="utf-8")
    route = tmp_path / "victim.rou.xml"
    route.write_text(text.replace(NETWORK, str((routes / NETWORK).resolve())), encoding="utf-8")
    victim = f"""[[scenarios]]
name = "victim"
kind = "sumo"
route = "{route}"
duration_s = 2.0

"""
    grid = '[[scenarios]]\nname = "grid"'
    assert grid in KILL_BATCH
    return KILL_BATCH.replace(grid, victim + grid)


@pytest.mark.parametrize("kills", [1, 2])
def test_killed_worker_charges_only_its_episode(write, tmp_path: Path, stable, kills) -> None:
    spec = load_batch(write(_killable_batch(tmp_path))).reduced()
    episodes = spec.episodes()
    victim = episodes[0].id
    assert episodes[0].case.kind == "sumo" and len(episodes) > 2
    gate = RouteGate(tmp_path / "victim.rou.xml")
    stored: list[str] = []
    with WorkerPool(2) as pool:
        killer = Killer(pool, stored, kills, gate, victim)
        killer.start()
        rep = run_batch(
            spec,
            tmp_path / "killed",
            pool=pool,
            progress=False,
            on_result=lambda ep, outcome: stored.append(ep.id),
        )
        killer.join(timeout=5)
    assert len(killer.killed) == kills
    table = rep.table.set_index("episode_id")
    assert len(table) == len(episodes) and rep.ran == len(episodes)
    # the victim: charged once per kill (a second death ends it); every other: attempt 1
    assert table.loc[victim, "attempt"] == 2
    assert (table.drop(victim)["attempt"] == 1).all()
    assert (table.drop(victim)["status"] == "ok").all()
    manifest = json.loads((Path(rep.out_dir) / "batch.json").read_text())
    deaths = manifest["runs"][-1]["worker_deaths"]
    assert [(d["pid"], d["episode_id"], d["exitcode"]) for d in deaths] == [
        (pid, ep, -signal.SIGKILL) for pid, ep in killer.killed
    ]
    clean = run_batch(spec, tmp_path / "clean", workers=0, progress=False).table
    if kills == 1:  # rerun in a new worker: the same row as an uninterrupted run
        assert table.loc[victim, "status"] == "ok"
        assert table.loc[victim, "pid"] not in {pid for pid, _ in killer.killed}
        rows = rep.table.drop(columns="attempt")
        pd.testing.assert_frame_equal(stable(rows), stable(clean.drop(columns="attempt")))
    else:  # died twice: stored as failed, the rest as in an uninterrupted run
        assert table.loc[victim, "status"] == "failed" and rep.failed == 1
        assert "died while running this episode (twice)" in table.loc[victim, "error"]
        keep = rep.table["episode_id"] != victim
        rows, ref = stable(rep.table[keep]), stable(clean[keep])
        # the columns only the victim's summary has (SUMO's) are empty in every other row
        extra = [c for c in ref.columns if c not in rows.columns]
        assert ref[extra].isna().all().all()
        ref = ref.drop(columns=extra)
        # the failed row has no summary: the integer columns it leaves empty become floats
        pd.testing.assert_frame_equal(
            rows.drop(columns="attempt"), ref.drop(columns="attempt"), check_dtype=False
        )
