"""Section 4.2 (docs/experiments.md): the 75-state grids, normal and cut-in."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd

from sumo_acc import paper
from sumo_acc.report import figures
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import IPO, Method, pct, pick

STATE = ["scenario", "e0", "ev0", "a0"]


def grid_costs(df: pd.DataFrame) -> Iterator[tuple[str, Method, int, float, float]]:
    """Per grid with an IPO run and method: episodes, mean cost and its excess over IPO [%]."""
    for scen, g in df.groupby("scenario", sort=False):
        ipo = pick(g, IPO)
        if ipo.empty:
            continue
        ref = float(ipo["cost"].mean())
        for method, gm in g.groupby("method", sort=False):
            cost = float(gm["cost"].mean())
            yield str(scen), method, len(gm), cost, pct(cost, ref)


def table(ctx: Context, df: pd.DataFrame) -> list[dict[str, Any]]:
    """Mean cost per grid and method against IPO, the paper's figure beside it."""
    rows = []
    for scen, method, n, cost, ours in grid_costs(df):
        row = {
            "scenario": scen,
            "method": method.label,
            "episodes": n,
            "mean cost": cost,
            "ours vs IPO [%]": ours,
        }
        ctx.paper_columns(row, ours, paper.COM_GRID.get(scen, {}).get(method.paper_key))
        rows.append(row)
        ctx.facts.grid_vs_ipo[(scen, method)] = ours
    if not ctx.quick:
        have = {(r["scenario"], r["method"]) for r in rows}
        for scen, methods in paper.COM_GRID.items():
            for key, value in methods.items():
                if (scen, Method.from_paper(key).label) not in have:
                    label = Method.from_paper(key).label
                    rows.append(
                        {
                            "scenario": scen,
                            "method": label,
                            "episodes": 0,
                            "paper vs IPO [%]": value,
                        }
                    )
    return rows


def per_state_increase(df: pd.DataFrame) -> pd.DataFrame:
    """Each episode's cost increase over IPO's from the same initial state [%]."""
    ipo = pick(df, IPO)[STATE + ["cost"]].rename(columns={"cost": "ipo"})
    m = df[df["method"] != IPO].merge(ipo, on=STATE)
    return m.assign(increase=100.0 * (m["cost"] - m["ipo"]) / m["ipo"])


def e0_figure(ctx: Context, inc: pd.DataFrame) -> str:
    """Mean increase over IPO per e0 with the interquartile band over states, and n."""
    fig, ax = plt.subplots(figsize=(7, 4))
    groups = inc.groupby(["method", "scenario"], sort=False)
    for i, ((method, scen), g) in enumerate(groups):
        q = g.groupby("e0")["increase"].describe()
        n = "/".join(str(int(c)) for c in sorted(set(q["count"])))
        color = f"C{i}"
        label = f"{method.label}, {scen} grid (n = {n} states per e0)"
        ax.plot(q.index, q["mean"], "o-", color=color, label=label)
        ax.fill_between(q.index, q["25%"], q["75%"], color=color, alpha=0.15)
    ax.axvspan(-5, 5, color="0.5", alpha=0.08, label="DRL training range of e0")
    ax.set_xlabel("initial gap error e0 [m]")
    ax.set_ylabel("cost increase vs IPO [%]\n(mean; band: interquartile range)")
    ax.set_title(ctx.title("Section 4.2: cost increase vs IPO per e0"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return figures.save(fig, ctx.out, "sec4_2_cost_vs_e0")


def section(ctx: Context) -> str:
    """Markdown of section 4.2, its table and the per-e0 figure."""
    df = ctx.res.ok("4.2")
    if df.empty:
        return "_not run_\n"
    rows = table(ctx, df)
    ctx.write_table(rows, "sec4_2")
    text = md_table(rows) if rows else "_IPO reference missing_\n"
    inc = per_state_increase(df)
    figs = [("Cost increase vs e0", e0_figure(ctx, inc))] if len(inc) else []
    return text + links(figs)
