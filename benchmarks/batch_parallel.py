"""Batch runner: parallel speed-up and memory over a long batch (issue 6 targets).

1. Speed-up: the same 40-episode batch (MPC h = 5 s, 20 s COM episodes, 40 states of the
   normal grid) on 1 worker (the baseline) and on 2 workers; target >= 1.7x.
2. Memory: a 500-episode batch (MPC h = 0.5 / 1 s, 5 s episodes, 250 seeded states); peak RSS of
   the batch process and of its workers after 50 and after 500 episodes; target: flat.

Usage: ``python benchmarks/batch_parallel.py [--episodes 40] [--skip-memory]``. Prints its
figures; asserts nothing. Run it on an otherwise idle machine: the speed-up is only as good as
the second core is free.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
import psutil

from sumo_acc.batch import load_batch, run_batch
from sumo_acc.params import GRIDS, TRAINING_RANGE


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / f"{name}.toml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def _states_toml(states: np.ndarray) -> str:
    return "[" + ", ".join(f"[{e:.4f}, {ev:.4f}, {a:.4f}]" for e, ev, a in states) + "]"


def speedup(folder: Path, n: int) -> None:
    """Wall time of an n-episode batch on 1 and 2 workers."""
    states = GRIDS["normal"].states()[:n]
    path = _write(folder, "speed", f"""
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
        """)
    spec = load_batch(path)
    walls = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        rep = run_batch(spec, folder / f"out{workers}", workers=workers, progress=False)
        walls[workers] = time.perf_counter() - t0
        assert rep.ran == n and rep.failed == 0
        per = rep.table["episode_wall_s"].mean()
        busy = rep.table["wall_s"].sum() / (workers * walls[workers])
        print(f"  {workers} worker(s): {walls[workers]:7.2f} s for {n} episodes "
              f"(mean episode {per:.2f} s; workers busy {100 * busy:.0f} % of the wall time; "
              f"load average {os.getloadavg()[0]:.2f})")
    s = walls[1] / walls[2]
    verdict = "met" if s >= 1.7 else "NOT met"
    print(f"  speed-up 2 vs 1 workers: {s:.2f}x (target >= 1.7x: {verdict})")
    print("  (a mean episode that gets slower with 2 workers means the second core was not free:"
          " the speed-up is bounded by the CPU the machine can give, not by the runner)")


def memory(folder: Path, n: int = 500) -> None:
    """Peak RSS of the batch process and its workers at 50 and n episodes."""
    rng = np.random.default_rng(0)
    states = TRAINING_RANGE.sample(rng, n // 2)
    path = _write(folder, "memory", f"""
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
        """)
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
        print(f"  after {k:3d} episodes: peak RSS batch process {main:6.1f} MiB, "
              f"workers together {workers:6.1f} MiB")
    if 50 in samples and n in samples:
        growth = samples[n][0] - samples[50][0]
        print(f"  batch process growth 50 -> {n}: {growth:+.1f} MiB; "
              f"workers {samples[n][1] - samples[50][1]:+.1f} MiB")
    print(f"  ru_maxrss of the batch process: "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.1f} MiB")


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
