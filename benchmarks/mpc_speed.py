"""MPC speed: the Newton methods against each other and against IPOPT, measured in one run.

Three tables, all from x0 = [5, 5, 0] over the 200-step COM episode:

1. **Solvers at h = 5 s** (``solver.solve`` per step): median and p99 solve time, episode wall
   time, and the episode cost relative to a fully converged IPOPT MPC (tol 1e-10, warm-started).
   Variants: the Newton methods of docs/mpc.md (``numpy dense``: the reference code; ``numba
   dense``: its bitwise port, the MPC default; ``numba riccati``: the O(n) recursion), IPOPT
   warm-started, and the baseline plain ``nlpsol`` IPOPT, cold-started every step.
2. **Horizon scaling** (``MPC.act()``, the whole controller call): median per call, mean Newton
   iterations per call and the time of one Newton iteration (:func:`iteration_us`) for
   h = 2.5, 5, 10, 20 s, each method's closed-loop cost relative to the numpy reference, and
   the speed-up of the median over it.
   Also the closed-loop cost of each method on the most rounding-sensitive episode of the
   delayed-plant grid (section 4.3), relative to numpy, and Riccati against dense on it at KKT
   tolerances 1e-7 (the default), 1e-9 and 1e-10 (docs/mpc.md, "Choosing a method").
3. **Compilation and first call** (fresh processes): import of the controller registry, import
   of the kernel module (numba itself), construction of the MPC (which loads or compiles its
   kernel), the first ``act()`` (a cold solve) and the same cold ``act()`` again after
   ``reset()`` (the difference is what the first call still pays), and the first warm-started
   ``act()`` (the MPC's whole-step kernel, loaded at construction too), with an empty on-disk
   cache (numba compiles) and then with the cache it left (numba loads).

Usage: ``python benchmarks/mpc_speed.py [--repeats 3] [--json] [--first-call]`` (the best of the
repeats is reported, which filters out interference from other processes on a shared machine;
``--first-call``: table 3 only).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

from sumo_acc.controllers import MPC
from sumo_acc.controllers._newton import NewtonSolver
from sumo_acc.controllers._shooting import IpoptShooting, NewtonShooting, Solution
from sumo_acc.experiment import com_episode
from sumo_acc.model import com_step, stage_cost
from sumo_acc.observation import Observation
from sumo_acc.params import SINGLE_X0, ACCParams
from sumo_acc.plants import plant_config
from sumo_acc.threads import single_threaded_blas

METHODS = {  # label: (newton_method, compiled)
    "numpy dense": ("dense", False),
    "numba dense": ("dense", True),
    "numba dense-riccati": ("dense-riccati", True),
    "numba riccati": ("riccati", True),
}
HORIZONS = (2.5, 5.0, 10.0, 20.0)


def episode(solver, params: ACCParams, warm: bool) -> dict[str, float]:
    """One closed-loop episode calling ``solver.solve`` directly; times per solve."""
    x = np.array(SINGLE_X0)
    prev: Solution | None = None
    times = np.empty(params.n_steps)
    cost = 0.0
    failures = 0
    t_start = time.perf_counter()
    for k in range(params.n_steps):
        t0 = time.perf_counter()
        sol = solver.solve(x, prev if warm else None)
        times[k] = time.perf_counter() - t0
        failures += not sol.success
        u = float(sol.u[0])
        cost += stage_cost(x, u, params)
        x = com_step(x, u, params)
        prev = solver.shifted(sol)
    wall = time.perf_counter() - t_start
    return {
        "median_ms": 1e3 * float(np.median(times)),
        "p99_ms": 1e3 * float(np.percentile(times, 99)),
        "episode_s": wall,
        "cost": cost,
        "failures": failures,
    }


def mpc_episode(mpc: MPC, params: ACCParams) -> dict[str, float]:
    """One closed-loop episode timing the whole ``MPC.act()`` call."""
    mpc.reset()
    x = np.array(SINGLE_X0)
    times = np.empty(params.n_steps)
    cost = 0.0
    for k in range(params.n_steps):
        t0 = time.perf_counter()
        u = mpc.act(Observation.exact(x))
        times[k] = time.perf_counter() - t0
        cost += stage_cost(x, u, params)
        x = com_step(x, u, params)
    d = mpc.diagnostics()
    return {
        "median_us": 1e6 * float(np.median(times)),
        "mean_iterations": d["mean_iterations"],
        "cost": cost,
        "failures": d["solver_failures"] + d["newton_fallbacks"],
    }


def solver_table(p: ACCParams, repeats: int) -> tuple[float, dict[str, dict[str, float]]]:
    n = p.steps(5.0)
    variants = {
        f"newton {label}": (NewtonShooting(n, p, 1e-7, method=m, compiled=c), True)
        for label, (m, c) in METHODS.items()
    }
    variants["ipopt warm"] = (IpoptShooting(n, p, warm=True, tol=1e-8), True)
    variants["baseline: ipopt cold"] = (IpoptShooting(n, p, warm=False, tol=1e-8), False)
    ref_cost = episode(IpoptShooting(n, p, warm=True, tol=1e-10), p, True)["cost"]
    results = {}
    for name, (solver, warm) in variants.items():
        best = min((episode(solver, p, warm) for _ in range(repeats)), key=lambda r: r["episode_s"])
        best["cost_vs_converged_pct"] = 100 * (best["cost"] - ref_cost) / ref_cost
        results[name] = best
    return ref_cost, results


def iteration_us(solver: NewtonSolver, repeats: int, k: int = 3) -> float:
    """Time of one Newton iteration [us]: (solve with k iterations - with 0) / k, cold start.

    The iterations are the first ones from U = 0 at eps = 1e-3 (full Newton steps, the same
    for every method), so this isolates the cost per iteration from the iteration counts.
    """
    x0 = np.array(SINGLE_X0)

    def best(max_iter: int) -> float:
        number = 20
        runs = timeit.repeat(
            lambda: solver.solve(x0, tol=0.0, max_iter=max_iter, eps=1e-3),
            number=number,
            repeat=repeats,
        )
        return min(runs) / number

    return 1e6 * (best(k) - best(0)) / k


def horizon_table(p: ACCParams, repeats: int) -> dict[str, dict[str, dict[str, float]]]:
    table: dict[str, dict[str, dict[str, float]]] = {}
    for h in HORIZONS:
        row = {}
        for label, (method, compiled) in METHODS.items():
            mpc = MPC(p, h, newton_method=method, compiled=compiled)
            runs = [mpc_episode(mpc, p) for _ in range(repeats)]
            row[label] = min(runs, key=lambda r: r["median_us"])
            row[label]["iteration_us"] = iteration_us(mpc._primary.newton, repeats)
        ref = row["numpy dense"]
        for r in row.values():
            r["cost_rel_to_numpy"] = abs(r["cost"] - ref["cost"]) / ref["cost"]
            r["speedup"] = ref["median_us"] / r["median_us"]
        table[f"{h:g}"] = row
    return table


DELAY_CASE = ([-2.5, 2.5, -3.0], 0.4)  # x0, plant delay [s]: section 4.3's most sensitive episode


def delay_table(p: ACCParams) -> dict[str, float]:
    """Closed-loop cost of each method relative to numpy on a path-sensitive delayed episode."""
    x0, delay = DELAY_CASE
    costs = {}
    for label, (method, compiled) in METHODS.items():
        mpc = MPC(p, 5.0, newton_method=method, compiled=compiled)
        res = com_episode(mpc, x0, plant=plant_config("com", delay=delay), params=p)
        costs[label] = res.summary["cost"]
    ref = costs["numpy dense"]
    return {label: abs(c - ref) / ref for label, c in costs.items()}


TOLERANCES = (1e-7, 1e-9, 1e-10)  # the MPC's KKT stop test, the default first


def tolerance_table(p: ACCParams) -> dict[str, dict[str, float]]:
    """Riccati against dense on the delayed episode, at each KKT tolerance (docs/mpc.md).

    Per tolerance: the closed-loop cost's relative difference, the steps whose first inputs
    differ by more than 1e-9 m/s^2, and the largest growth of that difference in one step
    (the input's difference over the previous step's, where that was above 1e-15).
    """
    x0, delay = DELAY_CASE
    out = {}
    for tol in TOLERANCES:
        runs = {}
        for method in ("dense", "riccati"):
            mpc = MPC(p, 5.0, newton_method=method, compiled=True, newton_tol=tol)
            res = com_episode(mpc, x0, plant=plant_config("com", delay=delay), params=p)
            runs[method] = (res.summary["cost"], np.array([r["u"] for r in res.rows]))
        (cost_d, u_d), (cost_r, u_r) = runs["dense"], runs["riccati"]
        du = np.abs(u_d - u_r)
        growth = du[1:] / np.where(du[:-1] > 1e-15, du[:-1], np.inf)
        out[f"{tol:g}"] = {
            "cost_rel": abs(cost_r - cost_d) / cost_d,
            "steps_apart": int((du > 1e-9).sum()),
            "max_growth": float(growth.max()),
        }
    return out


_FIRST_CALL = """
import time
t0 = time.perf_counter()
import numpy as np
import sumo_acc.controllers as c
from sumo_acc.observation import Observation
import sys
t1 = time.perf_counter()
numba_at_import = "numba" in sys.modules
import sumo_acc.controllers._newton_kernels  # numba and the BLAS/LAPACK pointers
t1b = time.perf_counter()
mpc = c.MPC(horizon=5.0, newton_method={method!r}, compiled=True)
t2 = time.perf_counter()
mpc.act(Observation.exact(np.array([5.0, 5.0, 0.0])))
t3 = time.perf_counter()
mpc.act(Observation.exact(np.array([5.1, 4.9, 0.1])))  # the first warm-started step
t3b = time.perf_counter()
mpc.reset()  # the same cold solve again, now that everything is loaded
mpc.act(Observation.exact(np.array([5.0, 5.0, 0.0])))
t4 = time.perf_counter()
print(t1 - t0, t1b - t1, t2 - t1b, t3 - t2, t4 - t3b, t3b - t3, numba_at_import)
"""


def first_call_table() -> dict[str, dict[str, float]]:
    """Import, construction (kernel compile or cache load) and first act() in fresh processes."""
    out: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for method in ("riccati", "dense"):
            for state in ("empty cache (compile)", "cache on disk (load)"):
                code = _FIRST_CALL.format(method=method)
                res = subprocess.run(
                    [sys.executable, "-c", code],
                    env=env,
                    capture_output=True,
                    text=True,
                    check=True,
                )
                t_imp, t_numba, t_build, t_first, t_second, t_warm, numba_at_import = (
                    res.stdout.split()
                )
                out[f"{method}, {state}"] = {
                    "import_s": float(t_imp),
                    "numba_import_s": float(t_numba),
                    "construct_s": float(t_build),
                    "first_act_ms": 1e3 * float(t_first),
                    "again_act_ms": 1e3 * float(t_second),
                    "first_warm_act_ms": 1e3 * float(t_warm),
                    "numba_at_import": numba_at_import == "True",
                }
    return out


def report(
    ref_cost: float, solvers: dict, horizons: dict, delays: tuple, first: dict, repeats: int
) -> None:
    """Print the tables; ``delays`` = (delay_table, tolerance_table)."""
    delayed, tolerances = delays
    load = os.getloadavg()
    print(
        f"MPC, x0 = {list(SINGLE_X0)}, 200 steps; best of {repeats}; 1/5/15-min load "
        f"{load[0]:.2f}/{load[1]:.2f}/{load[2]:.2f} on {os.cpu_count()} cores"
    )
    print(f"\n1. solvers at h = 5 s; fully converged IPOPT (tol 1e-10) cost: {ref_cost:.9f}")
    hdr = f"{'variant':22s} {'median ms':>10s} {'p99 ms':>9s} {'episode s':>10s} "
    print(hdr + f"{'cost vs converged %':>20s} {'failures':>8s}")
    for name, r in solvers.items():
        print(
            f"{name:22s} {r['median_ms']:10.3f} {r['p99_ms']:9.3f} {r['episode_s']:10.3f} "
            f"{r['cost_vs_converged_pct']:20.2e} {r['failures']:8d}"
        )
    base = solvers["baseline: ipopt cold"]["episode_s"]
    for name in ("newton numba dense", "newton numba riccati"):
        print(f"speed-up of {name} over the baseline: {base / solvers[name]['episode_s']:.1f}x")
    print("\n2. MPC.act() (whole call) against the horizon")
    print(
        f"{'h [s]':>6s} {'method':14s} {'median us':>10s} {'iters':>6s} {'us/iter':>9s} "
        f"{'speed-up':>9s} {'cost rel. to numpy':>19s}"
    )
    for h, row in horizons.items():
        for label, r in row.items():
            print(
                f"{h:>6s} {label:14s} {r['median_us']:10.1f} {r['mean_iterations']:6.2f} "
                f"{r['iteration_us']:9.2f} {r['speedup']:8.1f}x {r['cost_rel_to_numpy']:19.1e}"
            )
    x0, delay = DELAY_CASE
    print(f"\n2b. h = 5 s, x0 = {x0}, plant delay {delay} s: closed-loop cost rel. to numpy")
    print("    " + ", ".join(f"{label} {rel:.1e}" for label, rel in delayed.items()))
    print("2c. the same episode, numba riccati against numba dense at each KKT tolerance:")
    for tol, r in tolerances.items():
        print(
            f"    tol {tol}: cost rel. {r['cost_rel']:.1e}, {r['steps_apart']} steps with inputs "
            f"> 1e-9 apart, input difference grown up to {r['max_growth']:.1e}x in one step"
        )
    first_call_report(first)


def first_call_report(first: dict) -> None:
    """Print table 3 (compilation and first calls)."""
    print("\n3. fresh process: import, construction (kernel compile/load), first act()")
    print(
        f"{'kernel, cache':38s} {'import s':>9s} {'numba s':>8s} {'construct s':>12s} "
        f"{'1st act ms':>11s} "
        f"{'again ms':>9s} {'1st warm ms':>12s} {'numba imported by registry':>27s}"
    )
    for name, r in first.items():
        print(
            f"{name:38s} {r['import_s']:9.3f} {r['numba_import_s']:8.3f} {r['construct_s']:12.3f} "
            f"{r['first_act_ms']:11.3f} "
            f"{r['again_act_ms']:9.3f} {r['first_warm_act_ms']:12.3f} "
            f"{str(r['numba_at_import']):>27s}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--first-call", action="store_true", help="only table 3 (compile, first call)")
    args = ap.parse_args()
    p = ACCParams()
    first = first_call_table()
    if args.first_call:
        print(f"load {os.getloadavg()[0]:.2f}")
        first_call_report(first)
        return
    with single_threaded_blas():
        ref_cost, solvers = solver_table(p, args.repeats)
        horizons = horizon_table(p, args.repeats)
        delayed = delay_table(p)
        tolerances = tolerance_table(p)
    if args.json:
        blob = {"reference_cost": ref_cost, "load": os.getloadavg(), "solvers": solvers}
        blob |= {"horizons": horizons, "delayed": delayed, "tolerances": tolerances}
        print(json.dumps(blob | {"first_call": first}))
        return
    report(ref_cost, solvers, horizons, (delayed, tolerances), first, args.repeats)


if __name__ == "__main__":
    main()
