"""Section 4.5 (docs/experiments.md): the Prius HFM behind a drive-cycle lead in SUMO."""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path
from typing import Any

import pandas as pd

from sumo_acc import paper
from sumo_acc.report import figures
from sumo_acc.report.context import Context, FigureJob
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import DRL, MPC5, Method, pct, pick


def cycle_name(route: str) -> str:
    """The drive cycle of a route file, e.g. ``routes/ftp75.rou.xml`` -> ``ftp75``."""
    stem = Path(route).name.split(".")[0].lower()
    return stem.replace("-", "").replace("_", "")


def triple(values: Any) -> str:
    """Three values (min, mean, max) as one cell, to one decimal."""
    return " / ".join(f"{v:.1f}" for v in values)


def _row(ctx: Context, cycle: str, r: Any, ref: float) -> dict[str, Any]:
    p = paper.DRIVE_CYCLES.get(cycle, {}).get(r.method.paper_key, {})
    row: dict[str, Any] = {"cycle": cycle, "method": r.method.label, "cost": r.cost}
    row["e min/mean/max [m]"] = triple((r.e_min, r.e_mean, r.e_max))
    if not ctx.quick:
        row["paper e"] = triple(p["e"]) if p else "-"
    row["jerk min/mean/max [m/s^3]"] = triple((r.jerk_min, r.jerk_mean, r.jerk_max))
    if not ctx.quick:
        row["paper jerk"] = triple(p["jerk"]) if p else "-"
    row["vs DRL [%]"] = pct(r.cost, ref) if r.method != DRL else None
    if not ctx.quick:
        row["paper MPC vs DRL [%]"] = p.get("vs_drl_pct") if p else None
    row["collisions"] = r.collisions
    row["steps"] = r.steps
    return row


def _not_run(cycle: str, method: Method, p: dict[str, Any]) -> dict[str, Any]:
    return {
        "cycle": cycle,
        "method": method.label,
        "e min/mean/max [m]": "not run",
        "paper e": triple(p["e"]),
        "jerk min/mean/max [m/s^3]": "not run",
        "paper jerk": triple(p["jerk"]),
        "paper MPC vs DRL [%]": p.get("vs_drl_pct"),
    }


def drl_cost(g: pd.DataFrame, drl: Method = DRL) -> float:
    """The agent ``drl``'s cost on one cycle (NaN where it did not run)."""
    rows = pick(g, drl)
    return float(rows["cost"].iloc[0]) if len(rows) else math.nan


def mpc_vs_drl(g: pd.DataFrame, drl: Method = DRL) -> float | None:
    """MPC h = 5 s's cost on one cycle against the agent ``drl``'s [%] (None without both)."""
    ref, mpc = drl_cost(g, drl), pick(g, MPC5)
    return pct(float(mpc["cost"].iloc[0]), ref) if len(mpc) and math.isfinite(ref) else None


def table(ctx: Context, df: pd.DataFrame) -> list[dict[str, Any]]:
    """Gap-error and jerk statistics per cycle and method, MPC's cost against DRL's."""
    rows = []
    for cycle, g in df.groupby("cycle", sort=False):
        ref = drl_cost(g)
        rows += [_row(ctx, str(cycle), r, ref) for r in g.itertuples()]
        vs = mpc_vs_drl(g)
        if vs is not None:
            ctx.facts.cycle_mpc_vs_drl[str(cycle)] = vs
    if not ctx.quick:
        have = {(r["cycle"], r["method"]) for r in rows}
        for cycle, methods in paper.DRIVE_CYCLES.items():
            for key, p in methods.items():
                if (cycle, Method.from_paper(key).label) not in have:
                    rows.append(_not_run(cycle, Method.from_paper(key), p))
    return rows


def cycles(ctx: Context) -> pd.DataFrame:
    """The section's episodes that ran, with their drive cycle (column ``cycle``)."""
    df = ctx.res.ok("4.5")
    return df.assign(cycle=df["route"].map(cycle_name)) if len(df) else df


def _cycle_figure(ctx: Context, cycle: str, g: pd.DataFrame, name: str) -> str:
    trajs = ctx.res.trajectories("4.5", g)
    title = ctx.title(f"Section 4.5: HFM behind a {cycle} lead in SUMO")
    return figures.timeseries(trajs, title, ctx.out, name, speeds=True)


def figure_jobs(ctx: Context) -> dict[str, FigureJob]:
    """One time-series figure per cycle with a stored log, by name (docs/experiments.md)."""
    df = cycles(ctx)
    jobs = {}
    for cycle, g in df.groupby("cycle", sort=False) if len(df) else ():
        drawn = ctx.res.logged("4.5", g)
        if len(drawn):
            name = f"sec4_5_{cycle}"
            draw = partial(_cycle_figure, ctx, str(cycle), drawn, name)
            jobs[name] = FigureJob(f"{cycle} time series", int(drawn["steps"].sum()), draw)
    return jobs


def section(ctx: Context) -> str:
    """Markdown of section 4.5, its table and one time-series figure per cycle."""
    df = cycles(ctx)
    if df.empty:
        return "_not run_\n"
    rows = table(ctx, df)
    ctx.write_table(rows, "sec4_5")
    figs = [ctx.figure(name, job) for name, job in figure_jobs(ctx).items()]
    return md_table(rows, nd=1) + links(figs)
