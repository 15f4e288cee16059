"""Section 4.4 (docs/experiments.md): the Prius HFM behind a constant-speed lead."""

from __future__ import annotations

from functools import partial
from typing import Any

import pandas as pd

from sumo_acc.report import figures
from sumo_acc.report.context import Context, FigureJob
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import DRL, MPC5, Method, pct

PAPER_SAYS = (
    "for v0 <= 15 m/s DRL and MPC are similar; at 25 m/s the power limit binds, MPC's "
    "input jumps at about 10 s and its cost is much larger than DRL's"
)


def largest_step(ctx: Context, df: pd.DataFrame) -> dict[tuple[float, Any], str]:
    """The largest step change of each episode's command [m/s^2], and when it came."""
    out = {}
    for r in df.itertuples():
        t = ctx.res.trajectory("4.4", r.episode_id)
        if t is not None and len(t) > 1:
            du = t["u"].diff().abs()
            k = int(du.idxmax())
            out[(r.v0, r.method)] = f"{du.iloc[k]:.2f} at {t['t'].iloc[k]:.1f} s"
    return out


def mpc_vs_drl(cost: dict[Method, float], drl: Method = DRL) -> float | None:
    """MPC h = 5 s's cost against the agent ``drl``'s at one speed [%] (None without both)."""
    return pct(cost[MPC5], cost[drl]) if MPC5 in cost and drl in cost else None


def table(ctx: Context, df: pd.DataFrame) -> list[dict[str, Any]]:
    """Cost per speed and method, MPC against DRL, and each command's largest step."""
    jumps = largest_step(ctx, df)
    methods = list(dict.fromkeys(df["method"]))
    rows = []
    for v0, g in df.groupby("v0", sort=True):
        cost = {m: float(gm["cost"].mean()) for m, gm in g.groupby("method", sort=False)}
        row: dict[str, Any] = {"v0 [m/s]": v0}
        row.update({f"{m.label} cost": cost.get(m) for m in methods})
        vs = mpc_vs_drl(cost)
        if vs is not None:
            row["MPC vs DRL [%]"] = vs
            ctx.facts.hfm_mpc_vs_drl[float(v0)] = vs
        row.update({f"{m.label} largest u step [m/s^2]": jumps.get((v0, m), "-") for m in methods})
        rows.append(row)
    return rows


def _cost_figure(ctx: Context, df: pd.DataFrame) -> str:
    series = {
        m.label: (g["v0"].tolist(), g["cost"].tolist())
        for m, g in df.sort_values("v0").groupby("method", sort=False)
    }
    labels = (
        "ego initial speed v0 [m/s] (lead at v0 + 5 m/s)",
        "episode cost [-]",
        ctx.title("Section 4.4: HFM, cost vs speed, x0 = [5, 5, 0]"),
    )
    return figures.line_plot(series, labels, ctx.out, "sec4_4_cost_vs_speed")


def _episode_figure(ctx: Context, r: Any, name: str) -> str:
    traj = ctx.res.trajectory("4.4", r.episode_id)
    title = ctx.title(f"Section 4.4: HFM, {r.method.label}, v0 = {r.v0:g} m/s, lead + 5 m/s")
    return figures.save(figures.hfm_episode(traj, title), ctx.out, name)


def figure_jobs(ctx: Context) -> dict[str, FigureJob]:
    """Cost against speed, then one episode figure per method at the highest speed, by name."""
    df = ctx.res.ok("4.4")
    if df.empty:
        return {}
    jobs = {
        "sec4_4_cost_vs_speed": FigureJob("HFM cost vs speed", 0, partial(_cost_figure, ctx, df))
    }
    vmax = df["v0"].max()
    for r in ctx.res.logged("4.4", df[df["v0"] == vmax]).itertuples():
        name = f"sec4_4_{r.method.kind}_fast"
        title = f"{r.method.label} at {vmax:g} m/s"
        jobs[name] = FigureJob(title, int(r.steps), partial(_episode_figure, ctx, r, name))
    return jobs


def section(ctx: Context) -> str:
    """Markdown of section 4.4, its table and figures."""
    df = ctx.res.ok("4.4")
    paper = "" if ctx.quick else f"Paper (qualitative): {PAPER_SAYS}.\n\n"
    if df.empty:
        return f"_not run_\n\n{paper}"
    rows = table(ctx, df)
    ctx.write_table(rows, "sec4_4")
    figs = [ctx.figure(name, job) for name, job in figure_jobs(ctx).items()]
    return paper + md_table(rows, nd=3) + links(figs)
