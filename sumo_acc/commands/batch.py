"""``sumo-acc batch FILE.toml``: run (or resume) a batch of episodes headless.

Results go to ``OUT/<batch name>/episodes.parquet`` (one row per episode) with per-step logs in
``OUT/<batch name>/trajectories/``. Rerunning the same command after an interruption skips the
episodes already stored.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from sumo_acc.commands._common import MAX_WORKERS, bounded_int, format_table
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_dir

_non_negative_int = bounded_int(0, MAX_WORKERS)  # worker processes; 0 = in this process


def check_workers(args: argparse.Namespace) -> None:
    """``--workers`` sizes the local pool: with ``--scheduler`` it would be ignored, so refuse."""
    if args.scheduler is not None and args.workers is not None:
        raise UserInputError(
            "--workers sizes local processes; with --scheduler the cluster decides: give one"
        )


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument("file", type=Path, help="batch definition (.toml)")
    p.add_argument(
        "--workers",
        type=_non_negative_int,
        default=None,
        help="local worker processes (default: one per core; 0 = in this process)",
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask cluster, e.g. tcp://host:8786 (needs sumo-acc[dask])",
    )
    p.add_argument("--out", type=Path, default=Path("results"), help="results folder")
    p.add_argument(
        "--retry-failed", action="store_true", help="run again the episodes stored as failed"
    )
    p.add_argument("--quick", action="store_true", help="the file's reduced [quick] version")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run, validate=validate)


def validate(args: argparse.Namespace) -> Any:
    """Check the batch file (every scenario, controller, plant), the options and ``--out``."""
    from sumo_acc.batch.spec import load_batch

    check_workers(args)
    check_output_dir(args.out, "--out")
    spec = load_batch(args.file)
    if args.quick:
        if not spec.quick:
            raise UserInputError(
                f"{args.file}: --quick needs a [quick] table (e.g. max_states = 2, "
                "episode_s = 10.0); this file has none"
            )
        spec = spec.reduced()
    return spec


def run(args: argparse.Namespace) -> int:
    """Validate the file, run the batch, print a per-controller summary."""
    spec = validate(args)
    from sumo_acc.batch.runner import run_batch

    report = run_batch(
        spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.no_progress,
        retry_failed=args.retry_failed,
    )
    table = report.table
    print(
        f"{report.name}: {report.planned} episodes ({report.skipped} already done, "
        f"{report.ran} run now, {report.failed} failed now) in {report.wall_s:.1f} s"
    )
    print(f"results: {report.out_dir}/episodes.parquet")
    if len(table):
        rows = summary_rows(table)
        print(format_table(rows, list(rows[0])))
    return 0


def summary_rows(table: Any) -> list[dict[str, Any]]:
    """Per scenario, controller and plant: counts, collisions apart, mean cost of complete runs."""
    rows = []
    for (scen, ctrl, plant), g in table.groupby(["scenario", "controller", "plant"], sort=False):
        ok = g[g["status"] != "failed"]
        # an episode that stopped early sums fewer steps: its cost is not averaged in
        done = ok[ok["completed"] == True] if "completed" in ok else ok  # noqa: E712
        background = g["background_collisions"] if "background_collisions" in g else None
        rows.append(
            {
                "scenario": scen,
                "controller": ctrl,
                "plant": plant,
                "episodes": len(g),
                "failed": int((g["status"] == "failed").sum()),
                "collisions": int(g["collisions"].sum()),
                "background collisions": int(background.fillna(0).sum())
                if background is not None
                else 0,
                "incomplete": len(ok) - len(done),
                "mean cost (complete)": float(done["cost"].mean())
                if len(done) and "cost" in done
                else None,
            }
        )
    return rows
