"""Where ``sumo-acc reproduce`` (4.1-4.5) spends its CPU: per section, controller and plant.

Issue 16, item 5. Every episode of the section files (or every ``--every``-th one of each
group of more than 12, scaled up to the group's size) runs in this process, one at a time,
through the batch engine's own :func:`sumo_acc.batch.runner.execute`, and its CPU time
(``process_time``, less sensitive to a loaded machine than wall time) is added to its group
(section, controller kind, plant kind). A second pass runs ``--profiled`` episodes per group
under cProfile and splits their time into parts by where the code lives: the controller (its
module, the solvers, CasADi, numba, torch), the plant (``sumo_acc.plants``), SUMO
(``sumo_acc.traffic``, libsumo), the loop (loop, observation, sensor, safety) and the row and
log building (batch engine, pyarrow). Time in C functions (numpy, libsumo calls) goes to the
part of the Python function that called them. With ``--results DIR`` (the folder of a
``reproduce`` run) also the report build on those results, split the same way (matplotlib,
pandas, the rest).

The sum of the groups is the CPU the workers spend; on 2 cores the sections' wall time cannot
drop below half of it plus the report and the start-up.

Usage: ``nice python benchmarks/reproduce_profile.py [--every 5] [--profiled 2] [--results DIR]``
"""

from __future__ import annotations

import argparse
import collections
import cProfile
import pstats
import sys
import tempfile
import time
from pathlib import Path

from sumo_acc.batch.parsing import load_batch
from sumo_acc.batch.runner import execute
from sumo_acc.commands.reproduce import EXPERIMENTS
from sumo_acc.paths import data_dir

SECTIONS = ("4.1", "4.2", "4.3", "4.4", "4.5")
_RUN_ALL = 12  # groups this small run whole (the drive cycles differ in length)

# part of the run -> path fragments of the Python code that counts as it (first match wins)
PARTS = (
    ("plant", ("sumo_acc/plants",)),
    ("SUMO", ("sumo_acc/traffic", "libsumo", "sumo_acc/batch/scenarios", "sumo_acc/scene")),
    (
        "controller",
        ("sumo_acc/controllers", "casadi", "numba", "torch", "sumo_acc/rl", "stable_baselines3"),
    ),
    ("loop", ("sumo_acc/loop", "sumo_acc/observation", "sumo_acc/sensor", "sumo_acc/safety")),
    ("rows+log", ("sumo_acc/batch", "pyarrow", "sumo_acc/provenance")),
    ("matplotlib", ("matplotlib", "PIL")),
    ("pandas", ("pandas",)),
)


def part_of(filename: str) -> str | None:
    """The part a Python source file belongs to (None: a C function, or unclassified)."""
    if filename.startswith("~") or filename.startswith("<"):
        return None
    for part, fragments in PARTS:
        if any(f in filename for f in fragments):
            return part
    return "other"


def split(stats: pstats.Stats) -> dict[str, float]:
    """Self time [s] per part; a C function's time goes to its callers' parts (by their share)."""
    out: collections.Counter[str] = collections.Counter()
    table = stats.stats  # type: ignore[attr-defined]
    for func, (_cc, _nc, tt, _ct, callers) in table.items():
        part = part_of(func[0])
        if part is not None:
            out[part] += tt
            continue
        total = sum(c[3] for c in callers.values()) or 1.0
        for caller, c in callers.items():
            owner = part_of(caller[0]) or "other"
            out[owner] += tt * c[3] / total
        if not callers:
            out["other"] += tt
    return dict(out)


def groups(sections: tuple[str, ...]) -> dict[tuple[str, str, str], list]:
    """The episodes of each section, by (section, controller kind, plant kind)."""
    out: dict[tuple[str, str, str], list] = collections.defaultdict(list)
    for exp in EXPERIMENTS:
        if exp.section not in sections:
            continue
        spec = load_batch(data_dir("experiments") / exp.file)
        for ep in spec.episodes():
            out[(exp.section, ep.controller.kind, ep.plant.kind)].append(ep)
    return out


def cpu_pass(eps_by_group: dict, every: int) -> dict[tuple[str, str, str], tuple[float, int]]:
    """CPU [s] of each group (scaled from the sample), and the group's size.

    The first episode of each controller in the sample builds it (as in a worker, once): its
    time counts once, the others' are scaled up to the rest of the group.
    """
    out = {}
    for key, eps in eps_by_group.items():
        sample = eps if len(eps) <= _RUN_ALL else eps[::every]
        built: set = set()
        once = scaled = 0.0
        for ep in sample:
            t0 = time.process_time()
            execute(ep)
            cpu = time.process_time() - t0
            if ep.controller.spec in built:
                scaled += cpu
            else:
                built.add(ep.controller.spec)
                once += cpu
        rest = len(sample) - len(built)
        out[key] = (once + (scaled * (len(eps) - len(built)) / rest if rest else 0.0), len(eps))
        print(f"{key}: {out[key][0]:.2f} s CPU for {len(eps)} episodes", file=sys.stderr)
    return out


def profile_pass(eps_by_group: dict, n: int) -> dict[tuple[str, str, str], dict[str, float]]:
    """The parts (fractions) of the first ``n`` episodes' time per group, under cProfile."""
    out = {}
    for key, eps in eps_by_group.items():
        prof = cProfile.Profile()
        for ep in eps[:n]:
            prof.runcall(execute, ep)
        parts = split(pstats.Stats(prof))
        total = sum(parts.values()) or 1.0
        out[key] = {k: v / total for k, v in parts.items()}
    return out


def report_pass(results: Path, out: Path) -> tuple[float, dict[str, float]]:
    """Wall [s] of the report build on ``results`` and its parts (fractions, under cProfile)."""
    from sumo_acc.report.render import build_report

    t0 = time.perf_counter()
    build_report(results, out / "plain")
    wall = time.perf_counter() - t0
    prof = cProfile.Profile()
    prof.runcall(build_report, results, out / "profiled")
    parts = split(pstats.Stats(prof))
    total = sum(parts.values()) or 1.0
    return wall, {k: v / total for k, v in parts.items()}


def _fmt(parts: dict[str, float]) -> str:
    top = sorted(parts.items(), key=lambda kv: -kv[1])
    return ", ".join(f"{k} {100 * v:.0f}%" for k, v in top if v >= 0.02)


def main() -> None:
    """Run the passes and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=5, help="run every k-th episode of a group")
    ap.add_argument("--profiled", type=int, default=2, help="episodes per group under cProfile")
    ap.add_argument("--only", nargs="+", default=list(SECTIONS), help="sections")
    ap.add_argument("--results", type=Path, default=None, help="a reproduce run's results")
    args = ap.parse_args()
    by_group = groups(tuple(args.only))
    cpu = cpu_pass(by_group, args.every)
    parts = profile_pass(by_group, args.profiled)
    total = sum(c for c, _ in cpu.values())
    print(f"episode CPU by group (every {args.every}th episode, scaled), parts under cProfile")
    print(f"{'group':28s}{'episodes':>9s}{'CPU [s]':>9s}{'share':>7s}  parts")
    for key, (c, n) in sorted(cpu.items(), key=lambda kv: -kv[1][0]):
        name = " ".join(key)
        print(f"{name:28s}{n:9d}{c:9.2f}{100 * c / total:6.0f}%  {_fmt(parts[key])}")
    print(f"{'all episodes':28s}{sum(n for _, n in cpu.values()):9d}{total:9.2f}")
    print(f"on 2 cores at best {total / 2:.1f} s of section wall time")
    if args.results is not None:
        with tempfile.TemporaryDirectory(prefix="reproduce-profile-") as tmp:
            wall, report_parts = report_pass(args.results, Path(tmp))
        print(f"report build on {args.results}: {wall:.2f} s wall; {_fmt(report_parts)}")


if __name__ == "__main__":
    main()
