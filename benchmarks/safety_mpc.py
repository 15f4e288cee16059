"""Hard-constrained MPC against the nominal MPC and the constrained optimum, in one run.

On the COM scenarios of docs/safety.md section 5 (a cut-in at a 5 m gap; a lead braking at 3
or 6 m/s^2 from t = 2 s to standstill, both from steady following at 20 m/s), one episode each
of the nominal MPC, ``mpc-safe`` under each lead model and ``ipo-safe`` knowing the scenario's
lead, with collisions ending the episode. Prints per controller: the episode cost, violation
steps, min gap, collision and impact speed, infeasible steps, and the mean and median time per
control step; the last column is the safe MPC's per-step time relative to the nominal MPC's
measured in the same run (compare ratios, not absolute times, on a loaded machine).

Usage: ``nice python benchmarks/safety_mpc.py [--episode 20] [--horizon 5]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os

import numpy as np

from sumo_acc.controllers.mpc import MPC
from sumo_acc.controllers.safe_mpc import SafeIPO, SafeMPC
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.safety import braking_profile
from sumo_acc.scene import PointLeadScene

V0 = 20.0  # ego speed [m/s]
SCENARIOS = {  # name -> (x0, lead braking (t_start s, decel m/s^2) or None)
    "cutin": ((-17.5, -5.0, 0.0), None),
    "brake3": ((0.0, 0.0, 0.0), (2.0, 3.0)),
    "brake6": ((0.0, 0.0, 0.0), (2.0, 6.0)),
}


def controllers(p: ACCParams, horizon: float, brake: tuple[float, float] | None) -> dict:
    out: dict = {"mpc": MPC(p, horizon=horizon)}
    for model in ("constant", "measured", "braking"):
        out[f"mpc-safe ({model})"] = SafeMPC(p, horizon=horizon, lead_model=model)
    out["ipo-safe"] = SafeIPO(p, lead_brake=brake)
    return out


def run(p: ACCParams, name: str, horizon: float) -> list[dict]:
    x0, brake = SCENARIOS[name]
    v_lead = V0 + x0[1]
    prof = braking_profile(v_lead, brake[1], brake[0], p.dt, p.n_steps) if brake else None
    rows = []
    for label, ctrl in controllers(p, horizon, brake).items():
        scene = PointLeadScene(prof, detect_collisions=True)
        with ControlLoop(scene, COMPlant(p), p) as loop:
            res = run_episode(ctrl, loop, np.array(x0), V0)
        s = res.summary
        mean = s.get("solve_s_total", np.nan) / max(1, len(res.rows))
        rows.append({"scenario": name, "controller": label, **s, "step_mean": mean})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episode", type=float, default=20.0, help="episode length [s]")
    ap.add_argument("--horizon", type=float, default=5.0, help="MPC horizon [s]")
    args = ap.parse_args()
    p = dataclasses.replace(ACCParams(), episode_s=args.episode)
    load = os.getloadavg()[0]
    print(f"load average {load:.2f}; episode {args.episode:g} s, h {args.horizon:g} s")
    head = "scenario controller cost viol gap_min coll impact infeas step_mean_ms step_med_ms x_mpc"
    print(head)
    for name in SCENARIOS:
        rows = run(p, name, args.horizon)
        base = rows[0]["step_mean"]
        for r in rows:
            mean = r["step_mean"]
            print(
                f"{r['scenario']} {r['controller']!r} {r['cost']:.3f} {r['safety_violations']} "
                f"{r['gap_min']:.2f} {r['collision']} {r['impact_speed']:.2f} "
                f"{r.get('infeasible_steps', '-')} {mean * 1e3:.2f} "
                f"{(r.get('solve_s_median') or float('nan')) * 1e3:.2f} {mean / base:.1f}"
            )


if __name__ == "__main__":
    main()
