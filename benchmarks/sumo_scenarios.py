"""SUMO scenario figures: the cut-in per controller and each drive cycle with MPC.

Usage: ``python benchmarks/sumo_scenarios.py [--cycles hwfet ftp75 us06] [--controllers ...]``.
Long (MPC over FTP-75 is 18,740 solves): run it in the background. Prints one table per part;
every number is computed in this run.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

import numpy as np

from sumo_acc.commands._common import format_table
from sumo_acc.controllers import CONTROLLERS, controller_config, make_controller
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants import PLANTS, plant_config
from sumo_acc.traffic import load_scenario, scenario_params, sumo_episode


def cut_in(controllers: list[str], plant: Any) -> list[dict]:
    rows = []
    route = data_dir("routes") / "cutin.rou.xml"
    for name in controllers:
        sc = load_scenario(route)
        p = scenario_params(sc, ACCParams())
        # Open-loop IPO cannot know about the cut-in; it re-plans when the state jumps.
        spec = controller_config(name, replan_tol=0.5 if name == "ipo" else None)
        res = sumo_episode(make_controller(spec, p), sc, plant, params=p)
        s = res.summary
        rows.append(
            {
                "controller": name,
                "cutin_t": s.get("cutin_t"),
                "e": s.get("cutin_e"),
                "e_v": s.get("cutin_e_v"),
                "a": s.get("cutin_a"),
                "in_range": (s.get("cutin_e") is not None and -20 <= s["cutin_e"] <= -10),
                "status": s["status"],
                "collision_t": s.get("collision_time"),
                "cost": s["cost"],
                "e_min": s["e_min"],
                "steps": s["steps"],
                "wall_s": s["wall_s"],
            }
        )
    return rows


def cycles(names: list[str], controllers: list[str], plant: Any) -> list[dict]:
    rows = []
    for cyc in names:
        sc = load_scenario(data_dir("routes") / f"{cyc}.rou.xml")
        p = scenario_params(sc, ACCParams())
        speeds = sc.lead_cycle.resample(p.dt)
        for name in controllers:
            res = sumo_episode(make_controller(controller_config(name), p), sc, plant, params=p)
            s, traj = res.summary, res.trajectory
            n = len(traj)
            rows.append(
                {
                    "cycle": cyc,
                    "controller": name,
                    "status": s["status"],
                    "steps": f"{s['steps']}/{s['steps_planned']}",
                    "lead_v_err_max": float(np.max(np.abs(traj["v_lead"].to_numpy() - speeds[:n]))),
                    "cost": s["cost"],
                    "e_min": s["e_min"],
                    "e_mean": s["e_mean"],
                    "e_max": s["e_max"],
                    "jerk_min": s["jerk_min"],
                    "jerk_max": s["jerk_max"],
                    "wall_s": s["wall_s"],
                }
            )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", nargs="*", default=["hwfet", "ftp75", "us06"])
    ap.add_argument("--cycle-controllers", nargs="*", default=["mpc", "sumo-acc"])
    ap.add_argument(
        "--controllers",
        nargs="*",
        default=[c for c in ("mpc", "ipo", "drl", "sumo-acc") if c in CONTROLLERS],
    )
    ap.add_argument("--plant", choices=sorted(PLANTS), default="com")
    ap.add_argument("--delay", type=float, default=None, help="plant actuation delay [s]")
    args = ap.parse_args()
    plant = plant_config(args.plant, delay=args.delay)
    print(f"load average at start: {os.getloadavg()}")
    t0 = time.perf_counter()
    print(f"plant: {plant.kind}, delay: {plant.delay}")
    print("\nCut-in (routes/cutin.rou.xml): state just after the lane change, episode cost")
    print(
        format_table(
            cut_in(args.controllers, plant),
            [
                "controller",
                "cutin_t",
                "e",
                "e_v",
                "a",
                "in_range",
                "status",
                "collision_t",
                "cost",
                "e_min",
                "steps",
                "wall_s",
            ],
        )
    )
    if args.cycles:
        print("\nDrive cycles (lead replays the cycle)")
        print(
            format_table(
                cycles(args.cycles, args.cycle_controllers, plant),
                [
                    "cycle",
                    "controller",
                    "status",
                    "steps",
                    "lead_v_err_max",
                    "cost",
                    "e_min",
                    "e_mean",
                    "e_max",
                    "jerk_min",
                    "jerk_max",
                    "wall_s",
                ],
            )
        )
    print(f"\ntotal {time.perf_counter() - t0:.0f} s; load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
