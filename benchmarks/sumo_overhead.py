"""SUMO's share of a control step, against the pure-COM loop in the same run.

SUMO's part of a step is :meth:`SumoScene.advance` + :meth:`SumoScene.observe`: writing the ego's
motion back, driving the lead (constant speed or its cycle), the cut-in trigger, one
``simulationStep``, collision check and the leader read-out. The pure-COM baseline is the same
:class:`ControlLoop` with the point-lead scene. Both run a linear ACC law (no solver) on the COM
plant so the figures are the loop's own. Target: SUMO's part < 50 us median.

Usage: ``python benchmarks/sumo_overhead.py [--episodes 20]``.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from sumo_acc.loop import ControlLoop
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.com import COMPlant
from sumo_acc.scene import LeadView, PointLeadScene, Scene, StepEvents
from sumo_acc.traffic import SumoScene, load_scenario, scenario_params

TARGET_US = 50.0


class TimedScene:
    """Delegates to a scene and records the wall time of advance() + the following observe()."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.times: list[float] = []
        self._t = 0.0

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> EgoState:
        """Delegate."""
        return self.scene.reset(x0, v0, params)

    def observe(self) -> LeadView:
        """Delegate; stop the clock started by advance()."""
        view = self.scene.observe()
        if self._t:
            self.times.append(time.perf_counter() - self._t)
            self._t = 0.0
        return view

    def advance(self, ego: EgoState) -> StepEvents:
        """Start the clock and delegate."""
        self._t = time.perf_counter()
        return self.scene.advance(ego)

    def close(self) -> None:
        """Delegate."""
        self.scene.close()


def _law(state: np.ndarray, p: ACCParams) -> float:
    return float(np.clip(0.3 * state[0] + 1.0 * state[1], p.u_min, p.u_max))


def run(
    scene: Scene, p: ACCParams, x0, v0: float, n_steps: int, episodes: int
) -> tuple[list, list]:
    timed = TimedScene(scene)
    steps: list[float] = []
    with ControlLoop(timed, COMPlant(p), p) as loop:
        for _ in range(episodes):
            state = loop.reset(x0, v0)
            for _ in range(n_steps):
                u = _law(state, p)
                t0 = time.perf_counter()
                out = loop.step(u)
                steps.append(time.perf_counter() - t0)
                state = out.state
                if out.events.collision:
                    raise RuntimeError(out.events.detail)
    return timed.times, steps


def _us(values: list[float], q: float) -> float:
    return float(np.percentile(values, q) * 1e6)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=20, help="20 s episodes per scenario")
    args = ap.parse_args()
    print(f"load average at start: {os.getloadavg()}; cpus: {os.cpu_count()}")
    rows = []
    for name, episodes in (("constant", args.episodes), ("cutin", args.episodes), ("hwfet", 1)):
        sc = load_scenario(data_dir("routes") / f"{name}.rou.xml")
        p = scenario_params(sc, ACCParams())
        scene_t, step_t = run(SumoScene(sc), p, sc.x0, sc.v0, sc.n_steps(p.dt), episodes)
        com_scene_t, com_step_t = run(PointLeadScene(), p, sc.x0, sc.v0, sc.n_steps(p.dt), episodes)
        rows.append((name, len(scene_t), scene_t, step_t, com_scene_t, com_step_t))
    head = (
        f"{'scenario':9s} {'steps':>6s} | {'SUMO part us: median':>21s} {'p90':>6s} {'p99':>6s}"
        f" | {'COM scene us':>12s} | {'step us: SUMO loop':>18s} {'COM loop':>9s} | target"
    )
    print(head)
    print("-" * len(head))
    all_sumo = []
    for name, n, st, lt, cst, clt in rows:
        all_sumo += st
        med = _us(st, 50)
        print(
            f"{name:9s} {n:6d} | {med:21.1f} {_us(st, 90):6.1f} {_us(st, 99):6.1f} | "
            f"{_us(cst, 50):12.2f} | {_us(lt, 50):18.1f} {_us(clt, 50):9.1f} | "
            f"{'PASS' if med < TARGET_US else 'FAIL'} (<{TARGET_US:g})"
        )
    med = _us(all_sumo, 50)
    print(
        f"all SUMO steps: median {med:.1f} us over {len(all_sumo)} steps -> "
        f"{'PASS' if med < TARGET_US else 'FAIL'}; load average at end: {os.getloadavg()}"
    )


if __name__ == "__main__":
    main()
