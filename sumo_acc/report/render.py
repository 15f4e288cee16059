"""``report.md``: the sections, the run, timings, claims and configuration in one page."""

from __future__ import annotations

import dataclasses
import math
import multiprocessing
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

from sumo_acc.report import (
    claims,
    sec41,
    sec42,
    sec43,
    sec44,
    sec45,
    sec_agents,
    sec_highway,
    sec_platoon,
    sec_safety,
)
from sumo_acc.report.context import QUICK_NOTE, Context, Facts, FigureJob
from sumo_acc.report.markdown import md_table
from sumo_acc.report.results import Results

SECTIONS: tuple[tuple[str, str, Callable[[Context], str]], ...] = (
    ("4.1", "COM, single initial state x0 = [5, 5, 0]", sec41.section),
    ("4.2", "COM, 75 initial states, normal and cut-in grids", sec42.section),
    ("4.3", "COM with control delay", sec43.section),
    ("4.4", "HFM, constant-speed lead", sec44.section),
    ("4.5", "HFM, lead on a drive cycle (SUMO)", sec45.section),
    (sec_highway.KEY, sec_highway.TITLE, sec_highway.section),
    (sec_safety.KEY, sec_safety.TITLE, sec_safety.section),
    (sec_platoon.KEY, sec_platoon.TITLE, sec_platoon.section),
    (sec_agents.KEY, sec_agents.TITLE, sec_agents.section),
)
RUN_COLUMNS = [
    "section",
    "batch",
    "state",
    "episodes",
    "run now",
    "failed",
    "wall now [s]",
    "wall, all runs [s]",
]


def run_note(res: Results, sec: str) -> str:
    """How many episodes a section stored, failed and collided."""
    df = res.tables.get(sec)
    if df is None:
        return ""
    failed = int((df["status"] == "failed").sum())
    coll = int(df["collisions"].sum())
    note = f"{len(df)} episodes stored ({failed} failed, {coll} with a collision"
    # SUMO: collisions between SUMO-driven cars are not the ego's (docs/traffic.md)
    if "background_collisions" in df:
        note += f", {int(df['background_collisions'].fillna(0).sum())} background collisions"
    if "completed" in df:
        early = int(((df["completed"] != True) & (df["status"] != "failed")).sum())  # noqa: E712
        if early:
            note += (
                f"; {early} stopped early: their cost sums fewer steps and is not comparable "
                "with a complete episode's"
            )
    note += ").\n\n"
    if failed:
        errs = df.loc[df["status"] == "failed", "error"].value_counts().head(3)
        note += "Failures: " + "; ".join(f"{n} x `{e}`" for e, n in errs.items()) + "\n\n"
    return note


def header(res: Results) -> list[str]:
    """Title, what the results are, and the last run's table."""
    kind = (
        f" (**{QUICK_NOTE}**: reduced runs; numbers are shown, not compared with the paper)"
        if res.quick
        else ""
    )
    lines = [
        "# sumo-acc: the paper's experiments with our numbers",
        "",
        f"Results folder: `{res.root}`{kind}",
        "",
        "Paper: Lin, McPhee & Azad, arXiv:1910.12047 (docs/experiments.md). Reference values "
        "from `sumo_acc/paper.py`; every other number below is read from the stored results.",
        "",
    ]
    meta = res.meta
    if not meta:
        return lines
    by_batch = {m["batch"]: m for m in res.manifests.values()}
    runs = [
        {
            "section": e["section"],
            "batch": e["batch"],
            "state": e["state"],
            "episodes": e["episodes"],
            "run now": e["ran"],
            "failed": e["failed"],
            "wall now [s]": e["wall_s"],
            "wall, all runs [s]": by_batch.get(e["batch"], {}).get("wall_s_all_runs"),
        }
        for e in meta.get("experiments", [])
    ]
    return lines + [
        "## Run",
        "",
        "The last `sumo-acc reproduce` run; `wall, all runs` adds the earlier runs of the same "
        "batch (an interrupted or extended batch is resumed, not redone).",
        "",
        md_table(runs, RUN_COLUMNS, 1),
        f"Total wall time of the last run: {meta.get('total_wall_s', math.nan):.1f} s; "
        f"git revision `{meta.get('git_revision')}`; started {meta.get('started_utc')}.",
        "",
        "Versions: " + ", ".join(f"{k} {v}" for k, v in meta.get("versions", {}).items()),
        "",
    ]


def timings(res: Results) -> list[dict[str, Any]]:
    """Episode wall time and per-step compute by section, method and plant."""
    rows = []
    for sec, df in res.tables.items():
        ok = df[df["status"] != "failed"]
        for (method, plant), g in ok.groupby(["method", "plant"], sort=False):
            rows.append(
                {
                    "section": sec,
                    "controller": method.label,
                    "plant": plant,
                    "episodes": len(g),
                    "mean episode [s]": g["episode_wall_s"].mean(),
                    "median step [ms]": 1e3 * g["solve_s_median"].median(),
                    "p99 step [ms]": 1e3 * g["solve_s_p99"].median(),
                }
            )
    return rows


def configuration(res: Results) -> list[str]:
    """Each batch's file as it ran."""
    lines = ["## Configuration", ""]
    for sec, man in res.manifests.items():
        lines += [
            f"### {sec}: `{man['batch']}` ({man.get('recorded', '?')} of "
            f"{man.get('planned', '?')} episodes stored, {man.get('wall_s', math.nan):.1f}"
            f" s, {man.get('workers')} workers)",
            "",
            "```toml",
            man.get("source_text", "").strip(),
            "```",
            "",
        ]
    return lines


# The sections whose figures are drawn by jobs of their own (docs/experiments.md "Building the
# report"): each gives its figures by name, with what draws them.
FIGURE_JOBS: dict[str, Callable[[Context], dict[str, FigureJob]]] = {
    "4.1": sec41.figure_jobs,
    "4.4": sec44.figure_jobs,
    "4.5": sec45.figure_jobs,
}
# A figure's own cost (axes, ticks, text, the PNG) against drawing one stored log row: jobs are
# ordered by rows, this many for each figure they draw, so the long jobs start first.
FIGURE_ROWS = 20_000


class ReportError(RuntimeError):
    """A job of the report failed (a figure or a section): named, with its cause."""


class Job(NamedTuple):
    """One piece of the report: a section's markdown and facts, or one figure."""

    name: str  # e.g. "section 4.3", "figure sec4_5_ftp75"
    rows: int  # stored log rows it reads or draws, plus FIGURE_ROWS per figure
    run: Callable[[], tuple[str, Facts] | str]


def _section(ctx: Context, i: int) -> tuple[str, Facts]:
    """Section ``i`` of :data:`SECTIONS` as markdown, and the facts it found."""
    sec, title, fn = SECTIONS[i]
    ctx.facts = Facts()
    text = fn(ctx)
    return f"## {sec} {title}\n\n{run_note(ctx.res, sec)}{text}", ctx.facts


def jobs(ctx: Context) -> list[Job]:
    """Every section and split-off figure as a job, the most stored log rows first.

    Sets ``ctx.elsewhere`` to the split-off figures, which the sections then only link. A
    section's rows are its batch's logged steps (what it may read; 0 for the sections that
    load their own batches).
    """
    figs = {name: job for key in FIGURE_JOBS for name, job in FIGURE_JOBS[key](ctx).items()}
    ctx.elsewhere = frozenset(figs)
    out = [Job(f"figure {n}", FIGURE_ROWS + j.rows, j.draw) for n, j in figs.items()]
    for i, (sec, _, _) in enumerate(SECTIONS):
        df = ctx.res.tables.get(sec)
        rows = int(df["steps"].sum()) if df is not None and "steps" in df else 0
        out.append(Job(f"section {sec}", rows, partial(_section, ctx, i)))
    return sorted(out, key=lambda job: -job.rows)  # stable: ties keep the sections' order


_forked: list[Job] | None = None  # the report's jobs, inherited by the forked processes


def _forked_job(i: int) -> tuple[str, Facts] | str:
    assert _forked is not None
    return _forked[i].run()


def _run(todo: list[Job], overlap: Callable[[], None]) -> list[tuple[str, Facts] | str]:
    """Each job's result, in ``todo``'s order; ``overlap`` runs here while they run.

    On a machine with more than one core the jobs run in forked processes (the batch
    workers are gone by then), handed out in order as processes come free; a job that raises,
    or a process that dies, is a :class:`ReportError` naming the job.
    """
    global _forked
    workers = min(len(todo), os.cpu_count() or 1)
    if workers < 2 or "fork" not in multiprocessing.get_all_start_methods():
        overlap()
        return [_checked(job, job.run) for job in todo]
    _forked = todo  # set before the pool forks: the processes inherit it, nothing pickled
    fork = multiprocessing.get_context("fork")
    try:
        with ProcessPoolExecutor(workers, mp_context=fork) as pool:
            futures = [pool.submit(_forked_job, i) for i in range(len(todo))]
            overlap()
            try:
                return [_checked(job, f.result) for job, f in zip(todo, futures, strict=True)]
            except ReportError:
                pool.shutdown(cancel_futures=True)
                raise
    finally:
        _forked = None


def _checked(job: Job, result: Callable[[], tuple[str, Facts] | str]) -> tuple[str, Facts] | str:
    try:
        return result()
    except BrokenProcessPool as exc:
        raise ReportError(f"report job {job.name}: a report process died ({exc})") from exc
    except Exception as exc:
        raise ReportError(f"report job {job.name} failed: {type(exc).__name__}: {exc}") from exc


def _sections(ctx: Context, overlap: Callable[[], None] = lambda: None) -> list[str]:
    """Every section's markdown in the sections' order, the facts merged into ``ctx.facts``.

    Most of a report's time is its sections' figures and stored logs, and the sections and
    split-off figures are independent: :func:`jobs`, run by :func:`_run`; each section returns
    its markdown and facts, merged here in the sections' order.
    """
    todo = jobs(ctx)
    done = dict(zip((job.name for job in todo), _run(todo, overlap), strict=True))
    parts = [done[f"section {sec}"] for sec, _, _ in SECTIONS]
    sections = [part for part in parts if isinstance(part, tuple)]
    ctx.facts = _merge_facts(facts for _, facts in sections)
    return [text for text, _ in sections]


def _merge_facts(parts: Iterable[Facts]) -> Facts:
    """One :class:`Facts` from the sections' own: tables are united, a single value is kept."""
    merged = Facts()
    for facts in parts:
        for f in dataclasses.fields(Facts):
            value = getattr(facts, f.name)
            if isinstance(value, dict):
                getattr(merged, f.name).update(value)
            elif value is not None:
                setattr(merged, f.name, value)
    return merged


def build_report(results: Path, out: Path) -> Path:
    """Write ``report.md``, figures and tables for the results under ``results``."""
    out.mkdir(parents=True, exist_ok=True)
    ctx = Context(Results(results), out)
    parts: dict[str, Any] = {}

    def overlap() -> None:  # the parts that need no section, while the sections' jobs run
        parts["header"] = header(ctx.res)
        parts["timings"] = md_table(timings(ctx.res), nd=3)
        parts["configuration"] = configuration(ctx.res)

    lines = _sections(ctx, overlap)
    verdicts = claims.claims(ctx.facts, ctx.quick)
    ctx.write_table([v._asdict() for v in verdicts], "claims")
    lines = parts["header"] + lines
    lines += [
        "## Timings per controller",
        "",
        "Wall time per episode and compute per control step, as stored in each row "
        "(this machine, shared with other jobs while it ran).",
        "",
        parts["timings"],
        "",
        "## Claims of the paper (section 4.6), re-tested",
        "",
        md_table([v._asdict() for v in verdicts]),
        "",
    ]
    lines += parts["configuration"]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
