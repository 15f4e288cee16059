"""The DRL safety filter against both parents in the safety study's scenarios (docs/safety.md 7).

The scenarios of ``experiments/beyond_safety.toml`` (COM: a close cut-in, a lead braking at
3 and at 6 m/s^2 from steady following; episodes end at a collision), run through the batch
engine in this process for ``drl``, ``drl-safe`` and ``mpc-safe`` under each lead model. Per
scenario and controller: episode cost, safety-constraint violations [steps], collision, smallest
gap [m], the filter's interventions (share of steps, mean and largest correction [m/s^2]) and
the controller's compute per step (mean and largest [ms], the loop's own timing of ``act``).

    python benchmarks/drl_safe.py [--agent agents/ddpg_com.zip] [--quick]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from sumo_acc.batch.parsing import parse_batch
from sumo_acc.batch.runner import run_in_memory
from sumo_acc.controllers.drl import default_agent_path
from sumo_acc.paths import data_dir

LEAD_MODELS = ("constant", "measured", "braking")
SCENARIOS = [
    {"name": "cutin", "kind": "com", "x0": [-17.5, -5.0, 0.0], "v0": 20.0},
    {"name": "brake3", "kind": "com", "x0": [0.0, 0.0, 0.0], "v0": 20.0, "lead_brake": [2.0, 3.0]},
    {"name": "brake6", "kind": "com", "x0": [0.0, 0.0, 0.0], "v0": 20.0, "lead_brake": [2.0, 6.0]},
]


def controllers(agent: Path) -> list[dict[str, Any]]:
    """drl, then drl-safe and mpc-safe under each lead model (b_lead 6 m/s^2)."""
    out: list[dict[str, Any]] = [{"name": "drl", "kind": "drl", "agent": str(agent)}]
    for model in LEAD_MODELS:
        out.append(
            {"name": f"drl-safe-{model}", "kind": "drl-safe", "agent": str(agent),
             "lead_model": model}
        )  # fmt: skip
        out.append({"name": f"mpc-safe-{model}", "kind": "mpc-safe", "lead_model": model})
    return out


def row(outcome: Any) -> dict[str, Any]:
    """The printed figures of one episode."""
    rec, diag = outcome.record, outcome.result.diagnostics
    steps = max(int(rec["steps"]), 1)
    return {
        "scenario": rec["scenario"],
        "controller": rec["controller"].split()[0],
        "cost": float(rec["cost"]),
        "viol": int(rec["safety_violations"]),
        "collision": bool(rec["collisions"]) if "collisions" in rec else False,
        "gap_min": float(rec["gap_min"]),
        "interv": float(diag.get("filter_intervention_rate", 0.0)),
        "corr_mean": float(diag.get("filter_correction_mean", 0.0)),
        "corr_max": float(diag.get("filter_correction_max", 0.0)),
        "ms_mean": 1e3 * float(rec["solve_s_total"]) / steps,
        "ms_max": 1e3 * float(rec["solve_s_max"]),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agent", type=Path, default=default_agent_path())
    ap.add_argument("--quick", action="store_true", help="10 s episodes")
    args = ap.parse_args(argv)
    doc: dict[str, Any] = {
        "batch": {"name": "drl_safe"},
        "params": {"episode_s": 10.0} if args.quick else {},
        "scenarios": [dict(s, stop_at_collision=True) for s in SCENARIOS],
        "controllers": controllers(args.agent),
        "plants": [{"kind": "com"}],
    }
    spec = parse_batch(doc, data_dir("experiments") / "drl_safe.toml")
    rows = [row(o) for o in run_in_memory(spec, raise_errors=True)]
    print(f"load average {os.getloadavg()[0]:.2f}; agent {args.agent}")
    head = f"{'scenario':8s} {'controller':20s} {'cost':>9s} {'viol':>5s} {'coll':>5s}"
    head += f" {'gap_min':>8s} {'interv':>7s} {'corr':>6s} {'corrmx':>6s}"
    print(head + f" {'ms':>7s} {'msmax':>7s}")
    for r in rows:
        print(
            f"{r['scenario']:8s} {r['controller']:20s} {r['cost']:9.3f} {r['viol']:5d} "
            f"{r['collision']!s:>5s} {r['gap_min']:8.2f} {100 * r['interv']:6.1f}% "
            f"{r['corr_mean']:6.2f} {r['corr_max']:6.2f} {r['ms_mean']:7.3f} {r['ms_max']:7.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
