"""Pick the best of several ``sumo-acc train`` runs by validation cost and ship it in ``agents/``.

docs/formulation.md section 3 protocol: train 3 seeds, keep the best by the validation set (never
by the test grids). The chosen ``best_model.zip`` is copied to ``agents/NAME.zip``; beside it go
``NAME.npz`` (the actor's exact numpy parameters, loaded without torch),
``NAME.json`` (hyper-parameters, seed, steps, wall time, validation cost, versions, git revision,
the selection table and the test figures of sections 4.1-4.2 against IPO) and
``NAME_training.png`` (drawn by ``analysis/training_curve.py`` from the runs' CSV logs).

    python scripts/ship_agent.py RUN [RUN ...] --ipo-cache FILE [--name ddpg_com]

It lives in ``scripts/``, not ``analysis/``, because it evaluates the agent (runs episodes);
analysis scripts only read stored results. (Agents shipped before the move record the command
as ``analysis/ship_agent.py``.)
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import time
from pathlib import Path

import numpy as np

from sumo_acc.controllers.drl import DRLController, load_policy, save_numpy_actor
from sumo_acc.experiment import com_episode
from sumo_acc.params import GRIDS, SINGLE_X0
from sumo_acc.paths import data_dir
from sumo_acc.provenance import provenance
from sumo_acc.report import training
from sumo_acc.rl.evaluation import VALIDATION_SEED, validation_states
from sumo_acc.rl.reference import increase_pct, ipo_costs
from sumo_acc.rl.train import row_cost
from sumo_acc.threads import single_threaded_blas


def _eval_rows(run: Path) -> list[dict[str, str]]:
    with (run / "eval.csv").open() as fh:
        return list(csv.DictReader(fh))


def summarise_run(run: Path) -> dict[str, object]:
    """Best validation cost of a run, with the step and wall time it was reached at."""
    rows = _eval_rows(run)
    best = min(rows, key=row_cost)
    info = json.loads((run / "run.json").read_text())
    return {
        "run": str(run),
        "seed": info["seed"],
        "best_val_cost": row_cost(best),
        "best_step": int(best["steps"]),
        "wall_s_at_best": float(best["wall_s"]),
        "steps_trained": info["steps"],
        "wall_s_trained": info["wall_s"],
        "steps_per_s": info["steps"] / info["wall_s"],  # wall clock, validations included
        "backend": info.get("backend", "sb3"),
        "interrupted": info["interrupted"],
    }


def grid_figures(ctrl: DRLController, states: np.ndarray, cache: Path) -> dict[str, object]:
    """DRL vs IPO average cost over ``states`` and the per-state costs."""
    drl = np.array([com_episode(ctrl, x0).summary["cost"] for x0 in states])
    ipo = ipo_costs(states, cache)
    return {
        "drl_mean_cost": float(drl.mean()),
        "ipo_mean_cost": float(ipo.mean()),
        "vs_ipo_pct": increase_pct(drl, ipo),
        "per_state": [
            {"x0": x.tolist(), "drl": float(d), "ipo": float(i)}
            for x, d, i in zip(states, drl, ipo, strict=True)
        ],
    }


def per_e0(fig: dict[str, object]) -> dict[str, float]:
    """Mean cost increase vs IPO per initial gap error e0 (docs/experiments.md section 4.2)."""
    out: dict[str, float] = {}
    rows = fig["per_state"]
    for e0 in sorted({r["x0"][0] for r in rows}):
        sel = [r for r in rows if r["x0"][0] == e0]
        out[f"{e0:g}"] = increase_pct(
            np.array([r["drl"] for r in sel]), np.array([r["ipo"] for r in sel])
        )
    return out


def main(argv: list[str] | None = None) -> None:
    """Select, copy, evaluate, describe."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="+")
    ap.add_argument("--ipo-cache", type=Path, required=True)
    ap.add_argument("--name", default="ddpg_com")
    ap.add_argument("--command", default="", help="the command lines that produced the runs")
    ap.add_argument(
        "--curve-runs",
        type=Path,
        nargs="*",
        default=None,
        help="runs drawn in the training-curve PNG (default: all)",
    )
    args = ap.parse_args(argv)
    runs = [summarise_run(r) for r in args.runs]
    chosen = min(runs, key=lambda r: r["best_val_cost"])
    run = Path(chosen["run"])
    out = data_dir("agents")
    out.mkdir(exist_ok=True)
    agent = out / f"{args.name}.zip"
    shutil.copyfile(run / "best_model.zip", agent)
    save_numpy_actor(load_policy(agent), agent)  # the torch-free actor DRLController loads
    info = json.loads((run / "run.json").read_text())
    with single_threaded_blas():
        ctrl = DRLController(agent)
        val = validation_states(info["validation"]["n"])
        ipo_val = float(ipo_costs(val, args.ipo_cache).mean())
        t0 = time.perf_counter()
        figures = {
            "single_x0": grid_figures(ctrl, np.array([SINGLE_X0]), args.ipo_cache),
            "normal": grid_figures(ctrl, GRIDS["normal"].states(), args.ipo_cache),
            "cutin": grid_figures(ctrl, GRIDS["cutin"].states(), args.ipo_cache),
        }
        eval_s = time.perf_counter() - t0
    figures["cutin_vs_ipo_pct_by_e0"] = per_e0(figures["cutin"])
    figures["normal_vs_ipo_pct_by_e0"] = per_e0(figures["normal"])
    meta = {
        "agent": agent.name,
        "algo": info["config"]["algo"],
        "hyper_parameters": info["config"],
        "seed": chosen["seed"],
        "steps": chosen["best_step"],
        "wall_s": chosen["wall_s_at_best"],
        "steps_per_s": chosen["steps_per_s"],
        "backend": chosen["backend"],
        "training_run": {**chosen, "run": run.name},
        "validation": {
            "n": len(val),
            "seed": VALIDATION_SEED,
            "cost": chosen["best_val_cost"],
            "ipo_cost": ipo_val,
            "vs_ipo_pct": 100 * (chosen["best_val_cost"] / ipo_val - 1),
        },
        "selection": [{**r, "run": Path(str(r["run"])).name} for r in runs],
        "test": {
            k: (
                {kk: vv for kk, vv in v.items() if kk != "per_state"}
                if isinstance(v, dict) and "per_state" in v
                else v
            )
            for k, v in figures.items()
        },
        "test_eval_s": eval_s,
        "command": args.command,
        "training_provenance": {"git_revision": info["git_revision"], "versions": info["versions"]},
        "shipping_provenance": provenance(),
    }
    agent.with_suffix(".json").write_text(json.dumps(meta, indent=2))
    (out / f"{args.name}_per_state.json").write_text(json.dumps(figures, indent=1))
    training.main(
        [
            *map(str, args.curve_runs or args.runs),
            "--out",
            str(out / f"{args.name}_training.png"),
            "--ipo-cache",
            str(args.ipo_cache),
        ]
    )
    print(
        json.dumps(
            {"chosen": chosen, "validation": meta["validation"], "test": meta["test"]}, indent=2
        )
    )


if __name__ == "__main__":
    main()
