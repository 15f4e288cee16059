"""Where ``MPC.act()`` spends its time inside ``reproduce``'s episodes (issue 16, items 2 and 5).

``benchmarks/mpc_speed.py`` times one 200-step episode from the single state of section 4.1,
whose solves are mostly steady-state ones (0-1 Newton iterations); the grids of sections 4.2
and 4.3 and the drive cycles of 4.5 start from or meet large errors. This script runs the MPC
episodes of three groups through the batch engine's own :func:`sumo_acc.batch.runner.execute`,
in a process warmed up as a batch worker is (``sumo_acc.batch._warm``: the compiled kernel
loaded, so the MPC's auto mode runs it from the first solve):

- ``4.2 normal``: the normal grid, COM plant, h = 5 s;
- ``4.3 delayed``: the normal grid behind a 0.2 s plant delay, delay-unaware MPC;
- ``4.5 hwfet``: the HWFET drive cycle in SUMO, HFM plant.

Each layer of the call is timed by a wrapper (``process_time``: CPU time): ``MPC.act``, the Newton
shooting's ``solve`` and ``shifted``, ``NewtonSolver.solve`` and the numba kernel itself. It
prints per group: act() per step (mean, median, p90), Newton iterations per solve (mean and
distribution), the kernel's time split by a least-squares fit of time against iterations over
the warm-started solves into a fixed part per call and a part per iteration, the time outside
the kernel per step by layer, and the cold (first) solve of each episode. The wrappers' own
cost is measured and subtracted.

With ``--baseline REV`` the same measurement runs for a ``git archive`` of ``REV`` (through
``SUMO_ACC_ROOT``) in alternating rounds with this tree, each in a fresh process, and the act()
time per step of both is printed side by side, with a check that every episode's closed-loop
cost is the same (1e-12 relative).

Usage: ``nice python benchmarks/mpc_episode_cost.py [--episodes 10] [--baseline REV]
[--rounds 2]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# group label -> (section, scenario, plant delay or None for any, episodes: None = --episodes)
GROUPS = {
    "4.2 normal": ("4.2", "normal", 0.0, None),
    "4.3 delayed": ("4.3", "normal", 0.2, None),
    "4.5 hwfet": ("4.5", "cycles", None, 1),
}
ITER_BINS = (0, 1, 2, 3, 4, 5, 10)  # lower edges of the iteration-count bins


_COLD = [False]
# CPU time of this process (libsumo runs in it): on a shared machine wall time would count the
# time other processes hold the core
_clock = (
    time.process_time
)  # whether the solve running now is a cold one (set by the shooting's wrapper)


class Timed:
    """A callable wrapper that records each call's wall time [s], result and whether cold."""

    def __init__(self, fn: Any, warm_arg: int | None = None) -> None:
        self.fn = fn
        self.warm_arg = warm_arg  # the position of the warm start (None: not this layer's)
        self.times: list[float] = []
        self.cold: list[bool] = []
        self.outs: list[Any] = []

    def __getattr__(self, name: str) -> Any:  # a numba dispatcher's attributes (signatures)
        return getattr(self.fn, name)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        """Call the wrapped function, timing it."""
        if self.warm_arg is not None:
            _COLD[0] = len(args) <= self.warm_arg or args[self.warm_arg] is None
        self.cold.append(_COLD[0])
        t0 = _clock()
        out = self.fn(*args, **kwargs)
        self.times.append(_clock() - t0)
        self.outs.append(out)
        return out


def _method(cls: type, name: str, timer: Timed) -> None:
    """Replace ``cls.name`` by a method that runs through ``timer``."""
    timer.fn = getattr(cls, name)

    def wrapped(self: Any, *args: Any, **kwargs: Any) -> Any:
        return timer(self, *args, **kwargs)

    setattr(cls, name, wrapped)


def install() -> dict[str, Timed]:
    """Warm up as a batch worker, then wrap each layer of act(); the timers by layer."""
    os.environ["SUMO_ACC_WARM"] = "mpc"
    import sumo_acc.batch._warm  # noqa: F401 - warms on import
    from sumo_acc.controllers import _newton, _newton_kernels, _shooting, mpc

    timers = {
        "act": Timed(None),
        "shooting.solve": Timed(None, warm_arg=2),  # (self, x0, warm): None is a cold solve
        "shifted": Timed(None),
        "newton.solve": Timed(None),
        "kernel": Timed(_newton_kernels.dense_solve),
    }
    _method(mpc.MPC, "act", timers["act"])
    _method(_shooting.NewtonShooting, "solve", timers["shooting.solve"])
    _method(_shooting.NewtonShooting, "shifted", timers["shifted"])
    _method(_newton.NewtonSolver, "solve", timers["newton.solve"])
    _newton_kernels.dense_solve = timers["kernel"]  # read by NewtonSolver when it is built
    for name in getattr(_newton_kernels, "ACT_KERNELS", ()):  # whole-step kernels, if any
        timers[f"kernel:{name}"] = Timed(getattr(_newton_kernels, name))
        setattr(_newton_kernels, name, timers[f"kernel:{name}"])
    return timers


def wrapper_cost() -> float:
    """The wall time [s] a :class:`Timed` layer adds to a call (measured on a no-op)."""
    plain = Timed(lambda: None)
    nested = Timed(plain)
    for _ in range(20000):
        nested()
    return max(float(np.median(nested.times)) - float(np.median(plain.times)), 0.0)


def episodes_of(label: str, count: int) -> list[Any]:
    """The group's first ``count`` MPC episodes (or the group's own count)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from reproduce_profile import groups

    section, scenario, delay, own = GROUPS[label]
    out = []
    for (_sec, kind, _plant), eps in groups((section,)).items():
        for ep in eps:
            if kind != "mpc" or ep.case.config()["scenario"] != scenario:
                continue
            if delay is None or getattr(ep.plant.spec, "delay", 0.0) == delay:
                out.append(ep)
    return out[: own or count]


def _fit(times: np.ndarray, iters: np.ndarray) -> tuple[float, float]:
    """Least squares time = fixed + per_iteration * iterations; (fixed, per_iteration) [s]."""
    if iters.size < 2 or np.ptp(iters) == 0:
        return float(times.mean()) if times.size else 0.0, 0.0
    slope, intercept = np.polyfit(iters, times, 1)
    return float(intercept), float(slope)


def _kernel_calls(timers: dict[str, Timed]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time [s], iterations and coldness of every kernel call (dense or whole-step kernel)."""
    times: list[float] = []
    iters: list[int] = []
    cold: list[bool] = []
    for name, t in timers.items():
        if name.startswith("kernel"):
            times += t.times
            iters += [int(o[3]) for o in t.outs]
            cold += t.cold
    return np.array(times), np.array(iters), np.array(cold, dtype=bool)


def summarise(timers: dict[str, Timed], steps: int, overhead: float) -> dict[str, Any]:
    """The figures of one group from its timers (each layer less the wrappers inside it)."""
    act = np.array(timers["act"].times)
    k_t, k_it, k_cold = _kernel_calls(timers)
    solves = timers["shooting.solve"]
    cold = np.array(solves.cold, dtype=bool)
    solve_t = np.array(solves.times)
    solve_it = np.array([o.iterations for o in solves.outs])
    fixed, per_it = _fit(k_t[~k_cold], k_it[~k_cold])
    total = {k: float(np.sum(t.times)) for k, t in timers.items()}
    calls = {k: len(t.times) for k, t in timers.items()}
    kernel_total = float(k_t.sum())
    inner = {  # time in the layer itself, less its timed callees and their wrappers
        "act() body": total["act"]
        - total["shooting.solve"]
        - total["shifted"]
        - overhead * (calls["shooting.solve"] + calls["shifted"]),
        "shooting.solve body": total["shooting.solve"]
        - total["newton.solve"]
        - overhead * calls["newton.solve"],
        "NewtonSolver.solve body": total["newton.solve"] - kernel_total - overhead * k_t.size,
        "shifted": total["shifted"],
    }
    hist = np.histogram(solve_it[~cold], bins=[*ITER_BINS, 10**9])[0]
    return {
        "steps": steps,
        "act_mean_us": 1e6 * float(act.mean()),
        "act_median_us": 1e6 * float(np.median(act)),
        "act_p90_us": 1e6 * float(np.percentile(act, 90)),
        "iters_mean": float(solve_it[~cold].mean()),
        "iters_hist": (hist / max(hist.sum(), 1)).tolist(),
        "kernel_per_step_us": 1e6 * kernel_total / steps,
        "kernel_fixed_us": 1e6 * fixed,
        "kernel_per_iter_us": 1e6 * per_it,
        "outside_us": {k: 1e6 * v / steps for k, v in inner.items()},
        "cold_us": 1e6 * float(solve_t[cold].mean()) if cold.any() else 0.0,
        "cold_iters": float(solve_it[cold].mean()) if cold.any() else 0.0,
        "cold_per_step_us": 1e6 * float(solve_t[cold].sum()) / steps,
    }


def measure(count: int) -> dict[str, Any]:
    """Run each group's episodes in this process; figures and episode costs per group."""
    timers = install()
    from sumo_acc.batch.runner import execute

    overhead = wrapper_cost()
    out: dict[str, Any] = {"wrapper_us": 1e6 * overhead, "load": os.getloadavg()[0]}
    for label in GROUPS:
        eps = episodes_of(label, count)
        execute(eps[0])  # builds and caches the controller outside the timed calls
        for t in timers.values():
            t.times.clear(), t.cold.clear(), t.outs.clear()
        costs, steps = [], 0
        cpu0 = time.process_time()
        for ep in eps:
            outcome = execute(ep)
            costs.append(float(outcome.record["cost"]))
            steps += int(outcome.record["steps"])
        cpu = time.process_time() - cpu0
        out[label] = summarise(timers, steps, overhead) | {"costs": costs, "cpu_s": cpu}
    return out


def _row(label: str, r: dict[str, Any]) -> list[str]:
    hist = " ".join(f"{100 * h:.0f}" for h in r["iters_hist"])
    parts = ", ".join(f"{k} {v:.1f}" for k, v in r["outside_us"].items())
    return [
        f"{label}: {r['steps']} steps, CPU {r['cpu_s']:.2f} s",
        f"  act() CPU per step [us]: mean {r['act_mean_us']:.1f}, median {r['act_median_us']:.1f}, "
        f"p90 {r['act_p90_us']:.1f}",
        f"  Newton iterations per warm solve: mean {r['iters_mean']:.2f}; share [%] with "
        f"{', '.join(map(str, ITER_BINS[:-2]))}, 5-9, 10+ iterations: {hist}",
        f"  kernel: {r['kernel_per_step_us']:.1f} us per step = {r['kernel_fixed_us']:.1f} "
        f"fixed per call + {r['kernel_per_iter_us']:.1f} per iteration (fit on warm solves)",
        f"  outside the kernel per step [us]: {parts}",
        f"  cold first solve: {r['cold_us']:.0f} us, {r['cold_iters']:.0f} iterations "
        f"({r['cold_per_step_us']:.1f} us per step of the episode)",
    ]


def report(res: dict[str, Any]) -> None:
    """Print one tree's breakdown."""
    print(
        f"(wrapper cost {res['wrapper_us']:.2f} us per layer, subtracted; load {res['load']:.2f})"
    )
    for label in GROUPS:
        print("\n".join(_row(label, res[label])))


def run_tree(root: Path, count: int, cache: Path) -> dict[str, Any]:
    """:func:`measure` in a fresh process on the project at ``root``."""
    env = dict(os.environ, SUMO_ACC_ROOT=str(root), NUMBA_CACHE_DIR=str(cache))
    cmd = [sys.executable, str(Path(__file__).resolve()), "--measure", "--episodes", str(count)]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=root, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"{root}: measurement failed:\n{proc.stderr[-3000:]}")
    result: dict[str, Any] = json.loads(proc.stdout.strip().splitlines()[-1])
    return result


def compare(args: argparse.Namespace) -> None:
    """Alternate this tree and the baseline revision; print act() per step and the check."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from reproduce_speed import export, precompile

    with tempfile.TemporaryDirectory(prefix="mpc-episode-cost-") as tmp:
        trees = {"this tree": ROOT, args.baseline: export(args.baseline, Path(tmp) / "base")}
        caches = {name: Path(tmp) / f"cache{i}" for i, name in enumerate(trees)}
        for name, root in trees.items():
            precompile(root, caches[name])
        runs: dict[str, list[dict[str, Any]]] = defaultdict(list)
        for _ in range(args.rounds):
            for name, root in trees.items():
                runs[name].append(run_tree(root, args.episodes, caches[name]))
    report(runs["this tree"][-1])
    loads = [r["load"] for rs in runs.values() for r in rs]
    print(
        f"\nact() per step [us], mean over the group's steps, best of {args.rounds} rounds "
        f"(load {min(loads):.2f}-{max(loads):.2f})"
    )
    print(f"{'group':14s}{args.baseline:>14s}{'this tree':>12s}{'ratio':>8s}  closed-loop costs")
    for label in GROUPS:
        base = min(r[label]["act_mean_us"] for r in runs[args.baseline])
        mine = min(r[label]["act_mean_us"] for r in runs["this tree"])
        a = np.array(runs[args.baseline][0][label]["costs"])
        b = np.array(runs["this tree"][0][label]["costs"])
        rel = float(np.max(np.abs(a - b) / np.abs(a)))
        check = "equal" if rel <= 1e-12 else "DIFFERENT"
        print(
            f"{label:14s}{base:14.1f}{mine:12.1f}{base / mine:8.2f}  {check} "
            f"(largest relative difference {rel:.1e})"
        )


def main() -> None:
    """Measure this tree (``--measure``: print JSON) or compare it with a baseline revision."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=10, help="episodes per grid group")
    ap.add_argument("--baseline", default=None, help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=2, help="rounds per revision (best kept)")
    ap.add_argument("--measure", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    from sumo_acc.threads import single_threaded_blas

    if args.measure:
        with single_threaded_blas():
            print(json.dumps(measure(args.episodes)))
    elif args.baseline:
        compare(args)
    else:
        with single_threaded_blas():
            report(measure(args.episodes))


if __name__ == "__main__":
    main()
