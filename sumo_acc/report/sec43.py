"""Section 4.3 (docs/experiments.md): cost against actuation delay on the normal grid.

Each delayed cost is compared with the same method without delay, with the undelayed optimum
and with the delayed optimum (the IPO planned for the plant's delay, docs/mpc.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

from sumo_acc.report import figures
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import IPO, pct

PAPER_SAYS = (
    "similar costs for delays <= 0.2 s; at 0.4 s MPC oscillates in steady state and "
    "costs much more; DRL settles with zero steady-state error"
)
TAIL_S = 5.0  # the steady-state window at the end of each episode [s]


def episodes(
    ctx: Context, delayed: tuple[str, ...] = ("4.3",), undelayed: tuple[str, ...] = ("4.2",)
) -> pd.DataFrame:
    """The delayed episodes, with the normal grid of ``undelayed`` as delay 0 for the same methods.

    ``delayed``, ``undelayed``: keys of :class:`~sumo_acc.report.results.Results` tables (the
    agents section passes its own batches beside 4.3's and 4.2's).
    """
    parts = [ctx.res.ok(sec).assign(section=sec) for sec in delayed]
    parts = [df.assign(delay=df["delay"].fillna(0.0)) for df in parts if len(df)]
    methods = {m for df in parts for m in df["method"]}
    for sec in undelayed:
        base = ctx.res.ok(sec)
        if len(base):
            base = base[(base["scenario"] == "normal") & base["method"].isin(methods)]
            parts.append(base.assign(delay=0.0, section=sec))
    return pd.concat(parts, ignore_index=True)


def steady_state(ctx: Context, g: pd.DataFrame) -> tuple[float, float]:
    """Mean |e| [m] and mean std(u) [m/s^2] over the last 5 s of the stored logs of ``g``."""
    es, us = [], []
    for sec, episode_id in zip(g["section"], g["episode_id"], strict=True):  # not itertuples:
        # a row of ~100 columns as a tuple costs more than reading its log's three columns
        log = ctx.res.log_columns(sec, episode_id, ("t", "e", "u"))
        if log is None or not len(log[0]):
            continue
        t, e, u = log
        tail = t >= t.max() - TAIL_S + 1e-9
        es.append(float(np.abs(e[tail]).mean()))
        us.append(float(u[tail].std(ddof=1)) if tail.sum() > 1 else math.nan)  # as pandas' std
    return (float(np.mean(es)) if es else math.nan, float(np.mean(us)) if us else math.nan)


def table(ctx: Context, allrows: pd.DataFrame) -> list[dict[str, Any]]:
    """Mean cost per method and delay, against the same method without delay."""
    rows = []
    for (method, delay), g in allrows.groupby(["method", "delay"], sort=True):
        late = steady_state(ctx, g)
        rows.append(
            {
                "method": method.label,
                "_method": method,
                "delay [s]": delay,
                "episodes": len(g),
                "mean cost": float(g["cost"].mean()),
                "mean abs(e), last 5 s [m]": late[0],
                "std(u), last 5 s [m/s^2]": late[1],
            }
        )
    for r in rows:
        ref = [q for q in rows if q["_method"] == r["_method"] and q["delay [s]"] == 0.0]
        r["vs delay 0 [%]"] = pct(r["mean cost"], ref[0]["mean cost"]) if ref else None
        if r["vs delay 0 [%]"] is not None:
            ctx.facts.delay_vs_none[(r["_method"], float(r["delay [s]"]))] = r["vs delay 0 [%]"]
        _vs_optima(ctx, r, rows)
    return rows


def _vs_optima(ctx: Context, r: dict[str, Any], rows: list[dict[str, Any]]) -> None:
    """Both references of a delayed row: the undelayed optimum and the delayed one.

    The undelayed optimum (IPO at delay 0) mixes what the delay costs any controller with how
    badly this one handles it; the delayed optimum (IPO planned for the plant's delay,
    docs/mpc.md section "Actuation delay") measures only the second.
    """
    ipo = {q["delay [s]"]: q["mean cost"] for q in rows if q["_method"] == IPO}
    none, same = ipo.get(0.0), ipo.get(r["delay [s]"])
    r["vs IPO, no delay [%]"] = pct(r["mean cost"], none) if none is not None else None
    r["vs delayed IPO [%]"] = pct(r["mean cost"], same) if same is not None else None
    if r["vs delayed IPO [%]"] is not None and r["delay [s]"] > 0.0:
        key = (r["_method"], float(r["delay [s]"]))
        ctx.facts.delay_vs_delayed_ipo[key] = r["vs delayed IPO [%]"]


COLUMNS = [
    "method",
    "delay [s]",
    "episodes",
    "mean cost",
    "vs delay 0 [%]",
    "vs IPO, no delay [%]",
    "vs delayed IPO [%]",
    "mean abs(e), last 5 s [m]",
    "std(u), last 5 s [m/s^2]",
]


def section(ctx: Context) -> str:
    """Markdown of section 4.3, its table and the cost-vs-delay figure."""
    if ctx.res.ok("4.3").empty:
        return "_not run_\n"
    rows = table(ctx, episodes(ctx))
    ctx.write_table([{k: v for k, v in r.items() if k != "_method"} for r in rows], "sec4_3")
    fig = delay_figure(ctx, rows, "Section 4.3: cost vs control delay (normal grid)", "sec4_3")
    paper = "" if ctx.quick else f"Paper (qualitative): {PAPER_SAYS}.\n\n"
    return paper + md_table(rows, COLUMNS, 3) + links([("Cost vs delay", fig)])


def delay_figure(
    ctx: Context,
    rows: list[dict[str, Any]],
    title: str,
    name: str,
    label: Callable[[dict[str, Any]], str] = lambda r: str(r["method"]),
) -> str:
    """Mean grid cost vs actuation delay, a line per ``label`` of :func:`table`'s rows."""
    series: dict[str, tuple[list[float], list[float]]] = {}
    for r in rows:
        x, y = series.setdefault(label(r), ([], []))
        x.append(r["delay [s]"])
        y.append(r["mean cost"])
    labels = ("actuation delay tau_d [s]", "mean episode cost over the grid [-]", ctx.title(title))
    return figures.line_plot(series, labels, ctx.out, f"{name}_cost_vs_delay")
