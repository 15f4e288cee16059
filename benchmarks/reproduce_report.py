"""The report build (``report.md``, tables, figures) of a baseline revision beside this tree.

Issue 16, item 5: the report is part of ``sumo-acc reproduce``'s time. Both revisions build the
report on the same stored results (``--results``, the folder of a ``reproduce`` run), in
alternating rounds so a change of machine load hits both alike; the baseline is exported with
``git archive`` and run through ``SUMO_ACC_ROOT``. Per build it prints the wall time of the
process, of its import of ``sumo_acc.report`` and of ``build_report`` itself (the figure
``sumo-acc reproduce`` prints), the CPU time of the build and its forked processes, the CPU of
its longest chain (the process's own and its busiest forked process's: about the wall of an
idle 2-core machine, and far less moved by the load than the wall; ``build path`` the same from
``build_report``'s start) and the load average before it; at the end whether both wrote the
same bytes: ``report.md`` and every table, and which figures differ in bytes and which in
pixels (decoded). With ``--profile`` it first runs this tree's report jobs one after the other
in this process and prints each one's CPU time and where it goes (the parts of
``benchmarks/reproduce_profile.py``: matplotlib, pandas, pyarrow under rows+log, ...), then the
two processes' schedule.

Usage: ``nice python benchmarks/reproduce_report.py --results DIR [--baseline REV] [--rounds 3]
[--profile]``
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from reproduce_profile import split
from reproduce_speed import ROOT, SessionCPU, export

# as ``sumo-acc reproduce`` times it: build_report's own wall, its imports before (pandas and
# pyarrow are loaded by then, by the batches)
_BUILD = (
    "import sys, time; from pathlib import Path; import pandas, pyarrow.parquet; "
    "t0 = time.perf_counter(); from sumo_acc.report import build_report; "
    "t1, c1 = time.perf_counter(), time.process_time(); "
    "build_report(Path(sys.argv[1]), Path(sys.argv[2])); "
    "print(t1 - t0, time.perf_counter() - t1, c1)"
)
COLUMNS = ("wall", "import", "build", "CPU", "path", "build path", "load")


def build(root: Path, results: Path, out: Path) -> dict[str, float]:
    """One report build of ``root``'s code on ``results`` into ``out``: wall, CPU [s], load."""
    env = dict(os.environ, SUMO_ACC_ROOT=str(root))
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-c", _BUILD, str(results), str(out)],
        env=env,
        cwd=root,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    sampler = SessionCPU(proc.pid)
    stdout, stderr = proc.communicate()
    wall = time.perf_counter() - t0
    cpu = sampler.stop()
    if proc.returncode != 0:
        raise SystemExit(f"{root}: report failed:\n{stderr[-3000:]}")
    imp, own, before = map(float, stdout.split()[-3:])
    forked = [c for pid, c in sampler.seen.items() if pid != proc.pid]
    path = sampler.seen.get(proc.pid, 0.0) + max(forked, default=0.0)
    return {
        "wall": wall,
        "import": imp,
        "build": own,
        "CPU": cpu,
        "path": path,
        "build path": path - before,  # the path after the imports: build_report's own
        "load": load,
    }


def same_bytes(a: Path, b: Path) -> str:
    """Whether two report folders hold the same files with the same bytes, as one line.

    ``report.md`` and the tables are judged apart from the figures, which a change of drawing
    (not of numbers) may alter: the line names the figures that differ.
    """
    fa = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    fb = {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    if fa != fb:
        return f"DIFFERENT files: {sorted(map(str, fa ^ fb))[:5]}"
    differ = [p for p in sorted(fa) if (a / p).read_bytes() != (b / p).read_bytes()]
    text = [str(p) for p in differ if p.parts[0] != "figures"]
    figs = [p for p in differ if p.parts[0] == "figures"]
    n_figs = sum(1 for p in fa if p.parts[0] == "figures")
    head = (
        f"DIFFERENT report.md or tables: {text[:5]}"
        if text
        else f"report.md and tables: same bytes ({len(fa) - n_figs} files)"
    )
    pixels = [p.name for p in figs if not same_pixels(a / p, b / p)]
    return (
        f"{head}; figures: {n_figs - len(figs)} of {n_figs} same bytes, "
        f"{n_figs - len(pixels)} of {n_figs} same pixels, pixels differ: {pixels}"
    )


def same_pixels(a: Path, b: Path) -> bool:
    """Whether two PNG files decode to the same image (size, mode and every pixel)."""
    import numpy as np
    from PIL import Image

    with Image.open(a) as ia, Image.open(b) as ib:
        return ia.size == ib.size and ia.mode == ib.mode and np.array_equal(ia, ib)


def profile_sections(results: Path, out: Path) -> None:
    """Each job of this tree's report run in turn here: CPU [s], its parts, the schedule.

    Prints the parent's parts (reading the results, planning the jobs), each job's CPU time
    (under cProfile, so inflated alike) and where it goes, then the longest process's CPU
    when two processes take the jobs in order as they come free, against the same jobs
    grouped by section and handed out in the sections' order (the build before the jobs).
    """
    from sumo_acc.report import render
    from sumo_acc.report.context import Context
    from sumo_acc.report.results import Results

    t0 = time.process_time()
    ctx = Context(Results(results), out)
    print(f"{'results loaded':36s}{time.process_time() - t0:8.2f} s CPU")
    t0 = time.process_time()
    todo = render.jobs(ctx)
    print(f"{'jobs planned':36s}{time.process_time() - t0:8.2f} s CPU ({len(todo)} jobs)")
    cpu: dict[str, float] = {}
    for job in todo:
        prof = cProfile.Profile()
        t0 = time.process_time()
        prof.runcall(job.run)
        cpu[job.name] = time.process_time() - t0
        parts = split(pstats.Stats(prof))
        total = sum(parts.values()) or 1.0
        top = sorted(parts.items(), key=lambda kv: -kv[1])
        shares = ", ".join(f"{k} {100 * v / total:.0f}%" for k, v in top if v >= 0.02 * total)
        print(f"{job.name[:36]:36s}{cpu[job.name]:8.2f} s CPU (profiled); {shares}")
    by_section = {
        sec: cpu[f"section {sec}"]
        + sum(cpu[f"figure {n}"] for n in ctx.elsewhere if _section_of(n) == sec)
        for sec, _, _ in render.SECTIONS
    }
    print(
        f"two processes: jobs longest first {greedy([cpu[j.name] for j in todo]):.2f} s; "
        f"one job per section in order {greedy(list(by_section.values())):.2f} s; "
        f"all jobs' CPU {sum(cpu.values()):.2f} s (profiled)"
    )


def _section_of(figure: str) -> str:
    """The section of a figure's name, e.g. ``sec4_5_ftp75`` -> ``4.5``."""
    return figure[3] + "." + figure[5]


def greedy(costs: list[float], workers: int = 2) -> float:
    """The longest process's time when ``workers`` take ``costs`` in order as they come free."""
    ends = [0.0] * workers
    for c in costs:
        ends[ends.index(min(ends))] += c
    return max(ends)


def main() -> None:
    """Export the baseline, build both reports in rounds, print the medians and the check."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, required=True, help="a reproduce run's results")
    ap.add_argument("--baseline", default="main", help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=3, help="builds per revision")
    ap.add_argument("--tree", type=Path, default=ROOT, help="project folder to measure")
    ap.add_argument("--profile", action="store_true", help="first profile this tree's sections")
    args = ap.parse_args()
    if args.profile:
        with tempfile.TemporaryDirectory(prefix="reproduce-report-profile-") as tmp:
            profile_sections(args.results, Path(tmp))
    with tempfile.TemporaryDirectory(prefix="reproduce-report-") as tmp:
        roots = {"baseline": export(args.baseline, Path(tmp) / "baseline"), "tree": args.tree}
        runs: dict[str, list[dict[str, float]]] = {name: [] for name in roots}
        for i in range(args.rounds):
            for name, root in roots.items():
                runs[name].append(build(root, args.results, Path(tmp) / f"{name}-{i}"))
                print(f"{name} round {i}: {runs[name][-1]['wall']:.2f} s", file=sys.stderr)
        print(f"report build on {args.results} (baseline {args.baseline}), {args.rounds} rounds")
        print(
            "medians; wall: the process; import: sumo_acc.report's; build: build_report's wall;"
            " path: CPU of the process and its busiest forked one (about the wall of an idle"
            " machine); build path: the same from build_report's start"
        )
        print("".ljust(10) + "".join(f"{k} [s]".rjust(16) for k in COLUMNS[:-1]) + "load".rjust(16))
        for name, rs in runs.items():
            med = [statistics.median(r[k] for r in rs) for k in COLUMNS]
            print(name.ljust(10) + "".join(f"{v:16.2f}" for v in med))
        for k in ("wall", "build", "CPU", "path", "build path"):
            ratio = statistics.median(r[k] for r in runs["baseline"]) / statistics.median(
                r[k] for r in runs["tree"]
            )
            print(f"baseline / tree {k}: {ratio:.2f}x")
        print(same_bytes(Path(tmp) / "baseline-0", Path(tmp) / "tree-0"))


if __name__ == "__main__":
    main()
