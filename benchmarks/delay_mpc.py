"""Delay-aware MPC against the paper's MPC and the two optima, on the normal grid, in one run.

For each actuation delay tau_d of the COM plant (default 0.1, 0.2, 0.3, 0.4 s) and every initial
state of the normal grid (params.GRIDS["normal"], 75 states; ``--states N`` takes every k-th of
them for a quick look), one episode each of

- the paper's MPC (h = 5 s, its model undelayed: docs/formulation.md section 3),
- the delay-aware MPC (h = 5 s, told the plant's delay: docs/mpc.md section "Actuation delay"),
- the delayed IPO (the optimum of the delayed episode, the reference the target is set against),
- the undelayed IPO on the undelayed plant (the optimum without delay; one value for all rows),

and prints the mean episode cost of each, each MPC's cost relative to the delayed IPO, and each
MPC's median time per control step (``act``). The target of the issue: the
delay-aware MPC within 2 % of the delayed IPO at tau_d = 0.4 s. ``--mismatch`` adds a
delay-aware MPC that assumes half the plant's delay (a mismatch of the assumed delay).

Usage: ``nice python benchmarks/delay_mpc.py [--states 75] [--delays 0.1 0.2 0.3 0.4]
[--mismatch] [--json]``. Times are measured on whatever else the machine runs: compare the
two MPCs' columns with each other (the same run), not with other runs.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from sumo_acc.commands._common import format_table
from sumo_acc.controllers import IPO, MPC, Controller
from sumo_acc.experiment import com_episode
from sumo_acc.params import GRIDS, ACCParams
from sumo_acc.plants import plant_config
from sumo_acc.threads import single_threaded_blas


def run(ctrl: Controller, states: np.ndarray, delay: float, params: ACCParams) -> dict:
    """Mean cost over ``states`` and the per-step times of ``ctrl`` on the delayed COM."""
    costs, steps = [], []
    for x0 in states:
        res = com_episode(ctrl, x0, plant_config("com", delay=delay), params=params)
        if not res.summary["completed"] or res.summary["solver_failures"]:
            raise RuntimeError(f"{ctrl.name} from {x0} at delay {delay}: {res.summary}")
        costs.append(res.summary["cost"])
        steps.append(res.summary["solve_s_median"])
    return {"cost": float(np.mean(costs)), "step_s": float(np.median(steps))}


def row(delay: float, states: np.ndarray, params: ACCParams, mismatch: bool) -> dict:
    """One delay: every method's mean cost, the MPCs' gaps to the delayed IPO and step times."""
    best = run(IPO(params, delay=delay), states, delay, params)["cost"]
    out = {"delay [s]": delay, "delayed IPO": best}
    mpcs = {"paper MPC": MPC(params), "aware MPC": MPC(params, delay=delay)}
    if mismatch:
        mpcs["aware d/2"] = MPC(params, delay=delay / 2)
    for name, ctrl in mpcs.items():
        r = run(ctrl, states, delay, params)
        out[name] = r["cost"]
        out[f"{name} vs dIPO [%]"] = 100.0 * (r["cost"] - best) / best
        out[f"{name} step [ms]"] = 1e3 * r["step_s"]
    return out


def main() -> None:
    """Parse the options, run the table and print it."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--states", type=int, default=75, help="initial states of the grid used")
    ap.add_argument("--delays", type=float, nargs="+", default=[0.1, 0.2, 0.3, 0.4])
    ap.add_argument("--mismatch", action="store_true", help="add an MPC assuming delay/2")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    params = ACCParams()
    grid = GRIDS["normal"].states()
    states = grid[:: max(1, len(grid) // args.states)][: args.states]
    t0 = time.perf_counter()
    with single_threaded_blas():
        undelayed = run(IPO(params), states, 0.0, params)["cost"]
        rows = [row(d, states, params, args.mismatch) for d in args.delays]
    for r in rows:
        r["IPO, no delay"] = undelayed
    load = os.getloadavg()
    if args.json:
        print(json.dumps({"states": len(states), "rows": rows, "load": load}, indent=2))
        return
    cols = list(rows[0])
    print(f"normal grid, {len(states)} initial states, 20 s episodes, MPC h = 5 s")
    print(format_table(rows, cols))
    print("dIPO: the delayed IPO; step: median over episodes of the median time per act()")
    print(f"wall {time.perf_counter() - t0:.0f} s; load average {load[0]:.2f} {load[1]:.2f}")


if __name__ == "__main__":
    main()
