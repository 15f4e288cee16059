"""Hard-constrained MPC against the nominal MPC and the constrained optimum, in one run.

On the COM scenarios of docs/safety.md section 5 (a cut-in at a 5 m gap; a lead braking at 3
or 6 m/s^2 from t = 2 s to standstill, both from steady following at 20 m/s), one episode each
of the nominal MPC, ``mpc-safe`` under each lead model and ``ipo-safe`` knowing the scenario's
lead, with collisions ending the episode; each ``mpc-safe`` twice, its constrained steps solved
by the tailored interior point and by IPOPT. Prints per controller: the episode cost, violation
steps, min gap, collision and impact speed, active and infeasible steps, the mean time per
control step and per constrained solve, and the per-step time relative to the nominal MPC's;
then per lead model the interior point against IPOPT: the constrained solve's mean time ratio
and the episode cost difference. All measured in the same run (compare ratios, not absolute
times, on a loaded machine; the load average is printed).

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


LEAD_MODELS = ("constant", "measured", "braking")
QP_SOLVERS = ("interior-point", "ipopt")


def controllers(p: ACCParams, horizon: float, brake: tuple[float, float] | None) -> dict:
    out: dict = {"mpc": MPC(p, horizon=horizon)}
    for model in LEAD_MODELS:
        for solver in QP_SOLVERS:
            ctrl = SafeMPC(p, horizon=horizon, lead_model=model, qp_solver=solver)
            out[f"mpc-safe ({model}, {solver})"] = ctrl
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
        d = ctrl.diagnostics()
        active = d.get("constraint_active_steps", 0)
        qp_mean = d["qp_s_total"] / active if active else np.nan
        extra = {"step_mean": mean, "active": active, "qp_mean": qp_mean}
        rows.append({"scenario": name, "controller": label, **s, **extra})
    return rows


def compare(rows: list[dict]) -> None:
    """Per lead model: IPOPT's constrained-solve time over the interior point's; cost change."""
    by = {r["controller"]: r for r in rows}
    for model in LEAD_MODELS:
        ip, ref = by[f"mpc-safe ({model}, interior-point)"], by[f"mpc-safe ({model}, ipopt)"]
        if not ip["active"]:
            continue
        print(
            f"  {model}: constrained solve ipopt/interior-point "
            f"{ref['qp_mean'] / ip['qp_mean']:.1f}x"
            f" ({ref['qp_mean'] * 1e3:.2f} vs {ip['qp_mean'] * 1e3:.2f} ms), episode cost "
            f"rel. diff {(ip['cost'] - ref['cost']) / ref['cost']:+.1e}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episode", type=float, default=20.0, help="episode length [s]")
    ap.add_argument("--horizon", type=float, default=5.0, help="MPC horizon [s]")
    args = ap.parse_args()
    p = dataclasses.replace(ACCParams(), episode_s=args.episode)
    load = os.getloadavg()[0]
    print(f"load average {load:.2f}; episode {args.episode:g} s, h {args.horizon:g} s")
    print("scenario controller cost viol gap_min coll impact active infeas step_ms qp_ms x_mpc")
    for name in SCENARIOS:
        rows = run(p, name, args.horizon)
        base = rows[0]["step_mean"]
        for r in rows:
            mean = r["step_mean"]
            print(
                f"{r['scenario']} {r['controller']!r} {r['cost']:.3f} {r['safety_violations']} "
                f"{r['gap_min']:.2f} {r['collision']} {r['impact_speed']:.2f} "
                f"{r['active']} {r.get('infeasible_steps', '-')} {mean * 1e3:.2f} "
                f"{r['qp_mean'] * 1e3:.2f} {mean / base:.1f}"
            )
        compare(rows)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
