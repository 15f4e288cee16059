"""Speed of the Prius HFM against the COM plant in the same run (target: >= 200x real time).

Drives the 765 s HWFET with the speed-tracking driver of the system identification, once per
plant, and reports the time spent in ``plant.step`` (and in the whole loop, driver included).
The target of issue 5: the HFM alone runs at least 200x real time (765 s under 3.8 s).

    python benchmarks/hfm_speed.py [--repeat 3] [--cycle hwfet]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from sumo_acc.params import ACCParams
from sumo_acc.plants import COMPlant
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius import PriusPlant
from sumo_acc.plants.prius.validation import load_cycle
from sumo_acc.provenance import provenance


def drive(plant, t: np.ndarray, v_ref: np.ndarray, p: ACCParams) -> tuple[float, float]:
    """Track the cycle; return (seconds inside plant.step, seconds of the whole loop)."""
    a_ref = np.gradient(v_ref, p.dt).tolist()
    vr = v_ref.tolist()
    m = round(getattr(plant, "delay", 0.0) / p.dt)
    n = len(vr)
    clock = time.perf_counter
    t_start = clock()
    ego = plant.reset(EgoState(0.0, vr[0], 0.0))
    in_step = 0.0
    for k in range(n - 1):
        j = min(k + m, n - 1)
        u = min(max(a_ref[j] + (vr[j] - ego.v), p.u_min), p.u_max)
        t0 = clock()
        ego = plant.step(u)
        in_step += clock() - t0
    return in_step, clock() - t_start


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cycle", default="hwfet")
    args = ap.parse_args()
    p = ACCParams()
    t, v = load_cycle(args.cycle, p.dt)
    sim_s = float(t[-1])
    plants = {"com (baseline)": COMPlant(p, delay=0.2), "hfm": PriusPlant(p)}
    print(
        f"cycle {args.cycle}: {sim_s:.0f} s simulated, best of {args.repeat}; "
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores"
    )
    print(f"{'plant':16s} {'step_s':>8s} {'loop_s':>8s} {'x real time':>12s}")
    best = {}
    for name, plant in plants.items():
        runs = [drive(plant, t, v, p) for _ in range(args.repeat)]
        step_s = min(r[0] for r in runs)
        loop_s = min(r[1] for r in runs)
        best[name] = step_s
        print(f"{name:16s} {step_s:8.3f} {loop_s:8.3f} {sim_s / step_s:12.0f}")
    hfm = best["hfm"]
    print(f"hfm / com step time: {hfm / best['com (baseline)']:.1f}x")
    verdict = "met" if sim_s / hfm >= 200.0 else "NOT met"
    print(f"target >= 200x real time ({sim_s / 200:.2f} s for this cycle): {verdict}")
    print(f"git {provenance()['git_revision']}")


if __name__ == "__main__":
    main()
