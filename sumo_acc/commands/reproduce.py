"""``sumo-acc reproduce``: the paper's experiments (docs/experiments.md), then the report.

Each section is a batch file in ``experiments/``, run (or resumed) with ``sumo-acc batch``'s
runner into ``OUT/<batch name>/``; ``--quick`` runs each file's reduced ``[quick]`` version into
``OUT/quick/``. A part whose controller, plant or scenario kind is not available in this install
is skipped with a message saying which and why. Afterwards :mod:`sumo_acc.report` (which only
reads the stored results) writes the tables, figures and ``report.md``, in the same process.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import importlib
import json
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sumo_acc.commands._common import format_table
from sumo_acc.commands.batch import _non_negative_int, check_workers
from sumo_acc.errors import UserInputError
from sumo_acc.fileio import check_output_dir
from sumo_acc.paths import data_dir

if TYPE_CHECKING:
    from sumo_acc.batch import BatchReport, BatchSpec, WorkerPool


@dataclass(frozen=True)
class Experiment:
    """One section of the paper and the batch file that runs it."""

    section: str
    title: str
    file: str  # in experiments/
    more: tuple[str, ...] = ()  # further batch files of the same section, run with it
    needs: tuple[str, ...] = ()  # sections whose results this one reads, run with it

    @property
    def files(self) -> tuple[str, ...]:
        """Every batch file of the section, the main one first."""
        return (self.file, *self.more)


EXPERIMENTS = (
    Experiment("4.1", "COM single state: MPC horizon sweep, IPO, DRL", "sec4_1_single.toml"),
    Experiment("4.2", "COM grids normal and cut-in", "sec4_2_grids.toml"),
    Experiment("4.3", "COM control-delay sweep", "sec4_3_delay.toml"),
    Experiment("4.4", "HFM constant-speed lead at six speeds", "sec4_4_hfm_speeds.toml"),
    Experiment("4.5", "HFM drive cycles in SUMO", "sec4_5_hfm_cycles.toml"),
    Experiment("highway", "highway-env dense traffic vs SUMO", "highway_dense.toml"),
    Experiment(
        "platoon",
        "platoon string stability, COM (N = 5, 10) and SUMO",
        "platoon_string.toml",
        ("platoon_sumo.toml",),
    ),
    Experiment(
        "safety",
        "Beyond the paper: safety and robustness",
        "beyond_safety.toml",
        (
            "beyond_safety_sumo.toml",
            "beyond_delay.toml",
            "beyond_delay_robust.toml",
            "beyond_cycles.toml",
            "beyond_cycles_robust.toml",
        ),
    ),
    Experiment(
        "agents",
        "Beyond the paper: the agents compared",
        "beyond_agents_grids.toml",
        ("beyond_agents_delay.toml", "beyond_agents_hfm.toml", "beyond_agents_cycles.toml"),
        needs=("4.2", "4.3", "4.4", "4.5"),  # the default agent, MPC and the references
    ),
)
# Not a batch: sumo_acc.studies.horizon, run by full (not --quick) runs, resumed like a batch.
HORIZON_STUDY = "4.1v"
HORIZON_TITLE = "MPC horizon threshold under formulation variants (independent MPC)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument("--out", type=Path, default=Path("results"), help="results folder")
    p.add_argument(
        "--quick",
        action="store_true",
        help="reduced versions (smoke test), stored under OUT/quick/",
    )
    p.add_argument(
        "--workers",
        type=_non_negative_int,
        default=None,
        help="local worker processes (default: one per core)",
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask cluster instead of local processes",
    )
    p.add_argument(
        "--only",
        nargs="+",
        default=None,
        metavar="SECTION",
        help="run only these sections, e.g. --only 4.1 4.2",
    )
    p.add_argument("--no-report", action="store_true", help="skip the report (sumo_acc.report)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(run=run, validate=validate, fast_exit=True)  # see sumo_acc.cli._exit_now


def _check_sections(only: list[str] | None) -> None:
    known = {e.section for e in EXPERIMENTS} | {HORIZON_STUDY}
    for section in only or []:
        if section not in known:
            raise UserInputError(
                f"--only: unknown section {section!r}; choose from {', '.join(sorted(known))}"
            )


def validate(args: argparse.Namespace) -> None:
    """Check the options and the output folder (nothing run).

    The experiment files are the repository's own; a part of one that this install cannot run is
    skipped by the run with a message, as before.
    """
    check_workers(args)
    _check_sections(args.only)
    check_output_dir(args.out / "quick" if args.quick else args.out, "--out")


def run_experiments(
    out: Path,
    quick: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    only: list[str] | None = None,
    progress: bool = True,
    preload: tuple[str, ...] = (),
) -> list[dict[str, Any]]:
    """Run every available section; return one status row per section.

    The sections' batches run as one stream on one pool (:func:`sumo_acc.batch.run_batches`):
    its workers start first and boot (warming up what the batches compile) while the batch
    files are checked and planned, and the modules ``preload`` names are imported (in a
    thread); no worker waits for the last episode of a section.
    """
    from sumo_acc.batch import WorkerPool, default_workers
    from sumo_acc.batch.runner import release_fork_server

    _check_sections(only)
    folder = data_dir("experiments")
    chosen = _chosen(only)
    n = default_workers() if workers is None else workers
    with contextlib.ExitStack() as stack:
        pool = None
        if scheduler is None and n > 0:
            pool = stack.enter_context(WorkerPool(n, _file_kinds(folder, chosen)))
            pool.start()
        for module in preload:
            _import_in_background(module)
        rows, specs = _load_all(chosen, folder, quick)
        _run_all(rows, specs, out, workers, scheduler, pool, progress)
    if not quick and (not only or HORIZON_STUDY in only):
        rows.append(_run_horizon_study(out, max(n, 1)))
    release_fork_server()  # its exit runs beside the report (docs/runner.md)
    return rows


def _chosen(only: list[str] | None) -> list[Experiment]:
    """The sections to run, in :data:`EXPERIMENTS`' order: ``only`` and the sections they need."""
    wanted = set(only or ())
    wanted |= {n for e in EXPERIMENTS if e.section in wanted for n in e.needs}
    return [e for e in EXPERIMENTS if not only or e.section in wanted]


def _file_kinds(folder: Path, chosen: list[Experiment]) -> set[str]:
    """Controller, plant and scenario kinds the chosen batch files name (read, not checked)."""
    import tomllib

    kinds: set[str] = set()
    for exp in chosen:
        for file in exp.files:
            with contextlib.suppress(OSError, tomllib.TOMLDecodeError):
                doc = tomllib.loads((folder / file).read_text(encoding="utf-8"))
                for key in ("controllers", "plants", "scenarios"):
                    kinds |= {str(t.get("kind")) for t in doc.get(key, []) if isinstance(t, dict)}
    return kinds


def _status_row(section: str, title: str, file: str = "", **fields: Any) -> dict[str, Any]:
    """One section's row of the run table (``reproduce.json`` and the report's "Run")."""
    row: dict[str, Any] = {
        "section": section,
        "title": title,
        "file": file,
        "batch": "",
        "episodes": 0,
        "ran": 0,
        "failed": 0,
        "wall_s": 0.0,
        "state": "",
    }
    row.update(fields)
    return row


def _run_horizon_study(out: Path, workers: int) -> dict[str, Any]:
    """Run the horizon study unless its results for the same variants are stored."""
    from sumo_acc.studies import horizon

    t0 = time.perf_counter()
    path = out / horizon.RESULT
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        names = [v["name"] for v in stored["variants"]]
    except (OSError, ValueError, KeyError, TypeError):
        names = []
    ran = 0
    if names != [v.name for v in horizon.VARIANTS]:
        print(f"[{HORIZON_STUDY}] {HORIZON_TITLE}: {len(horizon.VARIANTS)} variants")
        horizon.run(out, workers=workers)
        ran = len(horizon.VARIANTS)
    wall = time.perf_counter() - t0
    print(
        f"[{HORIZON_STUDY}] done in {wall:.1f} s ({ran} run, {len(names) if not ran else 0} "
        "already stored, 0 failed)"
    )
    return _status_row(
        HORIZON_STUDY,
        HORIZON_TITLE,
        batch="horizon_variants",
        episodes=len(horizon.VARIANTS),
        ran=ran,
        wall_s=wall,
        state="complete",
    )


def _load_all(
    chosen: list[Experiment], folder: Path, quick: bool
) -> tuple[list[dict[str, Any]], list[tuple[dict[str, Any], BatchSpec]]]:
    """Each section's status row, and each runnable batch with the row of its section."""
    from sumo_acc.batch import load_batch

    rows, specs = [], []
    for exp in chosen:
        row = _status_row(exp.section, exp.title, exp.file)
        rows.append(row)
        loaded = [load_batch(folder / f) for f in exp.files]  # a bad file: one line, no run
        row["batch"] = loaded[0].name
        if exp.more:
            row["batches"] = [spec.name for spec in loaded]
        if quick:
            loaded = [spec.reduced() for spec in loaded]
        print(f"[{exp.section}] {exp.title}: {sum(len(s.episodes()) for s in loaded)} episodes")
        specs += [(row, spec) for spec in loaded]
    return rows, specs


def _run_all(
    rows: list[dict[str, Any]],
    specs: list[tuple[dict[str, Any], BatchSpec]],
    out: Path,
    workers: int | None,
    scheduler: str | None,
    pool: WorkerPool | None,
    progress: bool,
) -> None:
    """Run the sections' batches as one stream; fill in each row as its batches complete."""
    from sumo_acc.batch import run_batches

    by_batch = {spec.name: row for row, spec in specs}
    pending = {id(row): sum(1 for r, _ in specs if r is row) for row in rows}

    def done(report: BatchReport) -> None:
        row = by_batch[report.name]
        row["episodes"] += report.planned
        row["ran"] += report.ran
        row["failed"] += int((report.table["status"] == "failed").sum())
        row["wall_s"] += report.wall_s
        pending[id(row)] -= 1
        if pending[id(row)]:
            return
        row["state"] = "complete"
        print(
            f"[{row['section']}] done in {row['wall_s']:.1f} s "
            f"({row['ran']} run, {row['episodes'] - row['ran']} already stored, "
            f"{row['failed']} failed)"
        )

    if specs:
        run_batches(
            [spec for _, spec in specs],  # the file order: see docs/runner.md, "Order"
            out,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            on_batch=done,
            pool=pool,
        )


def _import_in_background(module: str) -> threading.Thread:
    """Import ``module`` in a thread (an import error is left to the import that needs it).

    ``reproduce`` imports the report's modules (matplotlib, about half a second of CPU) while
    the workers' fork server boots, not after the episodes (docs/runner.md, "The main
    process"); the report's own import then waits for this one to finish (the module's lock).
    """

    def load() -> None:
        with contextlib.suppress(Exception):
            importlib.import_module(module)

    thread = threading.Thread(target=load, name=f"import {module}", daemon=True)
    thread.start()
    return thread


def run(args: argparse.Namespace) -> int:
    """Run the suite, print per-experiment wall times, write the report."""
    validate(args)
    from sumo_acc.batch.store import write_json
    from sumo_acc.provenance import provenance

    out = args.out / "quick" if args.quick else args.out
    t0 = time.perf_counter()
    started = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    rows = run_experiments(
        out,
        quick=args.quick,
        workers=args.workers,
        scheduler=args.scheduler,
        only=args.only,
        progress=not args.no_progress,
        preload=() if args.no_report else ("sumo_acc.report",),
    )
    total = time.perf_counter() - t0
    path = out / "reproduce.json"
    try:
        history = json.loads(path.read_text(encoding="utf-8")).get("runs", [])
    except (OSError, ValueError):
        history = []
    this = {
        "started_utc": started,
        "quick": args.quick,
        "total_wall_s": total,
        "workers": args.workers,
        "scheduler": args.scheduler,
        "experiments": rows,
        **provenance(),
    }
    write_json(
        {**this, "runs": [*history, {k: v for k, v in this.items() if k != "experiments"}]}, path
    )
    print()
    print(
        format_table(
            [{**r, "wall [s]": r["wall_s"]} for r in rows],
            ["section", "title", "state", "episodes", "ran", "failed", "wall [s]"],
        )
    )
    print(f"total wall time: {total:.1f} s")
    if not args.no_report:
        # matplotlib only when a report is written (imported while the pool booted)
        from sumo_acc.report import build_report

        t1 = time.perf_counter()
        report = build_report(out, out / "report")
        print(f"report: {report} ({time.perf_counter() - t1:.1f} s)")
    return 0
