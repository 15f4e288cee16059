"""CLI start-up: whole-process wall time of ``sumo-acc`` commands beside ``python -c pass``.

Issue 10, item 16. Each command runs as a fresh process ``--repeats`` times (default 5), in turn
with the others so that a change of machine load hits them alike; the median is printed with its
ratio to ``python -c pass`` measured in the same run, and the target. The median CPU time (user +
system) of each process is printed too: on a loaded machine it moves less than the wall time.
Commands:

- ``sumo-acc --help`` (target 0.3 s): building the parser only;
- ``sumo-acc episode --controller mpc --x0 5 5 0`` (target 0.6 s): a 20 s COM episode, Newton MPC;
- ``sumo-acc episode --controller drl --x0 5 5 0`` (target 0.6 s): the shipped agent from its npz.

``--compare ROOT`` adds the same commands run from another checkout of the project (e.g. the
revision before the start-up work), through ``SUMO_ACC_ROOT``, in the same rounds.
``--importtime`` adds, per command, the modules whose import took longest (``python -X
importtime``, cumulative, one run), which says where the time goes.

Bytecode: where ``PYTHONDONTWRITEBYTECODE`` is set (this workplace sets it), Python writes no
``.pyc`` files, so every module of an editable install is compiled from source at every start;
the first line of the output says which case applies. ``--bytecode`` runs the children as a
default Python does (bytecode written and read, in a temporary ``PYTHONPYCACHEPREFIX`` so the
checkouts stay clean; the warm-up run writes it).

Usage: ``python benchmarks/cli_startup.py [--repeats 5] [--importtime] [--compare ROOT]
[--bytecode]``
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

QUIET_PYTHON_S = 0.03  # ``python -c pass`` on the quiet 2-core machine of the issue [s]

_SUBPACKAGES = {"scipy.linalg", "gymnasium.envs.registration", "numpy.linalg"}

CASES: tuple[tuple[str, tuple[str, ...], float | None], ...] = (
    ("python -c pass", ("-c", "pass"), None),
    ("sumo-acc --help", ("-m", "sumo_acc.cli", "--help"), 0.3),
    (
        "episode mpc",
        ("-m", "sumo_acc.cli", "episode", "--controller", "mpc", "--x0", "5", "5", "0"),
        0.6,
    ),
    (
        "episode drl",
        ("-m", "sumo_acc.cli", "episode", "--controller", "drl", "--x0", "5", "5", "0"),
        0.6,
    ),
)


def _command(args: tuple[str, ...]) -> list[str]:
    # The console script when installed (what a user runs), else the module.
    script = shutil.which("sumo-acc")
    if args[:2] == ("-m", "sumo_acc.cli") and script:
        return [script, *args[2:]]
    return [sys.executable, *args]


def _child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(
    args: tuple[str, ...], root: str | None = None, env: dict[str, str] | None = None
) -> tuple[float, float]:
    """Wall and CPU time [s] of one process running ``args`` (``SUMO_ACC_ROOT=root`` if given)."""
    env = dict(os.environ if env is None else env)
    if root:
        env["SUMO_ACC_ROOT"] = root
    cpu0, t0 = _child_cpu(), time.perf_counter()
    subprocess.run(
        _command(args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env
    )
    return time.perf_counter() - t0, _child_cpu() - cpu0


def child_env(bytecode: bool, cache_dir: str) -> dict[str, str]:
    """The children's environment: this one, or with bytecode written and read (``--bytecode``)."""
    env = dict(os.environ)
    if bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = cache_dir
    return env


def importtime(args: tuple[str, ...], top: int = 10) -> list[tuple[str, float]]:
    """The ``top`` packages by cumulative import time [s], with the project's own modules.

    A package's figure includes what it imports first (gymnasium's includes numpy's).
    """
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", *args], capture_output=True, text=True, check=True
    )
    rows = []
    for line in proc.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \| *(\S+)", line)
        name = m.group(2) if m else ""
        if m and ("." not in name or name.startswith("sumo_acc.") or name in _SUBPACKAGES):
            rows.append((name, int(m.group(1)) / 1e6))
    return sorted(rows, key=lambda r: -r[1])[:top]


def measure(
    runs: list, repeats: int, env: dict[str, str]
) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Wall and CPU times [s] per run name, after one warm-up each (file cache, bytecode)."""
    walls: dict[str, list[float]] = {name: [] for name, *_ in runs}
    cpus: dict[str, list[float]] = {name: [] for name, *_ in runs}
    for _name, argv, _, root in runs:
        timed(argv, root, env)
    for _ in range(repeats):
        for name, argv, _, root in runs:
            w, c = timed(argv, root, env)
            walls[name].append(w)
            cpus[name].append(c)
    return walls, cpus


def report(runs: list, walls: dict[str, list[float]], cpus: dict[str, list[float]]) -> None:
    """Print the table: medians, ratio to ``python -c pass``, targets and verdicts."""
    base = statistics.median(walls["python -c pass"])
    scale = base / QUIET_PYTHON_S
    print(
        f"python -c pass takes {base:.3f} s here, {scale:.1f}x the issue's quiet-machine "
        f"{QUIET_PYTHON_S} s; 'scaled' = the target times that factor"
    )
    head = f"{'command':<26} {'median s':>9} {'min s':>7} {'cpu s':>7} {'x python':>9}"
    print(f"{head} {'target s':>9} {'scaled s':>9}  verdict (absolute / scaled)")
    for name, _, target, _root in runs:
        med = statistics.median(walls[name])
        cpu = statistics.median(cpus[name])
        row = f"{name:<26} {med:9.3f} {min(walls[name]):7.3f} {cpu:7.3f} {med / base:9.1f}"
        if target is None:
            print(row)
            continue
        verdict = (
            f"{'met' if med < target else 'MISSED'} / {'met' if med < target * scale else 'MISSED'}"
        )
        print(f"{row} {target:9.1f} {target * scale:9.2f}  {verdict}")


def main() -> None:
    """Measure and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--importtime", action="store_true")
    ap.add_argument("--compare", default=None, metavar="ROOT", help="another checkout")
    ap.add_argument(
        "--bytecode", action="store_true", help="children write and read bytecode (a temp cache)"
    )
    args = ap.parse_args()
    load = os.getloadavg()
    runs = [(name, argv, target, None) for name, argv, target in CASES]
    if args.compare:
        runs += [(f"{n} (compare)", a, None, args.compare) for n, a, _ in CASES[1:]]
    with tempfile.TemporaryDirectory(prefix="cli-startup-pyc-") as cache_dir:
        env = child_env(args.bytecode, cache_dir)
        walls, cpus = measure(runs, args.repeats, env)
    print(
        f"load average at start {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores"
    )
    cached = "PYTHONDONTWRITEBYTECODE" not in env
    print(
        "bytecode: "
        + (
            "written and read (as a default Python)"
            if cached
            else "not written (PYTHONDONTWRITEBYTECODE is set): the project's modules are "
            "compiled at every start"
        )
    )
    report(runs, walls, cpus)
    if args.importtime:
        for name, argv, _ in CASES[1:]:
            print(f"\n{name}: slowest imports (cumulative s)")
            for module, seconds in importtime(argv):
                print(f"  {module:<40} {seconds:.3f}")


if __name__ == "__main__":
    main()
