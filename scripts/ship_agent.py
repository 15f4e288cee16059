"""Pick the best of several ``sumo-acc train`` runs by validation cost and ship it in ``agents/``.

docs/formulation.md section 3 protocol: train 3 seeds, keep the best by the validation set (never
by the test grids). The chosen ``best_model.zip`` is copied to ``agents/NAME.zip``; beside it go
``NAME.npz`` (the actor's exact numpy parameters, loaded without torch),
``NAME.json`` (hyper-parameters, seed, steps, wall time, validation cost, versions, git revision,
the selection table and the test figures of sections 4.1-4.2 against IPO) and
``NAME_training.png`` (drawn by ``analysis/training_curve.py`` from the runs' CSV logs).

    python scripts/ship_agent.py RUN [RUN ...] --ipo-cache FILE [--name ddpg_com]
        [--select grids --selection-ipo-cache agents/selection_ipo_reference.json]

``--select grids`` picks, instead of the runs' best validated model, the snapshot (runs trained
with ``--snapshots``) with the best selection score of ``sumo_acc.rl.evaluation`` (docs/rl.md,
"Selection that predicts the grids"); the test grids still play no part in the choice.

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

from sumo_acc.controllers.drl import DRLController, load_actor, load_policy, save_numpy_actor
from sumo_acc.experiment import com_episode
from sumo_acc.params import GRIDS, SINGLE_X0
from sumo_acc.paths import data_dir
from sumo_acc.provenance import provenance
from sumo_acc.report import training
from sumo_acc.rl.evaluation import (
    SELECTION_SEED,
    SELECTION_SIZE,
    VALIDATION_SEED,
    com_episode_costs,
    selection_figures,
    selection_states,
    validation_states,
)
from sumo_acc.rl.reference import increase_pct, ipo_costs
from sumo_acc.rl.train import SNAPSHOTS, row_cost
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
        "command": info.get("command", ""),
        "agent_file": str(run / "best_model.zip"),
    }


def select_snapshot(runs: list[dict[str, object]], sel_cache: Path) -> dict[str, object]:
    """The run summary of the snapshot with the lowest selection score, over all ``runs``.

    Its ``best_*`` fields become the snapshot's (step, wall time from ``eval.csv``, its val20
    cost) and ``selection`` holds its selection figures [% over IPO].
    """
    states = selection_states()
    ipo = {k: float(ipo_costs(x, sel_cache).mean()) for k, x in states.items()}
    val = validation_states()
    best: dict[str, object] | None = None
    for summary in runs:
        run = Path(str(summary["run"]))
        walls = {int(r["steps"]): float(r["wall_s"]) for r in _eval_rows(run)}
        for snap in sorted((run / SNAPSHOTS).glob("*.zip")):
            actor = load_actor(snap)
            figs = selection_figures(actor, states, ipo)
            if best is None or figs["score"] < best["selection"]["score"]:  # type: ignore[index]
                step = int(snap.stem.split("_")[0])
                best = {
                    **summary,
                    "best_val_cost": float(com_episode_costs(actor, val).mean()),
                    "best_step": step,
                    "wall_s_at_best": walls[step],
                    "agent_file": str(snap),
                    "selection": {**figs, "snapshot": snap.name},
                }
    if best is None:
        raise SystemExit("--select grids: no snapshots in the runs (train with --snapshots)")
    return best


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


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command line."""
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
    ap.add_argument(
        "--select",
        choices=("val20", "grids"),
        default="val20",
        help="val20: the runs' best validated model; grids: the best snapshot by selection score",
    )
    ap.add_argument(
        "--selection-ipo-cache",
        type=Path,
        default=data_dir("agents") / "selection_ipo_reference.json",
    )
    return ap.parse_args(argv)


def test_figures(agent: Path, ipo_cache: Path) -> tuple[dict[str, object], float]:
    """The agent against IPO at x0 = [5, 5, 0] and on both grids, and the seconds it took."""
    ctrl = DRLController(agent)
    t0 = time.perf_counter()
    figures = {
        "single_x0": grid_figures(ctrl, np.array([SINGLE_X0]), ipo_cache),
        "normal": grid_figures(ctrl, GRIDS["normal"].states(), ipo_cache),
        "cutin": grid_figures(ctrl, GRIDS["cutin"].states(), ipo_cache),
    }
    eval_s = time.perf_counter() - t0
    figures["cutin_vs_ipo_pct_by_e0"] = per_e0(figures["cutin"])
    figures["normal_vs_ipo_pct_by_e0"] = per_e0(figures["normal"])
    return figures, eval_s


def metadata(
    args: argparse.Namespace,
    runs: list[dict[str, object]],
    chosen: dict[str, object],
    figures: dict[str, object],
    eval_s: float,
) -> dict[str, object]:
    """``NAME.json``: recipe, the chosen run and snapshot, selection, test figures, provenance."""
    run = Path(str(chosen["run"]))
    info = json.loads((run / "run.json").read_text())
    val = validation_states(info["validation"]["n"])
    ipo_val = float(ipo_costs(val, args.ipo_cache).mean())
    best_val = float(chosen["best_val_cost"])  # type: ignore[arg-type]
    grids = args.select == "grids"
    return {
        "agent": f"{args.name}.zip",
        "algo": info["config"]["algo"],
        "hyper_parameters": info["config"],
        "seed": chosen["seed"],
        "steps": chosen["best_step"],
        "wall_s": chosen["wall_s_at_best"],
        "steps_per_s": chosen["steps_per_s"],
        "backend": chosen["backend"],
        "training_run": {
            **chosen,
            "run": run.name,
            "agent_file": Path(str(chosen["agent_file"])).name,
        },
        "validation": {
            "n": len(val),
            "seed": VALIDATION_SEED,
            "cost": best_val,
            "ipo_cost": ipo_val,
            "vs_ipo_pct": 100 * (best_val / ipo_val - 1),
        },
        "selection": [{**r, "run": Path(str(r["run"])).name} for r in runs],
        "selected_by": {
            "method": args.select,
            "seed": SELECTION_SEED if grids else VALIDATION_SEED,
            "states_per_grid_box": SELECTION_SIZE if grids else None,
            **dict(chosen.get("selection", {})),  # type: ignore[call-overload]
        },
        "test": {
            k: (
                {kk: vv for kk, vv in v.items() if kk != "per_state"}
                if isinstance(v, dict) and "per_state" in v
                else v
            )
            for k, v in figures.items()
        },
        "test_eval_s": eval_s,
        "command": args.command or "; ".join(str(r["command"]) for r in runs if r["command"]),
        "training_provenance": {"git_revision": info["git_revision"], "versions": info["versions"]},
        "shipping_provenance": provenance(),
    }


def main(argv: list[str] | None = None) -> None:
    """Select, copy, evaluate, describe."""
    args = parse_args(argv)
    runs = [summarise_run(r) for r in args.runs]
    with single_threaded_blas():
        chosen = (
            select_snapshot(runs, args.selection_ipo_cache)
            if args.select == "grids"
            else min(runs, key=lambda r: float(r["best_val_cost"]))  # type: ignore[arg-type]
        )
    out = data_dir("agents")
    out.mkdir(exist_ok=True)
    agent = out / f"{args.name}.zip"
    shutil.copyfile(Path(str(chosen["agent_file"])), agent)
    save_numpy_actor(load_policy(agent), agent)  # the torch-free actor DRLController loads
    with single_threaded_blas():
        figures, eval_s = test_figures(agent, args.ipo_cache)
    meta = metadata(args, runs, chosen, figures, eval_s)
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
    summary = {"chosen": chosen, "validation": meta["validation"], "test": meta["test"]}
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
