"""Training-curve figure of one or more ``sumo-acc train`` runs (the paper's training curve).

Reads each run's SB3 ``train.monitor.csv`` (undiscounted episode reward of the training
episodes, clipped stage rewards as in docs/formulation.md section 2) and ``eval.csv`` (mean
episode cost of the deterministic policy on the fixed validation set), and draws both against
environment steps.
With ``--ipo-cache`` the IPO optimum on the validation set and the 5.8 % band are drawn too.

    python analysis/training_curve.py RUN [RUN ...] --out agents/ddpg_com_training.png
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_monitor(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Cumulative steps at each episode end and the episode reward."""
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    if rows and rows[0].startswith("r,"):
        rows = rows[1:]
    data = np.array([[float(x) for x in r.split(",")[:2]] for r in rows]).reshape(-1, 2)
    return np.cumsum(data[:, 1]), data[:, 0]


def read_eval(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steps and validation cost of each evaluation: live actor, averaged actor (NaN if off)."""
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    steps = np.array([float(r["steps"]) for r in rows])
    live = np.array([float(r["val_cost"]) for r in rows])
    avg = np.array([float(r.get("val_cost_avg") or "nan") for r in rows])
    return steps, live, avg


def ipo_validation_cost(run: Path, cache: Path) -> float:
    """Mean IPO cost on the run's validation states (computed and cached if missing)."""
    from sumo_acc.rl.evaluation import validation_states
    from sumo_acc.rl.reference import ipo_costs

    states = validation_states(json.loads((run / "config.json").read_text())["n_val"])
    return float(ipo_costs(states, cache).mean())


def main(argv: list[str] | None = None) -> None:
    """Draw the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="+")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--ipo-cache", type=Path, default=None)
    ap.add_argument("--window", type=int, default=50, help="moving average [episodes]")
    args = ap.parse_args(argv)
    fig, (ax_r, ax_c) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    ipo = None
    for run in args.runs:
        label = run.name
        monitor = run / "train.monitor.csv"  # absent for benchmarks/bn_recipe.py's runs
        steps, reward = read_monitor(monitor) if monitor.is_file() else (np.zeros(0),) * 2
        (line,) = ax_r.plot(steps, reward, lw=0.4, alpha=0.3)
        if len(reward) >= args.window:
            kernel = np.ones(args.window) / args.window
            ax_r.plot(
                steps[args.window - 1 :],
                np.convolve(reward, kernel, "valid"),
                color=line.get_color(),
                lw=1.5,
                label=label,
            )
        es, cost, avg = read_eval(run / "eval.csv")
        ax_c.plot(es, cost, "o-", ms=3, color=line.get_color(), label=label)
        if np.isfinite(avg).any():
            ax_c.plot(es, avg, "--", lw=1, color=line.get_color(), label=f"{label} (averaged)")
        if args.ipo_cache is not None and ipo is None:
            ipo = ipo_validation_cost(run, args.ipo_cache)
    if ipo is not None:
        ax_c.axhline(ipo, color="k", lw=1, label=f"IPO optimum ({ipo:.3g})")
        ax_c.axhline(ipo * 1.058, color="k", ls="--", lw=1, label="IPO + 5.8 %")
    ax_r.set_ylabel("training episode reward\n(undiscounted, clipped)")
    ax_r.legend(fontsize=8)
    ax_c.set_yscale("log")
    ax_c.set_ylabel("validation cost\n(mean episode cost)")
    ax_c.set_xlabel("environment steps")
    ax_c.legend(fontsize=8)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
