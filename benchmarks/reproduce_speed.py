"""``sumo-acc reproduce`` (4.1-4.5): wall and CPU time of a baseline revision beside this tree.

Issue 16, item 5 (target: under 30 s on 2 cores, the same numbers). The baseline revision
(default ``047f0dc``) is exported with ``git archive`` into a temporary folder and run through
``SUMO_ACC_ROOT``, in the same rounds as the working tree, so a change of machine load hits both
alike. Each round runs each revision once; per run it prints the wall time of every section
(``reproduce.json``), of the report, of the whole process and of its serial phases (start-up to
the first line, the gap before the report, the exit after it), the CPU time (user + sys) of
the process and all its descendants (the batch workers), which is less sensitive to a loaded
machine than wall time, and of the batch process alone (sampled like the others: its rusage
holds what it waited for); and the load average before the run.

numba's compiled kernels (the MPC's Newton, the HFM step) are cached on disk. Each revision
gets its own empty cache folder (``NUMBA_CACHE_DIR``), so its first round includes the
compilation ("cold") and the later rounds load the cache ("warm", the usual case after the
first run). The results of the two revisions are compared at the end (the same numbers: every
result column and every trajectory, timings aside).

A baseline that runs more episodes than the tree (e.g. more DRL agents in a section) is compared
on the tree's episodes, matched by episode id, and so are the report's tables of 4.1-4.5 (the
baseline's rows and columns of the tree's methods; wall-time columns aside).

Usage: ``nice python benchmarks/reproduce_speed.py [--baseline 047f0dc] [--rounds 2] [--tree DIR]
[--only 4.1 4.2 ...]`` (``--tree``: measure another copy of the project, e.g. a ``git archive``
of a branch, instead of this working tree; ``--only``: the sections, default 4.1-4.5).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
SECTIONS = ("4.1", "4.2", "4.3", "4.4", "4.5")
TARGET_S = 30.0  # issue 16, item 5: 4.1-4.5 with the report, 2 cores
# columns that hold timings, hosts or process ids, not results
_TIMING = ("wall", "solve_s", "_us_", "build_s", "started_utc", "pid", "host", "git_revision")


def export(revision: str, into: Path) -> Path:
    """``git archive`` of ``revision`` unpacked into ``into`` (a project folder)."""
    into.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", revision], capture_output=True, check=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


class SessionCPU:
    """CPU time [s] of every process of one session, sampled from /proc (Linux).

    The batch workers are forked by multiprocessing's fork server, which nobody waits for, so
    their time never reaches ``RUSAGE_CHILDREN``; the command runs in a session of its own and
    every process of it is sampled until it ends (at most one sampling interval lost each).
    """

    def __init__(self, sid: int, interval: float = 0.1) -> None:
        self.sid, self.interval = sid, interval
        self.seen: dict[int, float] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _sample(self) -> None:
        tick = os.sysconf("SC_CLK_TCK")
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                fields = stat.read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[3]) == self.sid:  # fields after the name: state ppid pgrp session
                cpu = (int(fields[11]) + int(fields[12])) / tick  # utime stime
                pid = int(stat.parent.name)
                self.seen[pid] = max(self.seen.get(pid, 0.0), cpu)

    def _loop(self) -> None:
        while not self._stop.wait(self.interval):
            self._sample()

    def stop(self) -> float:
        """Stop sampling; the session's CPU time [s]."""
        self._stop.set()
        self._thread.join()
        return sum(self.seen.values())


# Compiles (or loads) the numba kernels a reproduce run calls, with the API both revisions have.
_PRECOMPILE = """
import numpy as np
from sumo_acc.controllers._shooting import NewtonShooting
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius.params import HFMConfig
for method in ("dense", "riccati"):
    NewtonShooting(5, ACCParams(), method=method, compiled=True).solve(np.array([5.0, 5.0, 0.0]))
plant = make_plant(HFMConfig(), ACCParams())
plant.reset(EgoState(0.0, 10.0, 0.0))
plant.step(0.5)
"""


def precompile(root: Path, cache: Path) -> float:
    """Fill ``root``'s numba cache (untimed rounds then start warm); the wall time [s]."""
    env = dict(os.environ, SUMO_ACC_ROOT=str(root), NUMBA_CACHE_DIR=str(cache))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", _PRECOMPILE], env=env, check=True, cwd=root)
    return time.perf_counter() - t0


def run(
    root: Path, out: Path, cache: Path, sections: tuple[str, ...] = SECTIONS
) -> dict[str, float]:
    """One ``sumo-acc reproduce --only SECTIONS`` from ``root``: its timings [s]."""
    env = dict(os.environ, SUMO_ACC_ROOT=str(root), NUMBA_CACHE_DIR=str(cache))
    env["PYTHONUNBUFFERED"] = "1"  # each line as it is printed, to time the phases
    cmd = [sys.executable, "-m", "sumo_acc", "reproduce", "--out", str(out), "--no-progress"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [*cmd, "--only", *sections],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=root,
        start_new_session=True,
    )
    sampler = SessionCPU(proc.pid)
    lines: list[tuple[float, str]] = []  # stdout's lines with their time since the start [s]
    reader = threading.Thread(target=_stamp, args=(proc.stdout, t0, lines), daemon=True)
    reader.start()
    stderr = proc.stderr.read() if proc.stderr is not None else ""
    reader.join()
    proc.wait()
    wall = time.perf_counter() - t0
    stdout = "\n".join(line for _, line in lines)
    session_cpu = sampler.stop()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{root}: reproduce failed:\n{stderr[-3000:]}")
    meta = json.loads((out / "reproduce.json").read_text())
    times = {f"[{e['section']}]": float(e["wall_s"]) for e in meta["experiments"]}
    report = [ln for ln in stdout.splitlines() if ln.startswith("report: ")]
    times["report"] = float(report[-1].rsplit("(", 1)[1].split(" s)")[0]) if report else 0.0
    waited = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    # the batch process's own CPU: its rusage as a child also holds what it waited for (the
    # report's forked sections; and, once it waits for the fork server's exit, the workers)
    main_cpu = sampler.seen.get(proc.pid, 0.0)
    return {
        **times,
        **_phases(lines, times["report"], wall),
        "process wall": wall,
        "CPU all procs": max(session_cpu, waited),
        "CPU main proc": main_cpu,
        "load (1 min)": load,
    }


def _stamp(stream: Any, t0: float, into: list[tuple[float, str]]) -> None:
    """Read ``stream`` line by line, each with its time since ``t0`` [s]."""
    for line in stream:
        into.append((time.perf_counter() - t0, line.rstrip("\n")))


def _phases(lines: list[tuple[float, str]], report_s: float, wall: float) -> dict[str, float]:
    """The serial phases of a run [s].

    To the first line (start-up), from the last section's end to the report's start (the table,
    ``reproduce.json``), and from the report's line to the end of the process and of everything
    holding its output (the exit).
    """
    first = next((t for t, line in lines if line.startswith("[")), math.nan)
    done = [t for t, line in lines if line.startswith("[") and "] done in" in line]
    report = [t for t, line in lines if line.startswith("report: ")]
    end = done[-1] if done else math.nan
    gap = report[-1] - report_s - end if report else math.nan
    return {
        "start-up": first,
        "gap": gap,
        "exit": wall - report[-1] if report else wall - end,
    }


def _results(folder: Path) -> dict[str, pd.DataFrame]:
    """Every result table and trajectory under ``folder``, timing columns dropped."""
    out = {}
    for path in sorted(folder.glob("*/episodes.parquet")) + sorted(
        folder.glob("*/trajectories/*.parquet")
    ):
        df = pd.read_parquet(path)
        keep = [c for c in df.columns if not any(t in c for t in _TIMING)]
        out[str(path.relative_to(folder))] = df[keep].reset_index(drop=True)
    return out


def same_numbers(a: Path, b: Path, exact: bool = False) -> str:
    """Whether ``b``'s results equal ``a``'s (1e-12 relative) for every episode ``b`` ran.

    ``a`` may hold more episodes (matched by episode id, their position in the batch aside); the
    line counts them. ``exact``: to the bit instead (a change that claims to compute the same
    floats in the same order).
    """
    ra, rb = _results(a), _results(b)
    if not set(rb) <= set(ra):
        return f"DIFFERENT files: {sorted(set(rb) - set(ra))[:5]}"
    more = len([n for n in ra if n not in rb])
    for name, df in rb.items():
        other = ra[name]
        if name.endswith("episodes.parquet") and len(other) > len(df):
            more += len(other) - len(df)
            other = other.set_index("episode_id").loc[df["episode_id"]].reset_index()
            # an episode's position in its batch moves when the batch runs fewer episodes
            df, other = df.drop(columns="index"), other.drop(columns="index")
            # a column only some episodes fill is stored only when one of them ran
            other = other[[c for c in other if c in df or other[c].notna().any()]]
        if set(other.columns) != set(df.columns):
            return f"DIFFERENT columns in {name}: {sorted(set(other.columns) ^ set(df.columns))}"
        try:
            pd.testing.assert_frame_equal(
                df, other[df.columns], check_exact=exact, rtol=0.0 if exact else 1e-12
            )
        except AssertionError as exc:
            return f"DIFFERENT in {name}: {str(exc).splitlines()[0]}"
    how = "to the bit" if exact else "to 1e-12 relative"
    return (
        f"same numbers: {len(rb)} tables and trajectories equal {how} (timings aside); the "
        f"baseline has {more} episode rows and trajectories more"
    )


def same_tables(a: Path, b: Path) -> str:
    """Whether ``b``'s report tables of 4.1-4.5 equal ``a``'s rows and columns of its methods."""
    names = sorted(p.name for p in (b / "report" / "tables").glob("sec4_[1-5].csv"))
    for name in names:
        ta, tb = (pd.read_csv(d / "report" / "tables" / name) for d in (a, b))
        if "method" in tb:
            ta = ta[ta["method"].isin(set(tb["method"]))].reset_index(drop=True)
        cols = [c for c in tb.columns if "time [s]" not in c]  # 4.1's episode wall times
        try:
            pd.testing.assert_frame_equal(tb[cols], ta[cols], check_exact=True)
        except (AssertionError, KeyError) as exc:
            return f"DIFFERENT report table {name}: {str(exc).splitlines()[0]}"
    return f"same report tables: {', '.join(names)} (the tree's methods)"


def _print(rows: dict[str, dict[str, float]]) -> None:
    keys = list(next(iter(rows.values())))
    names = list(rows)
    print("".ljust(16) + "".join(n.rjust(22) for n in names))
    for k in keys:
        print(k.ljust(16) + "".join(f"{rows[n][k]:22.2f}" for n in names))


def main() -> None:
    """Export the baseline, run both revisions in rounds, print the table and the check."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="047f0dc", help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=2, help="rounds (the first is cold)")
    ap.add_argument(
        "--precompile",
        action="store_true",
        help="compile each revision's kernels first (untimed): every round is warm",
    )
    ap.add_argument(
        "--tree",
        type=Path,
        default=ROOT,
        help="project folder to measure against the baseline (default: this working tree)",
    )
    ap.add_argument("--only", nargs="+", default=list(SECTIONS), help="the sections to run")
    ap.add_argument("--keep", type=Path, default=None, help="keep the results in this folder")
    args = ap.parse_args()
    sections = tuple(args.only)
    with tempfile.TemporaryDirectory(prefix="reproduce-speed-") as tmp:
        base = export(args.baseline, Path(tmp) / "baseline")
        roots = {f"baseline {args.baseline}": base, "working tree": args.tree.resolve()}
        rows: dict[str, dict[str, float]] = {}
        outs: dict[str, Path] = {}
        for name, root in roots.items() if args.precompile else ():
            wall = precompile(root, Path(tmp) / f"numba-{name.split()[0]}")
            print(f"{name}: kernels compiled in {wall:.1f} s (untimed)", file=sys.stderr)
        for i in range(args.rounds):
            kind = "cold" if i == 0 and not args.precompile else "warm"
            for name, root in roots.items():
                label = f"{name.split()[0]} {kind}{i if i > 1 or args.precompile else ''}"
                out = (args.keep or Path(tmp)) / f"out-{i}-{name.split()[0]}"
                cache = Path(tmp) / f"numba-{name.split()[0]}"
                rows[label] = run(root, out, cache, sections)
                outs[name] = out
                print(f"{label}: {rows[label]['process wall']:.1f} s", file=sys.stderr)
        print(f"sumo-acc reproduce --only {' '.join(sections)} (with the report), seconds;")
        print(f"target {TARGET_S:g} s wall; cold = numba compiles, warm = loads its cache")
        _print(rows)
        print(same_numbers(*outs.values()))
        print(same_numbers(*outs.values(), exact=True))
        print(same_tables(*outs.values()))


if __name__ == "__main__":
    main()
