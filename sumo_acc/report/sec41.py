"""Section 4.1 (docs/experiments.md): the horizon sweep from x0 = [5, 5, 0]."""

from __future__ import annotations

from functools import partial
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.ticker import FixedLocator, ScalarFormatter

from sumo_acc import paper
from sumo_acc.report import figures
from sumo_acc.report.context import Context, FigureJob
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import DRL, IPO, MPC5, Method, pct, pick

TIMESERIES = (IPO, MPC5, Method("mpc", 2.5), DRL)
# the paper's shortest horizon that does not collapse: h = 2.8 s (+2.2 % vs IPO)
PAPER_RECOVERED_S = min(k[1] for k, v in paper.COM_SINGLE.items() if k[1] and v["vs_ipo_pct"] < 100)


def _row(ctx: Context, method: Method, r: Any, ref: float) -> dict[str, Any]:
    ours = pct(r.cost, ref) if r is not None else None
    p = paper.COM_SINGLE.get(method.paper_key, {})
    row: dict[str, Any] = {
        "method": method.label,
        "cost": r.cost if r is not None else None,
        "ours vs IPO [%]": ours,
    }
    ctx.paper_columns(row, ours, p.get("vs_ipo_pct"))
    row["our time [s]"] = r.episode_wall_s if r is not None else None
    if not ctx.quick:
        row["paper time [s]"] = p.get("wall_s")
    row["status"] = r.status if r is not None else "not run"
    return row


def table(ctx: Context, df: pd.DataFrame, ref: float) -> list[dict[str, Any]]:
    """The paper's rows with ours beside them, then our rows the paper does not have."""
    ours = {r.method: r for r in df.itertuples()}
    keys = [] if ctx.quick else [Method.from_paper(k) for k in paper.COM_SINGLE]
    keys += [m for m in ours if m not in keys]
    rows = [_row(ctx, m, ours.get(m), ref) for m in keys]
    for m, r in ours.items():
        ctx.facts.single_vs_ipo[m] = pct(r.cost, ref)
        ctx.facts.step_s_median[m] = float(r.solve_s_median)
    return rows


def horizon_figure(ctx: Context, df: pd.DataFrame, ref: float) -> str:
    """Episode cost relative to IPO against the horizon: ours, and the paper's beside it."""
    fig, ax = plt.subplots(figsize=(7, 4))
    mpc = df[df["controller_kind"] == "mpc"].sort_values("horizon")
    # markers only: no line drawn through horizons that were not run
    ax.plot(mpc["horizon"], mpc["cost"] / ref, "o", ms=7, label="MPC, ours")
    if not ctx.quick:
        hp = [(k[1], 1 + v["vs_ipo_pct"] / 100) for k, v in paper.COM_SINGLE.items() if k[1]]
        ax.plot(*zip(*hp, strict=True), "x", ms=9, mew=2, color="C3", label="MPC, the paper")
    ax.axhline(1.0, color="k", ls="--", lw=1, label="IPO (the optimum)")
    drl = pick(df, DRL)
    if len(drl):
        ax.axhline(float(drl["cost"].iloc[0]) / ref, color="C2", ls=":", label="DRL, ours")
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(FixedLocator([1, 1.5, 2, 3, 5, 10, 15, 20]))
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(plt.NullFormatter())
    ax.set_xlabel("MPC prediction horizon h [s]")
    ax.set_ylabel("episode cost / IPO cost [-] (log)")
    ax.set_title(ctx.title("Section 4.1: episode cost vs horizon, x0 = [5, 5, 0]"))
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    return figures.save(fig, ctx.out, "sec4_1_cost_vs_horizon")


def variants_table(ctx: Context) -> str:
    """The horizon threshold under formulation variants (sumo_acc.studies.horizon)."""
    doc = ctx.res.horizon_variants
    if doc is None:
        return "\n_Horizon threshold under formulation variants: not run (full reproduce only)._\n"
    rows = [
        {
            "formulation": v["label"],
            "longest collapsing h [s]": v["collapsed_s"],
            "shortest working h [s]": v["recovered_s"],
        }
        for v in doc["variants"]
    ]
    if not ctx.quick:
        bad = [k[1] for k, v in paper.COM_SINGLE.items() if k[1] and v["vs_ipo_pct"] >= 100]
        rows.append(
            {
                "formulation": "the paper (from its table)",
                "longest collapsing h [s]": max(bad),
                "shortest working h [s]": PAPER_RECOVERED_S,
            }
        )
    ctx.write_table(rows, "sec4_1_horizon_variants")
    closest = min(doc["variants"], key=lambda v: abs(v["recovered_s"] - PAPER_RECOVERED_S))
    reached = [v["label"] for v in doc["variants"] if v["recovered_s"] == PAPER_RECOVERED_S]
    verdict = (
        f"Closest to the paper's {PAPER_RECOVERED_S:g} s: {closest['label']} "
        f"({closest['recovered_s']:g} s). "
        + (
            f"Reaching it: {'; '.join(reached)}.\n"
            if reached
            else "None of the variants tried reaches it.\n"
        )
    )
    return (
        "\n### Why our threshold differs from the paper's\n\n"
        "An MPC written independently of sumo-acc's controllers (its own CasADi model and cost, "
        "solved by IPOPT; `sumo_acc/studies/horizon.py`) reproduces our threshold with the "
        "plain formulation. Each row bisects, on the 0.1 s grid, the horizon where the closed "
        f"loop from x0 = {doc['x0']} stops collapsing (collapsed: cost above "
        f"{doc['collapse_factor']:g} x the IPO optimum {doc['ipo_cost']:.4f}) when one detail the "
        "paper does not state is changed; every loop is scored by the same true cost.\n\n"
        + md_table(rows, nd=1)
        + "\n"
        + verdict
    )


def _timeseries_figure(ctx: Context, drawn: pd.DataFrame) -> str:
    trajs = ctx.res.trajectories("4.1", drawn)
    title = ctx.title("Section 4.1: x0 = [5 m, 5 m/s, 0 m/s^2] on the COM")
    return figures.timeseries(trajs, title, ctx.out, "sec4_1_timeseries")


def _episodes(ctx: Context) -> tuple[pd.DataFrame, float] | None:
    """The episodes that ran and IPO's cost (the reference), None without an IPO run."""
    df = ctx.res.ok("4.1")
    ipo = pick(df, IPO)
    return None if ipo.empty else (df, float(ipo["cost"].iloc[0]))


def figure_jobs(ctx: Context) -> dict[str, FigureJob]:
    """Cost against horizon, then the time series of :data:`TIMESERIES` if logged, by name."""
    found = _episodes(ctx)
    if found is None:
        return {}
    df, ref = found
    jobs = {
        "sec4_1_cost_vs_horizon": FigureJob(
            "Cost vs horizon", 0, partial(horizon_figure, ctx, df, ref)
        )
    }
    drawn = ctx.res.logged("4.1", df[df["method"].isin(TIMESERIES)])
    if len(drawn):
        draw = partial(_timeseries_figure, ctx, drawn)
        jobs["sec4_1_timeseries"] = FigureJob(
            "Single-state time series", int(drawn["steps"].sum()), draw
        )
    return jobs


def section(ctx: Context) -> str:
    """Markdown of section 4.1, its table and figures."""
    if ctx.res.ok("4.1").empty:
        return "_not run_\n"
    found = _episodes(ctx)
    if found is None:
        return "_IPO reference missing_\n"
    df, ref = found
    rows = table(ctx, df, ref)
    ctx.write_table(rows, "sec4_1")
    figs = [ctx.figure(name, job) for name, job in figure_jobs(ctx).items()]
    note = (
        "Time = wall time of the whole episode, solver construction excluded "
        "(the paper's is its Python episode time).\n\n"
    )
    return note + md_table(rows) + links(figs) + variants_table(ctx)
