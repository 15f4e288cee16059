"""Scenario MPC against the nominal and the preview MPC on the same seeds, in one run.

Behind a COM point lead whose acceleration is a seeded Ornstein-Uhlenbeck process (the batch
option ``lead_ou``, drawn from the episode seed: sumo_acc.disturbance), from the steady state
at 20 m/s, over the same ``--seeds`` episodes (default 20), under two disturbances:

- ``assumed``: the OU lead the scenario MPC samples its scenarios from (std 1.0 m/s^2, 2 s);
- ``unassumed``: a lead twice as agitated (std 2.0 m/s^2, 2 s) and measurement noise on gap
  and relative speed (0.5 m, 0.3 m/s; the sensor stage, docs/observation.md section 2) that
  none of the controllers models;
- ``hfm-flat`` and ``hfm-road``: the assumed OU lead with the Prius HFM as the plant, on a flat
  road in still air and on rolling hills (+-4 % grade, 400 m long) into a 10 m/s headwind
  (docs/prius.md section 3.1): road load that no controller models (nor the LLC's feedforward).

Controllers: the paper's MPC (h = 5 s), the preview MPC (the measured lead acceleration
decaying over the OU's correlation time, docs/mpc.md "Lead-acceleration preview") and the
scenario MPC (K scenarios, docs/mpc.md "Robust MPC"). Printed per controller and condition:
mean and 95 % confidence interval (Student t over the seeds) of the episode cost and of the
safety-constraint violations (docs/safety.md), the minimum gap over all seeds, and the median
time per control step. The cost always uses the true state. Then the paired differences
(scenario MPC - paper MPC, and preview MPC - paper MPC, seed by seed on the same lead) with
their 95 % Student-t confidence interval and the two-sided paired t-test's p value: a gain is
significant at 5 % when the interval excludes 0.

Usage: ``nice python benchmarks/robust_mpc.py [--seeds 20] [--scenarios 4] [--conditions
assumed,unassumed] [--json]``; each condition's tables are printed as soon as it is done.
Times are measured on whatever else the machine runs: compare the columns of one run.
"""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

import numpy as np
from scipy import stats

from sumo_acc.commands._common import format_table
from sumo_acc.controllers import MPC, Controller
from sumo_acc.controllers.robust_mpc import ScenarioMPC
from sumo_acc.controllers.robust_mpc_config import ScenarioMPCConfig
from sumo_acc.disturbance import OUConfig, ou_lead_profile
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig
from sumo_acc.plants.prius.params import HFMConfig
from sumo_acc.scene import PointLeadScene
from sumo_acc.sensor import PERFECT, SensorConfig
from sumo_acc.threads import single_threaded_blas

V0 = 20.0  # ego (and lead) initial speed [m/s]
ASSUMED = OUConfig(1.0, 2.0)
HFM_ROAD = HFMConfig(grade_amp_pct=4.0, grade_wavelength=400.0, headwind=10.0)
# condition -> (lead OU, sensor, plant config)
CONDITIONS: dict[str, tuple[OUConfig, SensorConfig, Any]] = {
    "assumed": (ASSUMED, PERFECT, COMConfig()),
    "unassumed": (
        OUConfig(2.0, 2.0),
        SensorConfig(noise_gap=0.5, noise_rel_speed=0.3),
        COMConfig(),
    ),
    "hfm-flat": (ASSUMED, PERFECT, HFMConfig()),
    "hfm-road": (ASSUMED, PERFECT, HFM_ROAD),
}
DIFF_HEAD = ("condition", "difference", "d cost", "d cost 95% CI", "p", "d viol.", "d viol. CI")
DIFF_HEAD += ("significant",)
HEAD = ("condition", "controller", "cost", "cost 95% CI", "violations", "viol. 95% CI")
HEAD += ("gap_min m", "ms/step")


def controllers(params: ACCParams, k: int) -> dict[str, Controller]:
    """The three controllers compared (built once, reset per episode)."""
    cfg = ScenarioMPCConfig(5.0, k, ASSUMED.std, ASSUMED.tau)
    return {
        "paper MPC": MPC(params, 5.0),
        "preview MPC": MPC(params, 5.0, preview="measured", preview_decay=ASSUMED.tau),
        f"scenario MPC K={k}": ScenarioMPC(params, cfg),
    }


def episode(
    ctrl: Controller, ou: OUConfig, sensor: SensorConfig, plant: Any, seed: int, p: ACCParams
) -> dict:
    """One seeded episode; its summary."""
    lead = ou_lead_profile(ou, p.n_steps, p.dt, seed, V0)
    with ControlLoop(PointLeadScene(lead), make_plant(plant, p), p, sensor=sensor) as loop:
        return run_episode(ctrl, loop, np.zeros(3), V0, seed=seed).summary


def paired(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Mean of x - y, the half-width of its 95 % Student-t interval, the paired t-test's p."""
    d = x - y
    mean, half = interval(d)
    if d.size < 2 or not np.any(d != d[0]):
        return mean, half, 0.0 if mean != 0.0 else 1.0
    return mean, half, float(stats.ttest_rel(x, y).pvalue)


def differences(cond: str, runs: dict[str, list[dict]], k: int) -> list[dict[str, str]]:
    """The paired-difference rows of one condition (each method against the paper MPC)."""
    base = runs["paper MPC"]
    rows = []
    for label in (f"scenario MPC K={k}", "preview MPC"):
        cost = paired(*(np.array([r["cost"] for r in rs]) for rs in (runs[label], base)))
        viol = paired(
            *(np.array([float(r["safety_violations"]) for r in rs]) for rs in (runs[label], base))
        )
        sig = "yes" if abs(cost[0]) > cost[1] else "no"
        cells = [cond, f"{label} - paper", f"{cost[0]:+.3f}", f"+-{cost[1]:.3f}", f"{cost[2]:.3g}"]
        cells += [f"{viol[0]:+.2f}", f"+-{viol[1]:.2f}", sig]
        rows.append(dict(zip(DIFF_HEAD, cells, strict=True)))
    return rows


def interval(x: np.ndarray) -> tuple[float, float]:
    """Mean and the half-width of its 95 % Student-t confidence interval."""
    half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size) if x.size > 1 else 0.0
    return float(x.mean()), float(half)


def run_condition(
    cond: str, ctrls: dict[str, Controller], seeds: int, params: ACCParams
) -> tuple[list[dict], dict[str, list[dict]], dict[str, dict]]:
    """One condition for every controller: its table rows, the runs, the JSON entries."""
    ou, sensor, plant = CONDITIONS[cond]
    rows, by_ctrl, out = [], {}, {}
    for label, ctrl in ctrls.items():
        runs = [episode(ctrl, ou, sensor, plant, s, params) for s in range(seeds)]
        by_ctrl[label] = runs
        cost, ci = interval(np.array([r["cost"] for r in runs]))
        viol, vci = interval(np.array([float(r["safety_violations"]) for r in runs]))
        gap = min(r["gap_min"] for r in runs)
        ms = 1e3 * float(np.median([r["solve_s_median"] for r in runs]))
        out[f"{cond}/{label}"] = {"cost": cost, "cost_ci": ci, "violations": viol}
        out[f"{cond}/{label}"].update({"violations_ci": vci, "gap_min": gap, "ms": ms})
        cells = [cond, label, f"{cost:.3f}", f"+-{ci:.3f}", f"{viol:.2f}", f"+-{vci:.2f}"]
        rows.append(dict(zip(HEAD, [*cells, f"{gap:.2f}", f"{ms:.2f}"], strict=True)))
    return rows, by_ctrl, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--scenarios", type=int, default=4)
    ap.add_argument("--conditions", default=",".join(CONDITIONS))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    conds = args.conditions.split(",")
    unknown = sorted(set(conds) - set(CONDITIONS))
    if unknown:
        ap.error(f"--conditions: unknown {', '.join(unknown)}; choose from {', '.join(CONDITIONS)}")
    params = ACCParams()
    diffs, out = [], {}
    with single_threaded_blas():
        ctrls = controllers(params, args.scenarios)
        for cond in conds:
            rows, by_ctrl, entries = run_condition(cond, ctrls, args.seeds, params)
            out.update(entries)
            mine = differences(cond, by_ctrl, args.scenarios)
            diffs += mine
            print(format_table(rows, HEAD))
            print(
                "paired differences on the same seeds (negative d cost: cheaper than the paper MPC)"
            )
            print(format_table(mine, DIFF_HEAD))
            print(f"seeds 0..{args.seeds - 1}; load average {os.getloadavg()[0]:.2f}", flush=True)
    if args.json:
        print(json.dumps({"summary": out, "paired": diffs}, indent=1))


if __name__ == "__main__":
    main()
