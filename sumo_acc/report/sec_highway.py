"""Beyond the paper: controllers in highway-env's dense traffic against SUMO's (docs/highway.md).

The batch is ``experiments/highway_dense.toml`` (section 8 of docs/highway.md). Rows are
selected by columns (``scenario_kind``, the method's kind and horizon), never by labels. Costs
compare within a simulator only: the traffic differs between the two (highway-env's IDM/MOBIL
vehicles and a lead that may change lanes; SUMO's scripted cut-in), so the table puts the
simulators side by side per controller and ranks the controllers within each.
"""

from __future__ import annotations

import json
from typing import Any

import pandas as pd

from sumo_acc.batch.store import EPISODES, TRAJECTORIES, load_episodes
from sumo_acc.report import figures
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import Method, with_methods

BATCH = "highway_dense"  # experiments/highway_dense.toml
KEY = "highway"  # reproduce --only key and report heading
TITLE = "Beyond the paper: highway-env's dense traffic against SUMO's"
SIMULATORS = {"highway": "highway-env (IDM/MOBIL, 3 lanes)", "sumo": "SUMO (cut-in route)"}


def load(ctx: Context) -> pd.DataFrame:
    """The batch's episodes that ran (empty when it was not run)."""
    folder = ctx.res.root / BATCH
    if not (folder / EPISODES).is_file():
        return with_methods(pd.DataFrame())
    df = with_methods(load_episodes(folder))
    return df[df["status"] != "failed"] if len(df) else df


def _mean(g: pd.DataFrame, col: str) -> float | None:
    return float(g[col].mean()) if col in g and g[col].notna().any() else None


def _changes(g: pd.DataFrame) -> pd.Series:
    """Leader changes per episode: the stored ``leader_changes`` lists (JSON; absent = none)."""
    if "leader_changes" not in g:
        return pd.Series(0.0, index=g.index)
    return g["leader_changes"].map(lambda v: len(json.loads(v)) if isinstance(v, str) else 0)


def _row(kind: str, method: Method, g: pd.DataFrame) -> dict[str, Any]:
    done = g[g["completed"] == True]  # noqa: E712  (a column of booleans)
    return {
        "simulator": SIMULATORS.get(kind, kind),
        "controller": method.label,
        "episodes": len(g),
        "completed": len(done),
        "cost mean (completed)": _mean(done, "cost"),
        "cost min": float(done["cost"].min()) if len(done) else None,
        "cost max": float(done["cost"].max()) if len(done) else None,
        "ego collisions": int(g["collisions"].sum()),
        "background collisions": int(g["background_collisions"].fillna(0).sum())
        if "background_collisions" in g
        else 0,
        "leader changes / ep": float(_changes(g).mean()),
        "gap min [m]": float(g["gap_min"].min()) if "gap_min" in g else None,
        "TTC min [s]": float(g["ttc_min"].min()) if "ttc_min" in g else None,
        "time below ISO headway [s/ep]": _mean(g, "thw_below_iso_s"),
        "jerk peak [m/s^3]": _mean(g, "jerk_peak"),
    }


def table(df: pd.DataFrame) -> list[dict[str, Any]]:
    """One row per simulator and controller, with the controller's rank by mean cost there."""
    rows = []
    for kind in SIMULATORS:
        part = df[df["scenario_kind"] == kind]
        block = [_row(kind, m, g) for m, g in part.groupby("method", sort=False)]
        order = sorted(
            (r for r in block if r["cost mean (completed)"] is not None),
            key=lambda r: r["cost mean (completed)"],
        )
        for r in block:
            r["rank"] = order.index(r) + 1 if r in order else None
        rows += block
    return rows


def _figure(ctx: Context, df: pd.DataFrame) -> list[tuple[str, str]]:
    """Time series of the first highway-env seed, one line per controller."""
    part = df[(df["scenario_kind"] == "highway") & (df["seed"] == df["seed"].min())]
    trajs: dict[Method, pd.DataFrame] = {}
    for r in part.itertuples():
        path = ctx.res.root / BATCH / TRAJECTORIES / f"{r.episode_id}.parquet"
        if r.method not in trajs and path.is_file():
            trajs[r.method] = pd.read_parquet(path)
    if not trajs:
        return []
    seed = int(part["seed"].iloc[0])
    title = ctx.title(f"highway-env dense traffic, seed {seed}: the leader may change lanes")
    fig = figures.timeseries(trajs, title, ctx.out, "highway_dense_timeseries", speeds=True)
    return [("highway-env dense traffic", fig)]


def section(ctx: Context) -> str:
    """Markdown of the section: what ran, the side-by-side table and one figure."""
    df = load(ctx)
    if df.empty:
        return "_not run_ (`sumo-acc reproduce --only highway`)\n\n"
    rows = table(df)
    ctx.write_table(rows, "highway_dense")
    seeds = sorted(int(s) for s in df["seed"].unique())
    intro = (
        f"{len(df)} episodes, seeds {seeds} (each seed is other highway-env traffic; SUMO's "
        "cut-in is scripted, so its seeds repeat it). Costs rank the controllers within one "
        "simulator; across simulators the traffic differs, so only the ranking and the safety "
        "columns compare (docs/highway.md section 8).\n\n"
    )
    if ctx.quick:
        intro = f"Smoke test (reduced run): numbers shown, not conclusions. {intro}"
    return intro + md_table(rows, nd=3) + links(_figure(ctx, df))
