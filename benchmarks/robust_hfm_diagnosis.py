"""Why the robust agent loses on the HFM drive cycles (docs/rl.md, "The robust agent").

Prints, all measured in this run:

1. the HFM's step responses from cruise at 5, 15 and 25 m/s: the delay and first-order lag of a
   free fit (``sumo_acc.plants.prius.validation.fit_lag_and_delay``), the acceleration reached;
2. per agent and drive cycle, the episode cost on the HFM beside the COM at 0 s and at the
   HFM's 0.2 s delay, split into its gap, input and jerk terms (docs/formulation.md
   section 2), with the delay and lag fitted to the agent's own commands on the HFM;
3. on HWFET, the cost terms by phase of the lead (accelerating, cruising, braking);
4. each actor's small-signal gains at the equilibrium (central differences of the command).

    python benchmarks/robust_hfm_diagnosis.py [--agents A.zip B.zip ...] [--cycles hwfet ...]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.batch.parsing import parse_batch
from sumo_acc.batch.runner import run_in_memory
from sumo_acc.controllers.drl import load_actor
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius.plant import PriusPlant
from sumo_acc.plants.prius.validation import Trace, fit_lag_and_delay
from sumo_acc.rl.evaluation import policy_commands

SPEEDS = (5.0, 15.0, 25.0)  # cruise speeds of the step responses [m/s]
STEPS = (0.5, 1.0, 2.0, -1.0, -3.0)  # command steps [m/s^2]
PHASE = 0.1  # |lead acceleration| above which the lead accelerates or brakes [m/s^2]
TERMS = ("c_e", "c_u", "c_j")


def step_responses(p: ACCParams) -> None:
    """Free fit of delay and lag to each step response of the HFM."""
    plant = PriusPlant(p)
    print("HFM step responses from cruise (free fit: delay, lag; a after 3 s)")
    for v0 in SPEEDS:
        cells = []
        for du in STEPS:
            plant.reset(EgoState(0.0, v0, 0.0))
            n = 30
            a = np.zeros(n + 1)
            v = np.full(n, v0)
            for k in range(n):
                ego = plant.step(du)
                a[k + 1], v[k] = ego.a, ego.v
            u = np.full(n, du)
            trace = Trace(np.arange(n) * p.dt, u, a[:n], v, v, plant.delay, p.dt)
            fit = fit_lag_and_delay(trace)
            cells.append(f"{du:+.1f}: {fit.delay:.1f} s {fit.tau:.2f} s {a[-1]:+.2f}")
        print(f"  {v0:4.0f} m/s  " + " | ".join(cells))


def _episodes(agents: dict[str, Path], route: str) -> list[Any]:
    """One cycle for every agent on the HFM and on the COM at 0 and 0.2 s (in this process)."""
    doc = {
        "batch": {"name": "robust_hfm_diagnosis"},
        "scenarios": [{"name": "c", "kind": "sumo", "route": route, "x0": [0.0] * 3, "v0": 0.0}],
        "controllers": [{"name": n, "kind": "drl", "agent": str(a)} for n, a in agents.items()],
        "plants": [{"kind": "hfm"}, {"kind": "com", "delay": [0.0, 0.2]}],
    }
    spec = parse_batch(doc, data_dir("experiments") / "robust_hfm_diagnosis.toml")
    return run_in_memory(spec, raise_errors=True)


def _terms(tr: Any, mask: Any = slice(None)) -> str:
    return " ".join(f"{k} {float(tr[k][mask].sum()):7.2f}" for k in TERMS)


def cycle_costs(agents: dict[str, Path], cycle: str, p: ACCParams) -> dict[str, Any]:
    """Cost and terms per agent and plant on ``cycle``; the HFM trajectories by agent."""
    route = f"routes/{cycle}.rou.xml"
    hfm: dict[str, Any] = {}
    print(f"{cycle}: episode cost (gap c_e, input c_u, jerk c_j)")
    for out in _episodes(agents, route):
        r, tr = out.record, out.result.trajectory
        plant = "hfm" if r.get("plant") == "hfm" or "engine_on" in tr else f"com {r['delay']:g} s"
        line = f"  {r['controller'].split()[0]:12s} {plant:10s} {r['cost']:8.2f}  {_terms(tr)}"
        if plant == "hfm":
            hfm[r["controller"].split()[0]] = tr
            u, a, v = (tr[k].to_numpy() for k in ("u", "a", "v_ego"))
            fit = fit_lag_and_delay(Trace(tr["t"].to_numpy(), u, a, v, v, 0.2, p.dt))
            line += f"  fit on its commands: delay {fit.delay:.1f} s, lag {fit.tau:.3f} s"
        print(line)
    return hfm


def phases(hfm: dict[str, Any]) -> None:
    """Cost terms of each agent's HFM episode by what the lead does."""
    print(f"by phase of the lead (|a_lead| > {PHASE} m/s^2), HFM:")
    for name, tr in hfm.items():
        a_lead = tr["a_lead"].to_numpy()
        for label, mask in (
            ("accelerating", a_lead > PHASE),
            ("cruising", np.abs(a_lead) <= PHASE),
            ("braking", a_lead < -PHASE),
        ):
            e = tr["e"].to_numpy()[mask]
            print(
                f"  {name:12s} {label:12s} {int(mask.sum()):5d} steps  {_terms(tr, mask)}  "
                f"mean e {e.mean():+.3f} m, rms e {np.sqrt(np.mean(e**2)):.3f} m"
            )


def _command(actor: Any, k: int, x: np.ndarray, p: ACCParams) -> float:
    """The actor's command [m/s^2] at x = [e, e_v, a], the k commands in flight equal to a."""
    obs = np.concatenate([x, np.full(k, x[2])])[:, None]
    return float(policy_commands(actor, obs, p)[0])


def gains(agents: dict[str, Path], p: ACCParams, h: float = 1e-3) -> None:
    """du/de, du/de_v and du/da with the commands in the observation equal to a (steady)."""
    print("small-signal gains at the equilibrium: du/de [1/s^2], du/de_v [1/s], du/da [-]")
    for name, path in agents.items():
        actor = load_actor(path)
        k = actor.weights[0].shape[1] - 3
        g = [
            (_command(actor, k, dx, p) - _command(actor, k, -dx, p)) / (2 * h)
            for dx in np.eye(3) * h
        ]
        print(f"  {name:12s} {g[0]:.3f} {g[1]:.3f} {g[2]:.3f}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    agents_dir = data_dir("agents")
    default = [agents_dir / "ddpg_com.zip", agents_dir / "ddpg_robust.zip"]
    ap.add_argument("--agents", type=Path, nargs="+", default=default)
    ap.add_argument("--cycles", nargs="+", default=["hwfet", "ftp75", "us06"])
    args = ap.parse_args(argv)
    p = ACCParams()
    t0 = time.perf_counter()
    print(f"load average {os.getloadavg()[0]:.2f}")
    step_responses(p)
    agents = {a.stem: a for a in args.agents}
    gains(agents, p)
    for cycle in args.cycles:
        hfm = cycle_costs(agents, cycle, p)
        if cycle == "hwfet":
            phases(hfm)
    print(f"wall {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
