"""Cross-simulator check: COM, SUMO and highway-env behind the same lead (docs/highway.md sec. 7).

The same controllers (MPC h = 5 s, linear, DRL) on the same plant behind the same lead speed
profile in three scenes:

- COM: ``PointLeadScene`` with the profile as a scripted acceleration per step;
- SUMO: the shipped route of that lead (libsumo; ego written back from the plant);
- highway-env: ``HighwayScene`` with no other traffic and the scripted lead.

Profiles: the constant-speed lead of ``routes/constant.rou.xml`` (x0 = [5, 5, 0], 20 s), and the
HWFET cycle of ``routes/hwfet.rou.xml`` (x0 = [0, 0, 0] from standstill), cut to ``--duration``.
Prints the three costs, each scene's relative difference from the COM and the largest per-step
gap difference [m]; the COM is the baseline, measured in the same run. The 1e-6 target holds
where the ego's motion is written back from our plant: a larger difference is reported with its
step, to be traced (docs/highway.md section 7 names the causes found).

    nice python benchmarks/cross_simulator.py [--duration 60] [--plant com]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from typing import Any

import numpy as np

from sumo_acc.controllers import make_controller
from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.highway import HighwayScenario
from sumo_acc.highway.runner import highway_episode
from sumo_acc.loop import ControlLoop, EpisodeResult, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants import make_plant, plant_config
from sumo_acc.scene import PointLeadScene
from sumo_acc.traffic import load_scenario, sumo_episode
from sumo_acc.traffic.runner import initial_speed

CONTROLLERS = (
    ("MPC h=5 s", MPCConfig(horizon=5.0)),
    ("linear", LinearACCConfig()),
    ("DRL", DRLConfig()),
)
TARGET = 1e-6  # relative cost difference where the ego is written back from the plant [-]


def profiles(duration: float) -> list[dict[str, Any]]:
    """The two lead profiles: SUMO scenario, highway scenario, COM acceleration, x0, v0."""
    out = []
    for route, hw in (
        ("constant.rou.xml", HighwayScenario(vehicles=0, lead_model="scripted", duration_s=20.0)),
        ("hwfet.rou.xml", HighwayScenario(vehicles=0, lead_cycle="hwfet", duration_s=duration)),
    ):
        sc = load_scenario(data_dir("routes") / route)
        sc = dataclasses.replace(sc, duration=float(hw.duration_s or sc.duration))
        p = dataclasses.replace(ACCParams(), episode_s=sc.duration)
        x0 = tuple(sc.x0)
        v0 = initial_speed(sc, x0)
        accel = hw.lead_profile(p)
        out.append(
            {
                "name": sc.name,
                "sumo": sc,
                "highway": hw,
                "params": p,
                "x0": x0,
                "v0": v0,
                "accel": None if accel is None else tuple(float(a) for a in accel),
            }
        )
    return out


def com(spec: Any, prof: dict[str, Any], plant: Any) -> EpisodeResult:
    p = prof["params"]
    scene = PointLeadScene(prof["accel"])
    with ControlLoop(scene, make_plant(plant, p), p) as loop:
        return run_episode(make_controller(spec, p), loop, np.array(prof["x0"]), prof["v0"])


def sumo(spec: Any, prof: dict[str, Any], plant: Any) -> EpisodeResult:
    p = prof["params"]
    return sumo_episode(make_controller(spec, p), prof["sumo"], plant, prof["x0"], prof["v0"], p)


def highway(spec: Any, prof: dict[str, Any], plant: Any) -> EpisodeResult:
    p = prof["params"]
    ctrl = make_controller(spec, p)
    return highway_episode(ctrl, prof["highway"], plant, prof["x0"], prof["v0"], p)


def compare(ref: EpisodeResult, other: EpisodeResult) -> tuple[float, float, int]:
    """Relative cost difference, largest gap difference [m] and its step."""
    rel = abs(other.summary["cost"] - ref.summary["cost"]) / abs(ref.summary["cost"])
    n = min(len(ref.rows), len(other.rows))
    d = np.abs(np.array([r["gap"] for r in ref.rows[:n]]) - [r["gap"] for r in other.rows[:n]])
    k = int(d.argmax())
    return rel, float(d[k]), k


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0, help="HWFET window [s]")
    ap.add_argument("--plant", default="com", choices=("com", "hfm"))
    ap.add_argument("--seeds", type=int, default=3, help="dense-traffic seeds")
    args = ap.parse_args()
    plant = plant_config(args.plant)
    print(f"load average {os.getloadavg()[0]:.2f} (1 min); plant {args.plant}")
    head = f"{'profile':10} {'controller':10} {'COM':>14} {'SUMO':>14} {'highway':>14}"
    head += f" {'SUMO rel':>9} {'hw rel':>9} {'SUMO gap m':>10} {'hw gap m':>9}"
    head += f" {'wall COM/SUMO/hw s':>20}"
    print(head)
    worst = {"SUMO": 0.0, "highway": 0.0}
    for prof in profiles(args.duration):
        for label, spec in CONTROLLERS:
            res, walls = [], []
            for fn in (com, sumo, highway):
                t0 = time.perf_counter()
                res.append(fn(spec, prof, plant))
                walls.append(time.perf_counter() - t0)
            (rs, gs, _), (rh, gh, _) = compare(res[0], res[1]), compare(res[0], res[2])
            worst["SUMO"], worst["highway"] = max(worst["SUMO"], rs), max(worst["highway"], rh)
            costs = " ".join(f"{r.summary['cost']:14.6f}" for r in res)
            print(
                f"{prof['name']:10} {label:10} {costs} {rs:9.1e} {rh:9.1e} {gs:10.2e} {gh:9.2e} "
                f"{'/'.join(f'{w:.1f}' for w in walls):>20}"
            )
    for name, rel in worst.items():
        verdict = "within" if rel <= TARGET else "ABOVE"
        print(f"{name} vs COM: largest relative cost difference {rel:.1e} ({verdict} {TARGET:g})")
    frequency_table(plant, args.seeds)


def frequency_table(plant: Any, seeds: int) -> None:
    """Dense traffic: highway-env's own vehicles integrate at 1/f, so f changes the traffic.

    The named cause of any difference between highway-env runs at different
    ``simulation_frequency``: IDM/MOBIL vehicles are stepped by highway-env's explicit Euler
    kinematics at 1/f (ego and scripted lead are exact at every f). Baseline: 10 Hz, same run.
    """
    print("\ndense traffic (3 lanes, 20 vehicles, density 1.5, 20 s), linear controller:")
    print(f"{'seed':>4} {'10 Hz':>10} {'20 Hz':>10} {'30 Hz':>10} {'20 vs 10':>9} {'30 vs 10':>9}")
    p = ACCParams()
    for seed in range(seeds):
        costs = []
        for f in (10, 20, 30):
            sc = HighwayScenario(vehicles=20, density=1.5, simulation_frequency=f)
            ctrl = make_controller(LinearACCConfig(), p)
            res = highway_episode(ctrl, sc, plant, (5.0, 0.0, 0.0), 20.0, p, seed=seed)
            costs.append(res.summary["cost"])
        rel = [abs(c - costs[0]) / costs[0] for c in costs[1:]]
        print(
            f"{seed:4d} {costs[0]:10.4f} {costs[1]:10.4f} {costs[2]:10.4f} "
            f"{rel[0]:9.1e} {rel[1]:9.1e}"
        )


if __name__ == "__main__":
    main()
