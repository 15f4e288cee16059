"""Lead-acceleration preview on the drive cycles: MPC with and without it, in one run.

The lead of the COM point-lead scene drives a cycle's speed profile (FTP-75, HWFET, US06 from
routes/cycles; its acceleration per control step from the resampled speeds), the ego starts
at the cycle's first speed in the steady state x0 = [0, 0, 0]. For each cycle, one episode of

- the paper's MPC (h = 5 s, lead acceleration 0 in its prediction),
- the preview MPC told the measured lead acceleration, held over the horizon,
- the preview MPC with it decaying over 2 s (docs/mpc.md section "Lead-acceleration preview"),

and prints the episode cost, its ratio to the paper MPC's, the safety figures of the summary
(violations, minimum gap and time-to-collision: docs/safety.md) and the median time per step.

Usage: ``nice python benchmarks/mpc_preview.py [--cycles ftp75 hwfet us06] [--seconds S]
[--json]`` (``--seconds`` cuts every cycle to its first S seconds, for a quick look). Times are
measured on whatever else the machine runs: compare the columns of one run with each other.
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

from sumo_acc.commands._common import format_table
from sumo_acc.controllers import MPC
from sumo_acc.cycles import find_cycle
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig
from sumo_acc.scene import PointLeadScene
from sumo_acc.threads import single_threaded_blas

VARIANTS = {
    "paper MPC": {},
    "preview held": {"preview": "measured"},
    "preview 2 s decay": {"preview": "measured", "preview_decay": 2.0},
}
HEAD = ("cycle", "controller", "cost", "/paper", "violations", "gap_min m", "ttc_min s", "ms/step")
FIGURES = ("cost", "safety_violations", "gap_min", "ttc_min", "solve_s_median")


def cycle_lead(name: str, dt: float, seconds: float | None) -> tuple[np.ndarray, float]:
    """The lead's acceleration per step [m/s^2] and its first speed [m/s] for cycle ``name``."""
    v = find_cycle(name).resample(dt)
    if seconds is not None:
        v = v[: round(seconds / dt) + 1]
    return np.diff(v) / dt, float(v[0])


def episode(variant: dict, lead: np.ndarray, v0: float) -> dict:
    """One cycle episode of the MPC ``variant``; its summary."""
    params = ACCParams(episode_s=round(len(lead) * 0.1, 6))
    with ControlLoop(PointLeadScene(lead), make_plant(COMConfig(), params), params) as loop:
        return run_episode(MPC(params, 5.0, **variant), loop, np.zeros(3), v0).summary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", nargs="+", default=["ftp75", "hwfet", "us06"])
    ap.add_argument("--seconds", type=float, default=None)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows, out = [], {}
    with single_threaded_blas():
        for name in args.cycles:
            lead, v0 = cycle_lead(name, 0.1, args.seconds)
            base = None
            for label, variant in VARIANTS.items():
                s = episode(variant, lead, v0)
                base = s["cost"] if base is None else base
                out[f"{name}/{label}"] = {k: s[k] for k in FIGURES}
                cells = [name, label, f"{s['cost']:.2f}", f"{s['cost'] / base:.3f}"]
                cells += [f"{s['safety_violations']}", f"{s['gap_min']:.2f}", f"{s['ttc_min']:.2f}"]
                rows.append(
                    dict(zip(HEAD, [*cells, f"{1e3 * s['solve_s_median']:.2f}"], strict=True))
                )
    print(format_table(rows, HEAD))
    print(f"load average {os.getloadavg()[0]:.2f}")
    if args.json:
        print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
