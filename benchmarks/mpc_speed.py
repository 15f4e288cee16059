"""MPC speed: h = 5 s on x0 = [5, 5, 0] for 200 steps, against a plain IPOPT baseline.

Prints, for each variant, the median and p99 solve time, the episode wall time and the episode
cost relative to a fully converged IPOPT MPC (tol 1e-10, warm-started). Variants:

- ``newton (default)``: the tailored primal-dual projected Newton, warm-started (the default MPC);
- ``ipopt warm``: IPOPT through ``nlpsol``, warm-started from the shifted plan and multipliers;
- ``baseline: ipopt cold``: plain ``nlpsol`` IPOPT, tol 1e-8, cold start from zero every step.

Usage: ``python benchmarks/mpc_speed.py [--repeats 3]`` (the best of the repeats is reported,
which filters out interference from other processes on a shared machine).
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from sumo_acc.controllers._shooting import IpoptShooting, NewtonShooting, Solution
from sumo_acc.model import com_step, stage_cost
from sumo_acc.params import SINGLE_X0, ACCParams
from sumo_acc.threads import single_threaded_blas


def episode(solver, params: ACCParams, warm: bool) -> dict[str, float]:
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    p = ACCParams()
    n = p.steps(5.0)
    variants = {
        "newton (default)": (NewtonShooting(n, p), True),
        "ipopt warm": (IpoptShooting(n, p, warm=True, tol=1e-8), True),
        "baseline: ipopt cold": (IpoptShooting(n, p, warm=False, tol=1e-8), False),
    }
    reference = IpoptShooting(n, p, warm=True, tol=1e-10)
    with single_threaded_blas():
        ref_cost = episode(reference, p, True)["cost"]
        results = {}
        for name, (solver, warm) in variants.items():
            runs = [episode(solver, p, warm) for _ in range(args.repeats)]
            best = min(runs, key=lambda r: r["episode_s"])
            best["cost_vs_converged_pct"] = 100 * (best["cost"] - ref_cost) / ref_cost
            results[name] = best
    load = os.getloadavg()[0]
    if args.json:
        print(json.dumps({"reference_cost": ref_cost, "load_1min": load, "results": results}))
        return
    print(
        f"MPC h = 5 s, x0 = {list(SINGLE_X0)}, 200 steps; best of {args.repeats}; "
        f"1-min load average {load:.2f} on {os.cpu_count()} cores"
    )
    print(f"fully converged IPOPT (tol 1e-10) episode cost: {ref_cost:.9f}")
    hdr = f"{'variant':22s} {'median ms':>10s} {'p99 ms':>9s} {'episode s':>10s} "
    print(hdr + f"{'cost vs converged %':>20s} {'failures':>8s}")
    for name, r in results.items():
        print(
            f"{name:22s} {r['median_ms']:10.3f} {r['p99_ms']:9.3f} {r['episode_s']:10.3f} "
            f"{r['cost_vs_converged_pct']:20.2e} {r['failures']:8d}"
        )
    base = results["baseline: ipopt cold"]["episode_s"]
    fast = results["newton (default)"]["episode_s"]
    print(f"speed-up of the default over the baseline: {base / fast:.1f}x per episode")


if __name__ == "__main__":
    main()
