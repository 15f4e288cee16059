"""Batch runner: parallel speed-up and memory over a long batch (issue 6 targets).

1. Speed-up: the same 40-episode batch (MPC h = 5 s, 20 s COM episodes, 40 states of the
   normal grid) on 1 worker (the baseline) and on 2 workers; target >= 1.7x. Beside it, the
   same episodes in two bare processes without the runner: the speed-up the machine itself
   gives (on a shared machine, less than 2x), so the runner's own efficiency is visible.
2. Memory: a 500-episode batch (MPC h = 0.5 / 1 s, 5 s episodes, 250 seeded states); peak RSS of
   the batch process and of its workers after 50 and after 500 episodes; target: flat.

Usage: ``python benchmarks/batch_parallel.py [--episodes 40] [--skip-memory]``. Prints its
figures; asserts nothing. Run it on an otherwise idle machine: the speed-up is only as good as
the second core is free.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
import psutil

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.params import GRIDS, TRAINING_RANGE


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / f"{name}.toml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def _states_toml(states: np.ndarray) -> str:
    return "[" + ", ".join(f"[{e:.4f}, {ev:.4f}, {a:.4f}]" for e, ev, a in states) + "]"


def _raw_work(states: np.ndarray) -> float:
    """Episodes in a bare process, no batch runner: the machine's own baseline."""
    from sumo_acc.controllers import make_controller
    from sumo_acc.experiment import com_episode
    from sumo_acc.threads import single_threaded_blas

    with single_threaded_blas():
        ctrl = make_controller(MPCConfig(horizon=5.0))
        t0 = time.perf_counter()
        for x0 in states:
            com_episode(ctrl, x0)
        return time.perf_counter() - t0


def machine_speedup(n: int) -> float:
    """Two bare processes with n/2 episodes each against one with n: what the cores give."""
    states = GRIDS["normal"].states()[:n]
    ctx = multiprocessing.get_context("forkserver")
    walls = {}
    for k in (1, 2):
        with ctx.Pool(k) as pool:
            pool.map(_raw_work, [states[:1]] * k)  # start-up and imports outside the timing
            t0 = time.perf_counter()
            pool.map(_raw_work, np.array_split(states, k))
            walls[k] = time.perf_counter() - t0
    s = walls[1] / walls[2]
    print(
        f"  bare processes (no runner): 1 x {n} episodes {walls[1]:.2f} s, 2 x {n // 2} "
        f"{walls[2]:.2f} s: the machine gives {s:.2f}x"
    )
    return s


def speedup(folder: Path, n: int) -> None:
    """Wall time of an n-episode batch on 1 and 2 workers."""
    states = GRIDS["normal"].states()[:n]
    path = _write(
        folder,
        "speed",
        f"""
        [batch]
        name = "speed"
        trajectories = true
        [[scenarios]]
        name = "grid"
        kind = "com"
        x0 = {_states_toml(states)}
        [[controllers]]
        kind = "mpc"
        horizon = 5.0
        """,
    )
    spec = load_batch(path)
    walls = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        rep = run_batch(spec, folder / f"out{workers}", workers=workers, progress=False)
        walls[workers] = time.perf_counter() - t0
        assert rep.ran == n and rep.failed == 0
        per = rep.table["episode_wall_s"].mean()
        busy = rep.table["wall_s"].sum() / (workers * walls[workers])
        print(
            f"  {workers} worker(s): {walls[workers]:7.2f} s for {n} episodes "
            f"(mean episode {per:.2f} s; workers busy {100 * busy:.0f} % of the wall time; "
            f"load average {os.getloadavg()[0]:.2f})"
        )
    s = walls[1] / walls[2]
    verdict = "met" if s >= 1.7 else "NOT met"
    print(f"  speed-up 2 vs 1 workers: {s:.2f}x (target >= 1.7x: {verdict})")
    raw = machine_speedup(n)
    print(f"  runner efficiency vs the machine's own 2-process speed-up: {100 * s / raw:.0f} %")


def memory(folder: Path, n: int = 500) -> None:
    """Peak RSS of the batch process and its workers at 50 and n episodes."""
    rng = np.random.default_rng(0)
    states = TRAINING_RANGE.sample(rng, n // 2)
    path = _write(
        folder,
        "memory",
        f"""
        [batch]
        name = "memory"
        [params]
        episode_s = 5.0
        [[scenarios]]
        name = "random"
        kind = "com"
        x0 = {_states_toml(states)}
        [[controllers]]
        kind = "mpc"
        horizon = [0.5, 1.0]
        """,
    )
    spec = load_batch(path)
    me = psutil.Process(os.getpid())
    samples: dict[int, tuple[float, float]] = {}
    peak = {"main": 0.0, "workers": 0.0}
    count = [0]

    def sample(ep, outcome) -> None:
        count[0] += 1
        main = me.memory_info().rss / 2**20
        workers = sum(c.memory_info().rss for c in me.children(recursive=True)) / 2**20
        peak["main"] = max(peak["main"], main)
        peak["workers"] = max(peak["workers"], workers)
        if count[0] in (50, n):
            samples[count[0]] = (peak["main"], peak["workers"])

    t0 = time.perf_counter()
    rep = run_batch(spec, folder / "mem", workers=2, progress=False, on_result=sample)
    wall = time.perf_counter() - t0
    assert rep.ran == n
    print(f"  {n} episodes in {wall:.1f} s on 2 workers")
    for k, (main, workers) in sorted(samples.items()):
        print(
            f"  after {k:3d} episodes: peak RSS batch process {main:6.1f} MiB, "
            f"workers together {workers:6.1f} MiB"
        )
    if 50 in samples and n in samples:
        growth = samples[n][0] - samples[50][0]
        print(
            f"  batch process growth 50 -> {n}: {growth:+.1f} MiB; "
            f"workers {samples[n][1] - samples[50][1]:+.1f} MiB"
        )
    print(
        f"  ru_maxrss of the batch process: "
        f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.1f} MiB"
    )


def main() -> None:
    """Run both measurements."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=40)
    ap.add_argument("--skip-memory", action="store_true")
    args = ap.parse_args()
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        print(f"speed-up ({args.episodes} episodes, MPC h=5 s, 20 s COM episodes):")
        speedup(Path(tmp), args.episodes)
        if not args.skip_memory:
            print("memory (500 episodes):")
            memory(Path(tmp))
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
