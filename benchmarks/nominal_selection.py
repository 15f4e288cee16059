r"""Which validation predicts the grids? Every saved actor of the runs, scored (docs/rl.md).

For each snapshot (``OUT/snapshots/*.zip`` of runs trained with ``--snapshots``, e.g. by
``benchmarks/nominal_seeds.py``) it computes, in this run:

* ``val20``: the training's validation (20 fixed states of the training range), the baseline;
* ``sel``: the selection figures of ``sumo_acc.rl.evaluation.selection_figures`` (100 states
  drawn from each test grid's box, against IPO on the same states; ``score`` is their mean);
* the test figures: normal and cut-in grid of section 4.2 against IPO (the COM episodes of
  ``com_episode_costs``), and their mean.

It prints Spearman's rank correlation of each validation against each test figure, over all
snapshots and over the competitive ones (val20 within 25 % of IPO), then, per recipe (the run
name before ``-s``), the grid figures of the snapshot each validation picks in each run (mean,
min and max over the seeds) beside the best snapshot on the grids (what a perfect selector
would get), and the best overall pick of each selector.

    nice python benchmarks/nominal_selection.py runs/nominal/* --ipo-cache \\
        agents/ddpg_com_ipo_reference.json --selection-ipo-cache agents/selection_ipo_reference.json
"""

from __future__ import annotations

import argparse
import csv
import json
from collections import defaultdict
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from sumo_acc.controllers.drl import load_actor
from sumo_acc.params import GRIDS
from sumo_acc.rl.evaluation import (
    com_episode_costs,
    selection_figures,
    selection_states,
    validation_states,
)
from sumo_acc.rl.reference import increase_pct, ipo_costs
from sumo_acc.rl.train import SNAPSHOTS
from sumo_acc.threads import single_threaded_blas

VALIDATORS = ("val20", "sel_score")
TESTS = ("normal", "cutin", "grids")


def score_snapshots(runs: list[Path], ipo_cache: Path, sel_cache: Path) -> list[dict]:
    """One row per snapshot: run, step, kind, the validations and the test figures."""
    val = validation_states()
    sel = selection_states()
    sel_ipo = {k: float(ipo_costs(x, sel_cache).mean()) for k, x in sel.items()}
    grids = {k: g.states() for k, g in GRIDS.items()}
    grid_ipo = {k: ipo_costs(x, ipo_cache) for k, x in grids.items()}
    rows = []
    for run in runs:
        for snap in sorted((run / SNAPSHOTS).glob("*.zip")):
            actor = load_actor(snap)
            step, kind = snap.stem.split("_")
            row = {"run": run.name, "step": int(step), "kind": kind, "path": str(snap)}
            row["val20"] = float(com_episode_costs(actor, val).mean())
            figs = selection_figures(actor, sel, sel_ipo)
            row.update({f"sel_{k}": v for k, v in figs.items()})
            for k, x in grids.items():
                row[k] = increase_pct(com_episode_costs(actor, x), grid_ipo[k])
            row["grids"] = (row["normal"] + row["cutin"]) / 2
            rows.append(row)
    return rows


def correlations(rows: list[dict], ipo_val: float) -> None:
    """Spearman's rho of each validator against each test figure."""
    for label, sub in (
        ("all snapshots", rows),
        ("val20 within 25 % of IPO", [r for r in rows if r["val20"] < 1.25 * ipo_val]),
    ):
        print(f"\nrank correlation (Spearman), {label}, n = {len(sub)}")
        for v in VALIDATORS:
            rhos = [spearmanr([r[v] for r in sub], [r[t] for r in sub])[0] for t in TESTS]
            text = "  ".join(f"{t} {rho:+.3f}" for t, rho in zip(TESTS, rhos, strict=True))
            print(f"  {v:10s} {text}")
        by_run = defaultdict(list)
        for r in sub:
            by_run[r["run"]].append(r)
        for v in VALIDATORS:
            rhos = [
                spearmanr([r[v] for r in rs], [r["grids"] for r in rs])[0]
                for rs in by_run.values()
                if len(rs) > 3
            ]
            print(f"  {v:10s} within a run, vs grids: mean rho {np.nanmean(rhos):+.3f}")


def picks(rows: list[dict]) -> None:
    """Per recipe: the grid figures of each selector's pick in each run, over the seeds."""
    by_run = defaultdict(list)
    for r in rows:
        by_run[r["run"]].append(r)
    recipes = defaultdict(list)
    for run, rs in by_run.items():
        recipes[run.rsplit("-s", 1)[0]].append(rs)
    print("\npicks per run, grid figures vs IPO [%]: mean (min..max) over the seeds")
    for recipe, runs in sorted(recipes.items()):
        print(f"  {recipe} ({len(runs)} seeds)")
        for sel in (*VALIDATORS, "grids"):
            chosen = [min(rs, key=lambda r: r[sel]) for rs in runs]
            text = "  ".join(
                f"{t} {np.mean([c[t] for c in chosen]):+6.2f} "
                f"({min(c[t] for c in chosen):+.2f}..{max(c[t] for c in chosen):+.2f})"
                for t in ("normal", "cutin")
            )
            name = "oracle(grids)" if sel == "grids" else sel
            print(f"    {name:14s} {text}")
    print("\nbest pick over all runs")
    for sel in (*VALIDATORS, "grids"):
        c = min(rows, key=lambda r: r[sel])
        print(
            f"  by {sel:10s}: {c['run']} {c['step']} {c['kind']}: val20 {c['val20']:.4f} "
            f"sel {c['sel_score']:+.2f} normal {c['normal']:+.2f} cutin {c['cutin']:+.2f}"
        )


def main(argv: list[str] | None = None) -> None:
    """Score, correlate, pick; write every row to ``--csv``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="*")
    ap.add_argument("--ipo-cache", type=Path, default=Path("agents/ddpg_com_ipo_reference.json"))
    ap.add_argument(
        "--selection-ipo-cache", type=Path, default=Path("agents/selection_ipo_reference.json")
    )
    ap.add_argument("--csv", type=Path, default=None, help="write every snapshot's row here")
    ap.add_argument(
        "--rows", type=Path, nargs="*", default=[], help="rows scored before (--csv files), added"
    )
    args = ap.parse_args(argv)
    runs = [r for r in args.runs if (r / SNAPSHOTS).is_dir()]
    with single_threaded_blas():
        rows = score_snapshots(runs, args.ipo_cache, args.selection_ipo_cache)
        ipo_val = float(ipo_costs(validation_states(), args.ipo_cache).mean())
    for path in args.rows:
        with path.open() as fh:
            rows += [
                {k: (v if k in ("run", "kind", "path") else float(v)) for k, v in r.items()}
                for r in csv.DictReader(fh)
            ]
    if args.csv:
        with args.csv.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    print(f"{len(rows)} snapshots; IPO on val20 {ipo_val:.4f}")
    correlations(rows, ipo_val)
    picks(rows)
    print(json.dumps({"snapshots": len(rows), "runs": sorted({str(r["run"]) for r in rows})}))


if __name__ == "__main__":
    main()
