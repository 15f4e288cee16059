"""Per-step cost of the traci backend against libsumo, same scenario, same run.

Both sessions stay open side by side (libsumo in this process, traci with its own SUMO
process) and their episodes alternate, so load drift on the shared machine hits both alike.
Per control step it times SUMO's part (:meth:`SumoScene.advance`, which also reads the leader:
``scene.step_s``) and the whole :meth:`ControlLoop.step` (plant and scene), and per episode the
reset (SUMO's ``load`` of the scenario and placing ego and lead). The episodes' costs must agree
to 1e-9 (the backends run the same SUMO); a difference stops the benchmark.
``docs/traffic.md``, "Backends", quotes the figures.

Usage: ``nice python benchmarks/sumo_backends.py [--episodes 10]``.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from sumo_acc.loop import ControlLoop
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants.com import COMPlant
from sumo_acc.traffic import SumoScene, SumoSession, load_scenario, scenario_params

BACKENDS = ("libsumo", "traci")


def _law(state: np.ndarray, p: ACCParams) -> float:
    return float(np.clip(0.3 * state[0] + 1.0 * state[1], p.u_min, p.u_max))


def episode(loop: ControlLoop, scene: SumoScene, sc, p: ACCParams) -> dict[str, object]:
    """One episode: reset time [s], per-step SUMO and loop times [s], cost."""
    t0 = time.perf_counter()
    state = loop.reset(np.array(sc.x0), sc.v0)
    reset_s = time.perf_counter() - t0
    steps, cost = [], 0.0
    for _ in range(sc.n_steps(p.dt)):
        t0 = time.perf_counter()
        out = loop.step(_law(state, p))
        steps.append(time.perf_counter() - t0)
        state, cost = out.state, cost + out.row["cost"]
    return {"reset": reset_s, "sumo": list(scene.step_s), "step": steps, "cost": cost}


def compare(name: str, episodes: int) -> dict[str, dict[str, list[float]]]:
    """Alternate episodes of ``name`` on both backends; the times pooled per backend."""
    sc = load_scenario(data_dir("routes") / f"{name}.rou.xml")
    p = scenario_params(sc, ACCParams())
    pooled = {b: {"reset": [], "sumo": [], "step": []} for b in BACKENDS}
    sessions = [SumoSession(b) for b in BACKENDS]
    scenes = [SumoScene(sc, seed=1, session=s) for s in sessions]
    loops = [ControlLoop(scene, COMPlant(p), p) for scene in scenes]
    try:
        for _ in range(episodes):
            costs = []
            for backend, loop, scene in zip(BACKENDS, loops, scenes, strict=True):
                out = episode(loop, scene, sc, p)
                pooled[backend]["reset"].append(float(out["reset"]))  # type: ignore[arg-type]
                pooled[backend]["sumo"] += out["sumo"]  # type: ignore[operator]
                pooled[backend]["step"] += out["step"]  # type: ignore[operator]
                costs.append(float(out["cost"]))  # type: ignore[arg-type]
            if not math.isclose(costs[0], costs[1], rel_tol=1e-9):
                raise RuntimeError(f"{name}: costs differ between backends: {costs}")
        assert [s.backend for s in sessions] == list(BACKENDS)
    finally:
        for session in sessions:
            session.close()
    return pooled


def _us(values: list[float]) -> float:
    return float(np.median(values) * 1e6)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=10, help="20 s episodes per backend")
    args = ap.parse_args()
    print(f"load average at start: {os.getloadavg()}; cpus: {os.cpu_count()}")
    head = (
        f"{'scenario':9s} {'backend':8s} | {'SUMO part us':>12s} {'loop step us':>12s} "
        f"{'reset ms':>9s} | {'ratio SUMO part':>15s} {'loop step':>9s} {'reset':>6s}"
    )
    print(head)
    print("-" * len(head))
    for name in ("constant", "cutin"):
        pooled = compare(name, args.episodes)
        base = pooled["libsumo"]
        for backend in BACKENDS:
            t = pooled[backend]
            ratios = [_us(t[k]) / _us(base[k]) for k in ("sumo", "step", "reset")]
            print(
                f"{name:9s} {backend:8s} | {_us(t['sumo']):12.1f} {_us(t['step']):12.1f} "
                f"{_us(t['reset']) / 1e3:9.2f} | {ratios[0]:15.1f} {ratios[1]:9.1f} "
                f"{ratios[2]:6.1f}"
            )
    print(f"costs equal to 1e-9 on both backends; load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
