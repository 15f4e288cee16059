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

Each layer of the call is timed by a wrapper (``thread_time``: CPU time): ``MPC.act``, the Newton
shooting's ``solve`` and ``shifted``, ``NewtonSolver.solve`` and the numba kernel itself. It
prints per group: act() per step (mean, median, p90), Newton iterations per solve (mean and
distribution), the kernel's time split by a least-squares fit of time against iterations over
the warm-started solves into a fixed part per call and a part per iteration, the time outside
the kernel per step by layer, and the cold (first) solve of each episode. The wrappers' own
cost is measured and subtracted.

With ``--baseline REV`` the same measurement runs for a ``git archive`` of ``REV`` (through
``SUMO_ACC_ROOT``) in alternating rounds with this tree (and, with ``--riccati``, this tree with
the MPC on the Riccati method, the fast option whose rounding differs), each in a fresh process
with its own numba cache, filled before the rounds, and the act() CPU per step and the episodes'
CPU of each are printed side by side, with each episode's closed-loop cost compared with the
baseline's (equal: within 1e-12 relative).

Usage: ``nice python benchmarks/mpc_episode_cost.py [--episodes 10] [--baseline REV]
[--rounds 2] [--riccati]``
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


_COLD = [False]  # whether the running solve is a cold one (set by the shooting wrappers)
_STACK: list[list[float]] = []  # per running timed call: [its timed callees' time, their count]
# CPU time of this thread (libsumo and BLAS run in it, single-threaded): on a shared machine
# wall time would count the time other processes hold the core
_clock = time.thread_time


class Timed:
    """A callable wrapper recording each call's CPU time [s], its own share, result and coldness.

    The own share ("self" time) is the call's time less that of the timed calls inside it, so
    the layers add up to the outermost one whatever calls whatever (the revisions differ).
    """

    def __init__(self, fn: Any, warm_arg: int | None = None) -> None:
        self.fn = fn
        self.warm_arg = warm_arg  # the position of the warm start (None: not this layer's)
        self.times: list[float] = []
        self.own: list[float] = []
        self.cold: list[bool] = []
        self.outs: list[Any] = []

    def __getattr__(self, name: str) -> Any:  # a numba dispatcher's attributes (signatures)
        return getattr(self.fn, name)

    def clear(self) -> None:
        """Forget the calls recorded so far."""
        for records in (self.times, self.own, self.cold, self.outs):
            records.clear()

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        """Call the wrapped function, timing it."""
        if self.warm_arg is not None:
            _COLD[0] = len(args) <= self.warm_arg or args[self.warm_arg] is None
        self.cold.append(_COLD[0])
        _STACK.append([0.0, 0.0])
        t0 = _clock()
        out = self.fn(*args, **kwargs)
        elapsed = _clock() - t0
        inner, calls = _STACK.pop()
        self.times.append(elapsed)
        self.own.append(elapsed - inner - calls * OVERHEAD[0])
        if _STACK:
            _STACK[-1][0] += elapsed
            _STACK[-1][1] += 1
        self.outs.append(out)
        return out


OVERHEAD = [0.0]  # a Timed layer's own cost [s] (measured by wrapper_cost)


def _method(cls: type, name: str, timer: Timed) -> None:
    """Replace ``cls.name`` by a method that runs through ``timer``."""
    timer.fn = getattr(cls, name)

    def wrapped(self: Any, *args: Any, **kwargs: Any) -> Any:
        return timer(self, *args, **kwargs)

    setattr(cls, name, wrapped)


# (layer, module, class or None for a module function, attribute, warm-start position)
LAYERS = (
    ("act", "mpc", "MPC", "act", None),
    ("NewtonShooting.step", "_shooting", "NewtonShooting", "step", 2),
    ("NewtonShooting.solve", "_shooting", "NewtonShooting", "solve", 2),
    ("NewtonShooting.shifted", "_shooting", "NewtonShooting", "shifted", None),
    ("NewtonSolver.step", "_newton", "NewtonSolver", "step", None),
    ("NewtonSolver.solve", "_newton", "NewtonSolver", "solve", None),
    ("kernel dense_step", "_newton_kernels", None, "dense_step", None),
    ("kernel dense_solve", "_newton_kernels", None, "dense_solve", None),
)


def install(act_only: bool = False) -> dict[str, Timed]:
    """Warm up as a batch worker, then wrap each layer of act() this revision has; the timers.

    The kernels are replaced in their module before any controller is built: NewtonSolver
    reads them from there when it is built.
    """
    os.environ["SUMO_ACC_WARM"] = "mpc"
    import importlib

    import sumo_acc.batch._warm  # noqa: F401 - warms on import

    timers = {}
    for layer, module, cls_name, attr, warm_arg in LAYERS[:1] if act_only else LAYERS:
        mod = importlib.import_module(f"sumo_acc.controllers.{module}")
        owner = getattr(mod, cls_name) if cls_name else mod
        if not hasattr(owner, attr):
            continue
        timers[layer] = Timed(getattr(owner, attr), warm_arg)
        if cls_name:
            _method(owner, attr, timers[layer])
        else:
            setattr(owner, attr, timers[layer])
    return timers


def wrapper_cost() -> float:
    """The CPU time [s] a :class:`Timed` layer adds to a call (measured on a no-op)."""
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


def _kernel_calls(timers: dict[str, Timed]) -> tuple[np.ndarray, ...]:
    """CPU time [s], iterations, status code and coldness of every kernel call."""
    times: list[float] = []
    iters: list[int] = []
    codes: list[int] = []
    cold: list[bool] = []
    for name, t in timers.items():
        if name.startswith("kernel"):
            times += t.times
            iters += [int(o[3]) for o in t.outs]
            codes += [int(o[2]) for o in t.outs]
            cold += t.cold
    return np.array(times), np.array(iters), np.array(codes), np.array(cold, dtype=bool)


def _cold_solves(timers: dict[str, Timed]) -> tuple[np.ndarray, np.ndarray]:
    """CPU time [s] and Newton iterations of the cold (first) solves of the episodes."""
    solve = timers["NewtonShooting.solve"]
    cold = np.array(solve.cold, dtype=bool)
    times = np.array(solve.times)[cold] if cold.any() else np.zeros(0)
    iters = np.array([o.iterations for o, c in zip(solve.outs, cold, strict=True) if c])
    return times, iters


def summarise(timers: dict[str, Timed], steps: int) -> dict[str, Any]:
    """The figures of one group from its timers (act() only, if only act() is timed)."""
    act = np.array(timers["act"].times)
    if len(timers) == 1:
        return {"steps": steps, "act_mean_us": 1e6 * float(act.mean())}
    k_t, k_it, k_code, k_cold = _kernel_calls(timers)
    from sumo_acc.controllers._newton_kernels import STATUS

    warm_codes = k_code[~k_cold]
    status = {text: float(np.mean(warm_codes == i)) for i, (text, _) in enumerate(STATUS)}
    fixed, per_it = _fit(k_t[~k_cold], k_it[~k_cold])
    cold_t, cold_it = _cold_solves(timers)
    # each layer's own CPU per step (they add up to act()'s), cold solves included
    own = {name: 1e6 * float(np.sum(t.own)) / steps for name, t in timers.items() if t.times}
    hist = np.histogram(k_it[~k_cold], bins=[*ITER_BINS, 10**9])[0]
    return {
        "steps": steps,
        "act_mean_us": 1e6 * float(act.mean()),
        "act_median_us": 1e6 * float(np.median(act)),
        "act_p90_us": 1e6 * float(np.percentile(act, 90)),
        "iters_mean": float(k_it[~k_cold].mean()),
        "iters_hist": (hist / max(hist.sum(), 1)).tolist(),
        "status": status,
        "kernel_fixed_us": 1e6 * fixed,
        "kernel_per_iter_us": 1e6 * per_it,
        "own_us": own,
        "cold_us": 1e6 * float(cold_t.mean()) if cold_t.size else 0.0,
        "cold_iters": float(cold_it.mean()) if cold_it.size else 0.0,
        "cold_per_step_us": 1e6 * float(cold_t.sum()) / steps,
    }


def force_method(method: str) -> None:
    """Build every MPC with the Newton ``method`` (e.g. the Riccati option) instead of its own."""
    from sumo_acc.controllers import mpc

    build = mpc.MPC.__init__

    def init(self: Any, *args: Any, **kwargs: Any) -> None:
        build(self, *args, **{**kwargs, "newton_method": method})

    mpc.MPC.__init__ = init  # type: ignore[method-assign]


def measure(count: int, act_only: bool = False, method: str | None = None) -> dict[str, Any]:
    """Run each group's episodes in this process; figures and episode costs per group."""
    timers = install(act_only)
    if method is not None:
        force_method(method)
    from sumo_acc.batch.runner import execute

    OVERHEAD[0] = wrapper_cost()
    out: dict[str, Any] = {"wrapper_us": 1e6 * OVERHEAD[0], "load": os.getloadavg()[0]}
    for label in GROUPS:
        eps = episodes_of(label, count)
        execute(eps[0])  # builds and caches the controller outside the timed calls
        for t in timers.values():
            t.clear()
        costs, steps = [], 0
        cpu0 = time.process_time()
        for ep in eps:
            outcome = execute(ep)
            costs.append(float(outcome.record["cost"]))
            steps += int(outcome.record["steps"])
        cpu = time.process_time() - cpu0
        out[label] = summarise(timers, steps) | {"costs": costs, "cpu_s": cpu}
    return out


def blas_floor(n: int = 50, reps: int = 2000) -> dict[str, float]:
    """CPU [us] of the BLAS/LAPACK calls of one dense iteration (all n inputs free), compiled.

    The calls the dense kernel makes, each timed in a compiled loop of ``reps``: dsyrk of the
    scaled 2n x n block, dpotrf + dpotrs of the n x n system (with the copy of H they
    overwrite), the gradient's dgemv, and one line-search trial's dgemv and two ddot. With
    identical iterates these are the calls an iteration has to make (docs/mpc.md, "Choosing a
    method").
    """
    from numba import njit

    from sumo_acc.controllers import _newton_kernels as kn
    from sumo_acc.controllers._condensed import CondensedProblem
    from sumo_acc.params import ACCParams

    @njit(cache=False)
    def run(part, reps, m, b, h0, h, g, u, z, q, grad, lib):  # noqa: PLR0913
        sc = kn._scalars()
        for _ in range(reps):
            if part == 0:
                kn._gram(lib[2], sc, b, h)
            elif part == 1:
                h[:, :] = h0
                g[:] = grad
                kn._cholesky_solve(lib[3], lib[4], sc, h, g)
            elif part == 2:
                kn._matvec(lib[0], sc, m, q, grad, False)
            else:
                kn._matvec(lib[0], sc, m, u, z, True)
                kn._dot(lib[1], sc, q, z)
                kn._dot(lib[1], sc, grad, u)

    pr = CondensedProblem(n, ACCParams())
    rng = np.random.default_rng(0)
    b = np.ascontiguousarray(pr._m_dense * rng.uniform(0.5, 2.0, (2 * n, 1)))
    h0 = b.T @ b + np.eye(n)
    arrays = (pr.M, b, h0, np.empty((n, n)), np.empty(n), rng.uniform(-1, 1, n))
    arrays += (np.empty(3 * n), rng.uniform(-1, 1, 3 * n), rng.uniform(-1, 1, n))
    out = {}
    for part, name in enumerate(("dsyrk", "dpotrf+dpotrs", "gradient dgemv", "trial dgemv+ddot")):
        run(part, 1, *arrays, kn.BLAS_LAPACK)  # compile
        t0 = _clock()
        run(part, reps, *arrays, kn.BLAS_LAPACK)
        out[name] = 1e6 * (_clock() - t0) / reps
    return out


def _row(label: str, r: dict[str, Any]) -> list[str]:
    hist = " ".join(f"{100 * h:.0f}" for h in r["iters_hist"])
    parts = ", ".join(f"{k} {v:.1f}" for k, v in r["own_us"].items() if not k.startswith("kernel"))
    kernel = sum(v for k, v in r["own_us"].items() if k.startswith("kernel"))
    return [
        f"{label}: {r['steps']} steps, CPU {r['cpu_s']:.2f} s",
        f"  act() CPU per step [us]: mean {r['act_mean_us']:.1f}, median {r['act_median_us']:.1f}, "
        f"p90 {r['act_p90_us']:.1f}",
        f"  Newton iterations per warm solve: mean {r['iters_mean']:.2f}; share [%] with "
        f"{', '.join(map(str, ITER_BINS[:-2]))}, 5-9, 10+ iterations: {hist}; ends [%]: "
        + ", ".join(f"{k} {100 * v:.1f}" for k, v in r["status"].items() if v),
        f"  kernel: {kernel:.1f} us per step; per warm call {r['kernel_fixed_us']:.1f} "
        f"fixed + {r['kernel_per_iter_us']:.1f} per iteration (least-squares fit)",
        f"  outside the kernel, own CPU per step [us]: {parts}",
        f"  cold first solve: {r['cold_us']:.0f} us, {r['cold_iters']:.0f} iterations "
        f"({r['cold_per_step_us']:.1f} us per step of the episode)",
    ]


def report(res: dict[str, Any]) -> None:
    """Print one tree's breakdown, and the BLAS calls' share of an iteration."""
    print(
        f"(wrapper cost {res['wrapper_us']:.2f} us per layer, subtracted; load {res['load']:.2f})"
    )
    for label in GROUPS:
        print("\n".join(_row(label, res[label])))
    floor = blas_floor()
    parts = ", ".join(f"{k} {v:.1f}" for k, v in floor.items())
    print(
        f"BLAS/LAPACK calls of one dense iteration at n = 50 [us CPU]: {parts}; "
        f"with one line-search trial {sum(floor.values()):.1f}"
    )


def run_tree(root: Path, count: int, cache: Path, method: str | None = None) -> dict[str, Any]:
    """:func:`measure` (act() only) in a fresh process on the project at ``root``."""
    env = dict(os.environ, SUMO_ACC_ROOT=str(root), NUMBA_CACHE_DIR=str(cache))
    script = str(Path(__file__).resolve())
    cmd = [sys.executable, script, "--measure", "--act-only", "--episodes", str(count)]
    cmd += ["--newton-method", method] if method else []
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=root, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"{root}: measurement failed:\n{proc.stderr[-3000:]}")
    result: dict[str, Any] = json.loads(proc.stdout.strip().splitlines()[-1])
    return result


def _variants(args: argparse.Namespace, tmp: Path) -> dict[str, tuple[Path, str | None]]:
    """The measured variants: name -> (project folder, forced Newton method or None)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from reproduce_speed import export

    base = args.baseline[:10]
    out = {base: (export(args.baseline, tmp / "base"), None), "this tree": (ROOT, None)}
    if args.riccati:
        out["this, riccati"] = (ROOT, "riccati")
    return out


def _print_comparison(runs: dict[str, list[dict[str, Any]]], rounds: int) -> None:
    """act() CPU per step and episode CPU per variant (best of the rounds), and the costs' check."""
    names = list(runs)
    loads = [r["load"] for rs in runs.values() for r in rs]
    print(
        f"\nact() CPU per step [us] (mean over the group's steps), the episodes' CPU [s], best "
        f"of {rounds} rounds (load {min(loads):.2f}-{max(loads):.2f}); closed-loop costs against "
        f"{names[0]} (equal: within 1e-12 relative)"
    )
    print(f"{'group':14s}" + "".join(f"{n:>28s}" for n in names))
    for label in GROUPS:
        ref = np.array(runs[names[0]][0][label]["costs"])
        cells = []
        for n in names:
            act = min(r[label]["act_mean_us"] for r in runs[n])
            cpu = min(r[label]["cpu_s"] for r in runs[n])
            cost = np.array(runs[n][0][label]["costs"])
            rel = float(np.max(np.abs(cost - ref) / np.abs(ref)))
            check = "equal" if rel <= 1e-12 else f"{rel:.0e}"
            cells.append(f"{act:8.1f} us {cpu:6.2f} s {check:>7s}")
        print(f"{label:14s}" + "".join(f"{c:>28s}" for c in cells))


def compare(args: argparse.Namespace) -> None:
    """Alternate the variants in fresh processes; print act() per step and the costs' check.

    Only act() is timed there (no inner wrappers, which the revisions have different numbers
    of); the layer breakdown of this tree follows, measured in this process.
    """
    from sumo_acc.threads import single_threaded_blas

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from reproduce_speed import precompile

    with tempfile.TemporaryDirectory(prefix="mpc-episode-cost-") as tmp:
        variants = _variants(args, Path(tmp))
        caches = {root: Path(tmp) / f"cache{i}" for i, (root, _) in enumerate(variants.values())}
        for root, cache in caches.items():
            precompile(root, cache)
        runs: dict[str, list[dict[str, Any]]] = defaultdict(list)
        for _ in range(args.rounds):
            for name, (root, method) in variants.items():
                runs[name].append(run_tree(root, args.episodes, caches[root], method))
    with single_threaded_blas():
        report(measure(args.episodes))
    _print_comparison(runs, args.rounds)


def main() -> None:
    """Measure this tree (``--measure``: print JSON) or compare it with a baseline revision."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=10, help="episodes per grid group")
    ap.add_argument("--baseline", default=None, help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=2, help="rounds per revision (best kept)")
    ap.add_argument("--measure", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--act-only", action="store_true", help="time act() only, no inner layers")
    ap.add_argument("--newton-method", default=None, help="force this MPC Newton method")
    ap.add_argument("--riccati", action="store_true", help="also this tree with the Riccati option")
    args = ap.parse_args()
    from sumo_acc.threads import single_threaded_blas

    if args.measure:
        with single_threaded_blas():
            print(json.dumps(measure(args.episodes, args.act_only, args.newton_method)))
    elif args.baseline:
        compare(args)
    else:
        with single_threaded_blas():
            report(measure(args.episodes))


if __name__ == "__main__":
    main()
