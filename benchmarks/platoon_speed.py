"""Speed of the N-vehicle loop: a 20-car platoon behind the FTP-75 lead, and the scaling with N.

All figures come from this run, against a baseline measured in the same run: the one-ego loop
(``ControlLoop`` + ``run_episode`` behind a point lead) with the same controller and cycle.

1. **DRL platoon, N = 20** on the COM behind the FTP-75 lead speed profile
   (``routes/cycles/ftp75.csv``, 18,740 steps of 0.1 s): steps/s and the real-time factor
   (simulated s per wall s; target > 50x on one core), one shared numpy actor (``act_batch``).
2. **Scaling with N = 1, 5, 10, 20** for DRL (the whole cycle) and MPC (h = 5 s, the first
   ``--mpc-steps`` steps of the cycle; one MPC instance per car): wall time per step, per
   car-step, and per car-step relative to the one-ego baseline (1.0 = no overhead per car).

Usage: ``nice python benchmarks/platoon_speed.py [--mpc-steps 600] [--quick]``.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.controllers.drl import DRLController
from sumo_acc.controllers.mpc import MPC
from sumo_acc.cycles import find_cycle
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
from sumo_acc.scene import PointLeadScene

TARGET_RTF = 50.0
SIZES = (1, 5, 10, 20)


def ftp75_accel(params: ACCParams) -> np.ndarray:
    """The lead's acceleration per step [m/s^2] so that it drives FTP-75's speed exactly."""
    speed = find_cycle("ftp75").resample(params.dt)
    return np.diff(speed) / params.dt


def one_ego_s(ctrl: Controller, lead: np.ndarray, params: ACCParams, steps: int) -> float:
    """Wall time [s] of the one-ego loop over ``steps`` steps (the baseline)."""
    with ControlLoop(PointLeadScene(lead), COMPlant(params), params) as loop:
        t0 = time.perf_counter()
        run_episode(ctrl, loop, np.zeros(3), 0.0, n_steps=steps)
        return time.perf_counter() - t0


def platoon_s(
    controllers: list[Controller], lead: np.ndarray, params: ACCParams, steps: int
) -> tuple[float, str]:
    """Wall time [s] of an N-car platoon run over ``steps`` steps, and its status."""
    n = len(controllers)
    plants = [COMPlant(params) for _ in range(n)]
    with PlatoonLoop(ComPlatoonScene(n, lead), controllers, plants, params) as loop:
        t0 = time.perf_counter()
        res = run_platoon(loop, np.zeros(3), 0.0, n_steps=steps)
        return time.perf_counter() - t0, res.summary["status"]


def scaling(
    name: str,
    make: Callable[[int], list[Controller]],
    baseline: Controller,
    lead: np.ndarray,
    params: ACCParams,
    steps: int,
    sizes: tuple[int, ...],
) -> None:
    """Print the per-step and per-car-step cost for each N against the one-ego baseline."""
    base = one_ego_s(baseline, lead, params, steps) / steps
    print(f"\n{name}: {steps} steps; one-ego loop baseline {base * 1e6:.1f} us/step")
    print(f"{'N':>3s} {'us/step':>10s} {'us/car-step':>12s} {'vs one-ego':>11s} {'RTF':>8s}")
    for n in sizes:
        wall, status = platoon_s(make(n), lead, params, steps)
        per_step = wall / steps
        per_car = per_step / n
        rtf = steps * params.dt / wall
        print(
            f"{n:3d} {per_step * 1e6:10.1f} {per_car * 1e6:12.1f} {per_car / base:11.2f} "
            f"{rtf:7.0f}x  {status}"
        )


def main() -> None:
    """Run both parts and print them with the machine's load."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mpc-steps", type=int, default=600, help="MPC steps per run [-]")
    ap.add_argument("--quick", action="store_true", help="N = 1 and 5 only, 2000 DRL steps")
    args = ap.parse_args()
    lead = ftp75_accel(ACCParams())
    params = replace(ACCParams(), episode_s=len(lead) * 0.1)
    steps = 2000 if args.quick else len(lead)
    sizes = SIZES[:2] if args.quick else SIZES
    print(f"load average at start: {os.getloadavg()}")
    drl = DRLController(params=params)
    base = one_ego_s(drl, lead, params, steps)
    wall, status = platoon_s([drl] * 20, lead, params, steps)
    rtf = steps * params.dt / wall
    print(f"1. DRL platoon N = 20 behind FTP-75 ({steps} steps, {steps * params.dt:.0f} s):")
    print(f"   {steps / wall:.0f} steps/s, real-time factor {rtf:.0f}x (target > {TARGET_RTF:g}x)")
    print(f"   one-ego DRL loop, same cycle: {steps / base:.0f} steps/s ({status})")
    print("\n2. Scaling with N")
    scaling("DRL (one shared actor)", lambda n: [drl] * n, drl, lead, params, steps, sizes)
    mpc_steps = min(args.mpc_steps, steps)
    mpc_params = replace(params, episode_s=mpc_steps * params.dt)
    scaling(
        "MPC h = 5 s (one instance per car)",
        lambda n: [MPC(mpc_params) for _ in range(n)],
        MPC(mpc_params),
        lead,
        mpc_params,
        mpc_steps,
        sizes,
    )
    print(f"\nload average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
