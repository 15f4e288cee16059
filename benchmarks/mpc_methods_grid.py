"""The MPC's Newton methods on the paper's grids: how far apart their episode results are.

docs/mpc.md, "Choosing a method". Every MPC episode of sections 4.2 (COM grids), 4.3 (the
normal grid on a delayed plant) and 4.4 (the HFM at six speeds) runs with the compiled dense
method (the default's iterates) and the Riccati recursion, through the batch's own scenario
functions, at each ``--tol`` (the KKT stop test; the MPC's default 1e-7). Per section and
tolerance it prints the largest relative difference of the episode cost between the methods,
how many episodes differ by more than 1e-9, the same two for the dense method at that
tolerance against the dense method at the default (what a tighter stop test would move), and
the CPU time of each method (same run, same machine load).

Usage: ``nice python benchmarks/mpc_methods_grid.py [--tol 1e-7 1e-9] [--files ...]``
"""

from __future__ import annotations

import argparse
import os
import time

from sumo_acc.batch.parsing import load_batch
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers import MPC
from sumo_acc.paths import data_dir
from sumo_acc.threads import single_threaded_blas

FILES = ("sec4_2_grids.toml", "sec4_3_delay.toml", "sec4_4_hfm_speeds.toml")
METHODS = ("dense", "riccati")
DEFAULT_TOL = 1e-7  # the MPC's


def apart(a: list[float], b: list[float]) -> tuple[float, int]:
    """The largest relative difference of two cost lists, and how many exceed 1e-9."""
    rel = [abs(x - y) / abs(x) for x, y in zip(a, b, strict=True)]
    return max(rel), sum(r > 1e-9 for r in rel)


def costs(file: str, method: str, tol: float) -> tuple[list[float], float]:
    """The MPC episode costs of ``file`` with ``method`` at ``tol``, and their CPU time [s]."""
    spec = load_batch(data_dir("experiments") / file)
    out, cpu = [], 0.0
    mpcs: dict[float, MPC] = {}
    for ep in spec.episodes():
        if ep.controller.kind != "mpc":
            continue
        horizon = float(ep.controller.config.horizon)
        if horizon not in mpcs:
            mpcs[horizon] = MPC(
                ep.params, horizon, newton_method=method, compiled=True, newton_tol=tol
            )
        kind = SCENARIO_KINDS[ep.case.kind]
        t0 = time.process_time()
        res = kind.episode(ep.case, mpcs[horizon], ep.plant.spec, ep.params, ep.seed)
        cpu += time.process_time() - t0
        out.append(float(res.summary["cost"]))
    return out, cpu


def main() -> None:
    """Run both methods per file and tolerance; print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, nargs="+", default=[1e-7])
    ap.add_argument("--files", nargs="+", default=list(FILES))
    args = ap.parse_args()
    print(f"load (1 min) {os.getloadavg()[0]:.1f}")
    print(f"{'file':24s} {'tol':>6s} {'episodes':>8s} {'max rel':>9s} {'> 1e-9':>7s} ", end="")
    print(f"{'dense moved':>12s} {'> 1e-9':>7s} {'CPU dense s':>12s} {'CPU riccati s':>14s}")
    with single_threaded_blas():
        for file in args.files:
            default = costs(file, "dense", DEFAULT_TOL)[0]
            for tol in args.tol:
                (dense, cpu_d), (ricc, cpu_r) = (costs(file, m, tol) for m in METHODS)
                rel, above = apart(dense, ricc)
                moved, moved_above = apart(default, dense)
                print(
                    f"{file:24s} {tol:6.0e} {len(dense):8d} {rel:9.1e} {above:7d} "
                    f"{moved:12.1e} {moved_above:7d} {cpu_d:12.2f} {cpu_r:14.2f}"
                )


if __name__ == "__main__":
    main()
