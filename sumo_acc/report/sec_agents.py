"""Beyond the paper: every shipped agent compared (docs/experiments.md, "The agents compared").

The paper's tables compare one DRL agent, the default, which sections 4.2-4.5 run. This section
sets every shipped agent of :mod:`sumo_acc.rl.agents` beside MPC h = 5 s and the references on
the same experiments: both grids (4.2), the delay table (4.3), the HFM speeds (4.4) and the
drive cycles (4.5). The other agents' rows are the ``beyond_agents_*`` batches
(:data:`~sumo_acc.report.results.AGENT_BATCHES`); the default agent's, MPC's and the
references' are the paper sections' own. Claim c3 is re-tested per agent by the claims table's
own function (:func:`sumo_acc.report.claims.c3`). Methods are told apart by columns
(:class:`~sumo_acc.report.results.Method`), never by labels.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import pandas as pd

from sumo_acc.report import claims, sec42, sec43, sec44, sec45
from sumo_acc.report.context import Context, Facts
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import (
    AGENT_BATCHES,
    AGENTS_KEY,
    Method,
    agents_section,
    with_methods,
)
from sumo_acc.rl import agents

KEY = AGENTS_KEY  # reproduce --only key and report heading
TITLE = "Beyond the paper: the agents compared"
PerAgent = dict[Method, dict[Any, float]]  # MPC vs each agent [%], by speed or cycle


def agent_methods() -> list[Method]:
    """Every shipped agent as a method, in the registry's order."""
    return [Method("drl", None, name) for name in agents.available()]


def both(ctx: Context, sec: str) -> pd.DataFrame:
    """Paper section ``sec``'s episodes that ran, then its agents batch's (column ``section``)."""
    parts = [ctx.res.ok(s).assign(section=s) for s in (sec, agents_section(sec))]
    parts = [df for df in parts if len(df)]
    return pd.concat(parts, ignore_index=True) if parts else with_methods(pd.DataFrame())


def agents_table() -> list[dict[str, Any]]:
    """Each shipped agent: its label (recipe and budget) and how it was trained."""
    rows = []
    for name in agents.available():
        meta = agents.metadata(name)
        rows.append(
            {
                "method": agents.describe(name),
                "default": "yes" if name == agents.DEFAULT_AGENT else "",
                "backend": meta.get("backend", "-"),
                "seed": meta.get("seed"),
                "training wall [s]": meta.get("wall_s"),
                "training [steps/s]": meta.get("steps_per_s"),
            }
        )
    return rows


def grid_table(df: pd.DataFrame) -> list[dict[str, Any]]:
    """Mean cost per grid and method against the same grid's IPO [%]."""
    return [
        {"scenario": s, "method": m.label, "episodes": n, "mean cost": c, "vs IPO [%]": p}
        for s, m, n, c, p in sec42.grid_costs(df)
    ]


def delay_table(ctx: Context) -> tuple[list[dict[str, Any]], Facts]:
    """Section 4.3's table over every agent, and the delay facts it found (claim c3)."""
    sub = dataclasses.replace(ctx, facts=Facts())  # the claims table's facts stay 4.3's
    delayed = ("4.3", agents_section("4.3"))
    eps = sec43.episodes(sub, delayed, ("4.2", agents_section("4.2")))
    rows = sec43.table(sub, eps)
    return [{k: v for k, v in r.items() if k != "_method"} for r in rows], sub.facts


def hfm_table(df: pd.DataFrame) -> tuple[list[dict[str, Any]], PerAgent]:
    """Cost per speed and method, MPC against each agent (section 4.4's comparison) [%]."""
    rows: list[dict[str, Any]] = []
    per: PerAgent = {}
    for v0, g in df.groupby("v0", sort=True):
        cost = {m: float(gm["cost"].mean()) for m, gm in g.groupby("method", sort=False)}
        for m, c in cost.items():
            vs = sec44.mpc_vs_drl(cost, m) if m.kind == "drl" else None
            if vs is not None:
                per.setdefault(m, {})[float(v0)] = vs
            rows.append({"v0 [m/s]": v0, "method": m.label, "cost": c, "MPC vs agent [%]": vs})
    return rows, per


def cycle_table(df: pd.DataFrame) -> tuple[list[dict[str, Any]], PerAgent]:
    """Cost, gap error and jerk per cycle and method, MPC against each agent (section 4.5's)."""
    rows: list[dict[str, Any]] = []
    per: PerAgent = {}
    df = df.assign(cycle=df["route"].map(sec45.cycle_name))
    for cycle, g in df.groupby("cycle", sort=False):
        for r in g.itertuples():
            jerk = (r.jerk_min, r.jerk_mean, r.jerk_max)
            vs = sec45.mpc_vs_drl(g, r.method) if r.method.kind == "drl" else None
            if vs is not None:
                per.setdefault(r.method, {})[str(cycle)] = vs
            rows.append(
                {
                    "cycle": cycle,
                    "method": r.method.label,
                    "cost": r.cost,
                    "e min/mean/max [m]": sec45.triple((r.e_min, r.e_mean, r.e_max)),
                    "jerk min/mean/max [m/s^3]": sec45.triple(jerk),
                    "MPC vs agent [%]": vs,
                    "collisions": r.collisions,
                }
            )
    return rows, per


def c3_table(ctx: Context, delay: Facts, hfm: PerAgent, cycles: PerAgent) -> list[dict[str, Any]]:
    """Claim c3 per agent: its delay, HFM and cycle facts through :func:`claims.c3`."""
    rows = []
    for m in agent_methods():
        f = Facts(
            delay_vs_none=delay.delay_vs_none,
            delay_vs_delayed_ipo=delay.delay_vs_delayed_ipo,
            hfm_mpc_vs_drl=hfm.get(m, {}),
            cycle_mpc_vs_drl=cycles.get(m, {}),
        )
        state, evidence = claims.c3(f, m)
        rows.append({"agent": m.label, "c3": claims.shown(state, ctx.quick), "evidence": evidence})
    return rows


INTRO = (
    "The paper's sections above compare its one DRL agent (the default). Here every shipped "
    "agent runs the same experiments beside MPC h = 5 s and the references; each is named by "
    "its recipe and training budget (its metadata, `agents/<name>.json`).\n\n"
)
C3_NOTE = (
    "\nClaim c3 (DRL tolerates modelling errors better than MPC) per agent, by the claims "
    "table's own test on sections 4.3-4.5's comparisons (the safety section's further delays "
    "enter the claims table for the default agent only).\n\n"
)


def _delay_figure(ctx: Context, rows: list[dict[str, Any]]) -> str:
    title = "The agents compared: cost vs control delay (normal grid)"
    return sec43.delay_figure(ctx, rows, title, "agents")


def section(ctx: Context) -> str:
    """Markdown of the section: the agents, both grids, delays, HFM speeds, cycles, c3."""
    if all(ctx.res.ok(agents_section(s)).empty for s in AGENT_BATCHES):
        return "_not run_ (`sumo-acc reproduce --only agents`)\n"
    text, figs = INTRO + md_table(agents_table(), nd=1), []
    grids = grid_table(both(ctx, "4.2"))
    delays, delay_facts = delay_table(ctx)
    hfm, hfm_per = hfm_table(both(ctx, "4.4"))
    cycles_df = both(ctx, "4.5")
    cycles, cycle_per = cycle_table(cycles_df) if len(cycles_df) else ([], {})
    verdicts = c3_table(ctx, delay_facts, hfm_per, cycle_per)
    parts = (
        ("grids", "Both grids (section 4.2)", grids, None),
        ("delay", "The delay table (section 4.3)", delays, sec43.COLUMNS),
        ("hfm", "HFM, constant-speed lead (section 4.4)", hfm, None),
        ("cycles", "HFM, drive cycles in SUMO (section 4.5)", cycles, None),
    )
    for name, heading, rows, cols in parts:
        ctx.write_table(rows, f"agents_{name}")
        text += f"\n### {heading}\n\n" + md_table(rows, cols, 2)
    if delays:
        figs.append(("The agents: cost vs delay", _delay_figure(ctx, delays)))
    ctx.write_table(verdicts, "agents_c3")
    return text + C3_NOTE + md_table(verdicts) + links(figs)
