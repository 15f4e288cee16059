"""Beyond the paper: safety and robustness (docs/safety.md sections 4-6).

Six batches, run by ``sumo-acc reproduce --only safety``: ``beyond_safety`` (COM binding
scenarios, every controller), ``beyond_safety_sumo`` (the same as SUMO route files),
``beyond_delay`` and ``beyond_delay_robust`` (the delay table; the scenario MPC on five of the
grid's states) and ``beyond_cycles``, ``beyond_cycles_robust`` (the HFM on the drive cycles). Plain
functions DataFrame -> DataFrame; rows are selected by columns (``controller_kind``,
``lead_model``, ``model_delay``, ``brake_decel``, ``scenario_brake``, ``route``), never by
labels. A constrained IPO row is kept only where the lead it was planned for is the scenario's
(its ``brake_start``/``brake_decel`` give the scenario's ``scenario_brake``).
"""

from __future__ import annotations

import json
from pathlib import PurePosixPath
from typing import Any

import numpy as np
import pandas as pd

from sumo_acc.batch.case import brake_key
from sumo_acc.batch.store import EPISODES, MANIFEST, load_episodes
from sumo_acc.report import figures, sec43
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import links, md_table
from sumo_acc.report.results import pct
from sumo_acc.safety import SafetyParams, safety_gap, time_to_collision

BATCH = "beyond_safety"  # experiments/beyond_safety.toml
SUMO_BATCH = "beyond_safety_sumo"  # experiments/beyond_safety_sumo.toml
DELAY_BATCH = "beyond_delay"  # experiments/beyond_delay.toml
DELAY_ROBUST_BATCH = "beyond_delay_robust"  # the scenario MPC on five of the grid's states
CYCLES_BATCH = "beyond_cycles"  # experiments/beyond_cycles.toml
CYCLES_ROBUST_BATCH = "beyond_cycles_robust"  # the scenario MPC on US06
KEY = "safety"  # reproduce --only key and report heading
TITLE = "Beyond the paper: safety and robustness"
TRACE_BRAKE = (2.0, 6.0)  # the braking scenario drawn over time: (t_start [s], decel [m/s^2])
COLUMNS = {  # result column -> table heading
    "cost": "cost",
    "safety_violations": "violations [steps]",
    "ttc_min": "min TTC [s]",
    "gap_min": "min gap [m]",
    "collided": "collision",
    "impact_speed": "impact speed [m/s]",
    "infeasible_steps": "infeasible steps",
}
CYCLE_COLUMNS = {
    "cost": "cost",
    "safety_violations": "violations [steps]",
    "gap_min": "min gap [m]",
    "ttc_min": "min TTC [s]",
    "decel_peak": "peak decel [m/s^2]",
    "jerk_peak": "peak jerk [m/s^3]",
    "iso_jerk_excess": "ISO jerk excess [m/s^3]",
}


def _col(df: pd.DataFrame, name: str) -> pd.Series:
    return df[name] if name in df else pd.Series([None] * len(df), index=df.index, dtype=object)


def matched(df: pd.DataFrame) -> pd.DataFrame:
    """``df`` without the constrained IPO rows planned for another lead than the scenario's."""
    if df.empty:
        return df
    planned = [
        brake_key(None if pd.isna(d) else (s, d))
        for s, d in zip(_col(df, "brake_start"), _col(df, "brake_decel"), strict=True)
    ]
    actual = [None if pd.isna(v) else v for v in _col(df, "scenario_brake")]
    keep = [
        k != "ipo-safe" or p == a
        for k, p, a in zip(df["controller_kind"], planned, actual, strict=True)
    ]
    return df[keep]


def controller_label(kind: str, lead_model: Any) -> str:
    """``mpc-safe (braking)`` for a constrained MPC, else the kind."""
    return f"{kind} ({lead_model})" if isinstance(lead_model, str) else kind


def with_routes(df: pd.DataFrame) -> pd.DataFrame:
    """``scenario`` extended by the route file's stem where there is one (``sumo brake3``)."""
    if df.empty or "route" not in df:
        return df
    stems = [
        f"{s} {PurePosixPath(str(r)).name.removesuffix('.rou.xml')}" if isinstance(r, str) else s
        for s, r in zip(df["scenario"], df["route"], strict=True)
    ]
    return df.assign(scenario=stems)


def hard_constraint_table(df: pd.DataFrame) -> pd.DataFrame:
    """One row per scenario, controller kind and lead model: cost, violations, TTC, gap, impact.

    Costs are means over the scenario's episodes, violations sums, TTC and gap minima, the
    collision flag and impact speed the worst episode's.
    """
    keys = ["scenario", "controller_kind", "lead_model"]
    df = matched(with_routes(df))
    if df.empty:
        return pd.DataFrame(columns=[*keys, "controller", *COLUMNS.values()])
    # impact_speed is set exactly when the ego collided (sumo_acc.loop)
    df = df.assign(lead_model=_col(df, "lead_model"), collided=_col(df, "impact_speed").notna())
    cols = [c for c in COLUMNS if c in df]
    how = {"safety_violations": "sum", "ttc_min": "min", "gap_min": "min", "collided": "max"}
    how |= {"impact_speed": "max"}
    agg = {c: how.get(c, "mean") for c in cols}
    out = df.groupby(keys, sort=True, dropna=False).agg(agg).reset_index()
    pairs = zip(out["controller_kind"], out["lead_model"], strict=True)
    out.insert(1, "controller", [controller_label(k, m) for k, m in pairs])
    return out.rename(columns=COLUMNS)


def c4_verdict(table: pd.DataFrame) -> tuple[str, str]:
    """Claim c4 from the table: the braking-model MPC keeps the constraint, DRL breaks it.

    Judged on the scenarios where the constraint can be kept at all: those where the
    constrained optimum (``ipo-safe``, knowing the lead) has no violation. Supported when there
    the worst-case (braking) constrained MPC has no violation and no collision and DRL violates
    it in at least one; "not tested" without the three controllers.
    """
    viol, coll = COLUMNS["safety_violations"], COLUMNS["collided"]
    kind = table["controller_kind"]
    safe = table[(kind == "mpc-safe") & (table["lead_model"] == "braking")]
    drl, opt = table[kind == "drl"], table[kind == "ipo-safe"]
    if safe.empty or drl.empty or opt.empty:
        return "not tested", "needs mpc-safe (braking), ipo-safe and DRL in the safety batch"
    both = safe[["scenario", viol, coll]].merge(drl[["scenario", viol]], on="scenario")
    both = both.merge(opt[["scenario", viol]].rename(columns={viol: "opt"}), on="scenario")
    keep = both[both["opt"] == 0]
    if keep.empty:
        return "not tested", "no scenario where the constrained optimum keeps the constraint"
    safe_v, drl_v = int(keep[f"{viol}_x"].sum()), int(keep[f"{viol}_y"].sum())
    safe_c = int(keep[coll].astype(bool).sum())
    state = "supported" if safe_v == 0 and safe_c == 0 and drl_v > 0 else "not supported"
    per = "; ".join(
        f"{r['scenario']}: {int(r[f'{viol}_x'])} vs {int(r[f'{viol}_y'])} (optimum {int(r['opt'])})"
        for _, r in both.iterrows()
    )
    return state, (
        f"violation steps, braking-model safe MPC vs DRL (constrained optimum): {per}; judged "
        f"where the optimum has none; safe MPC collisions there {safe_c}"
    )


def load(ctx: Context, batch: str = BATCH) -> pd.DataFrame:
    """A batch's episodes that ran (empty when it was not run)."""
    folder = ctx.res.root / batch
    if not (folder / EPISODES).is_file():
        return pd.DataFrame()
    df = load_episodes(folder)
    return df[df["status"] != "failed"] if len(df) else df


BATCHES = (BATCH, SUMO_BATCH, DELAY_BATCH, DELAY_ROBUST_BATCH, CYCLES_BATCH, CYCLES_ROBUST_BATCH)


def is_quick(ctx: Context) -> bool:
    """Reduced results: the report's, or any of this section's batches run ``--quick``."""
    for batch in BATCHES:
        path = ctx.res.root / batch / MANIFEST
        if path.is_file() and json.loads(path.read_text(encoding="utf-8")).get("quick"):
            return True
    return ctx.quick


def delay_method(kind: str, model_delay: Any) -> str:
    """The delay table's method of a row, from its kind and its model_delay column."""
    told = model_delay is not None and not (
        isinstance(model_delay, float) and np.isnan(model_delay)
    )
    names = {"mpc": "delay-aware MPC" if told else "paper MPC", "scenario-mpc": "scenario MPC"}
    names |= {"ipo": "delayed IPO" if told else "IPO", "drl": "DRL"}
    return names.get(kind, kind)


def delay_table(ctx: Context, df: pd.DataFrame, facts: bool = True) -> list[dict[str, Any]]:
    """Mean cost per method and plant delay, against the delayed IPO and the undelayed one.

    The delayed IPO is the one of the same batch (the same states); the undelayed optimum is
    section 4.2's IPO on the whole normal grid, when it was run (only for a batch over the
    whole grid). With ``facts``, records each method's gap to the delayed optimum in
    ``ctx.facts.safety_delay`` (claim c3).
    """
    if df.empty:
        return []
    pairs = zip(df["controller_kind"], _col(df, "model_delay"), strict=True)
    methods = [delay_method(k, m) for k, m in pairs]
    df = df.assign(method=methods, delay=df["delay"].fillna(0.0))
    base = ctx.res.ok("4.2")
    if len(base):
        base = base[(base["scenario"] == "normal") & (base["controller_kind"] == "ipo")]
    whole = len(base) and df["state_index"].nunique() == base["state_index"].nunique()
    none = float(base["cost"].mean()) if whole else None
    opt = df[df["method"] == "delayed IPO"].groupby("delay")["cost"].mean().to_dict()
    rows = []
    for (method, delay), g in df.groupby(["method", "delay"], sort=True):
        cost = float(g["cost"].mean())
        ref = opt.get(delay)
        row = {"method": method, "delay [s]": delay, "states": g["state_index"].nunique()}
        row |= {"episodes": len(g), "mean cost": cost}
        row["vs delayed IPO [%]"] = pct(cost, ref) if ref is not None else None
        row["vs IPO, no delay [%]"] = pct(cost, none) if none is not None else None
        row["violations [steps]"] = int(g["safety_violations"].sum())
        rows.append(row)
        if ref is not None and facts:
            ctx.facts.safety_delay[(method, float(delay))] = pct(cost, ref)
    return rows


def cycles_table(df: pd.DataFrame) -> list[dict[str, Any]]:
    """Per drive cycle and controller: cost, violations, min gap and TTC, peaks, ISO excess."""
    if df.empty:
        return []
    df = with_routes(df).assign(lead_model=_col(df, "lead_model"))
    cols = [c for c in CYCLE_COLUMNS if c in df]
    how = {"safety_violations": "sum", "gap_min": "min", "ttc_min": "min"}
    how |= {"decel_peak": "max", "jerk_peak": "max", "iso_jerk_excess": "max"}
    keys = ["scenario", "controller_kind", "lead_model"]
    out = df.groupby(keys, sort=True, dropna=False).agg({c: how.get(c, "mean") for c in cols})
    out = out.reset_index()
    pairs = zip(out["controller_kind"], out["lead_model"], strict=True)
    out.insert(1, "controller", [controller_label(k, m) for k, m in pairs])
    out = out.drop(columns=["controller_kind", "lead_model"]).rename(columns=CYCLE_COLUMNS)
    return list(out.to_dict("records"))


def _delay_figure(ctx: Context, rows: list[dict[str, Any]]) -> str:
    full = max(r["states"] for r in rows)

    def label(r: dict[str, Any]) -> str:  # a method run on fewer states: its mean is over others
        return r["method"] if r["states"] == full else f"{r['method']} ({r['states']} states)"

    title = "Cost vs actuation delay, every method (normal grid)"
    return sec43.delay_figure(ctx, rows, title, "safety", label)


def _trace_figure(ctx: Context, df: pd.DataFrame) -> str | None:
    """Gap and TTC over time in the braking scenario, per controller, the constraint drawn."""
    if df.empty or "scenario_brake" not in df:
        return None
    key = brake_key(TRACE_BRAKE)
    sel = matched(df)
    sel = sel[[v == key for v in sel["scenario_brake"]]]
    sp = SafetyParams()
    trajs, bound, ttc = {}, {}, {}
    for r in sel.itertuples():
        t = _trajectory(ctx, r.episode_id)
        label = controller_label(r.controller_kind, getattr(r, "lead_model", None))
        if t is None or label in trajs or "gap" not in t:
            continue
        trajs[label] = t
        bound[label] = pd.Series(safety_gap(t["v_ego"].to_numpy(), sp))
        ttc[label] = pd.Series(
            time_to_collision(t["gap"].to_numpy(), (t["v_ego"] - t["v_lead"]).to_numpy())
        )
    if not trajs:
        return None
    title = ctx.title(
        f"Lead braking at {TRACE_BRAKE[1]:g} m/s^2 from t = {TRACE_BRAKE[0]:g} s (COM)"
    )
    return figures.gap_ttc(trajs, bound, ttc, title, ctx.out, "safety_gap_ttc_brake")


def _trajectory(ctx: Context, episode_id: str) -> pd.DataFrame | None:
    path = ctx.res.root / BATCH / "trajectories" / f"{episode_id}.parquet"
    return pd.read_parquet(path) if path.is_file() else None


def _violation_figure(ctx: Context, table: pd.DataFrame) -> str | None:
    """Violation steps per controller, one bar per binding scenario."""
    if table.empty:
        return None
    viol = COLUMNS["safety_violations"]
    counts = table.pivot_table(index="controller", columns="scenario", values=viol, aggfunc="sum")
    values = {
        str(c): {str(s): float(v) for s, v in row.items() if pd.notna(v)}
        for c, row in counts.iterrows()
    }
    labels = (
        "violation steps (symmetric log scale)",
        ctx.title("Safety-constraint violations per controller and scenario"),
    )
    return figures.grouped_bars(values, labels, ctx.out, "safety_violations")


def section(ctx: Context) -> str:
    """Markdown: the delay table, the hard-constraint table, the drive cycles, c4's verdict."""
    com, sumo = load(ctx), load(ctx, SUMO_BATCH)
    delay, cycles = load(ctx, DELAY_BATCH), load(ctx, CYCLES_BATCH)
    cycles = pd.concat([cycles, load(ctx, CYCLES_ROBUST_BATCH)], ignore_index=True)
    if com.empty and sumo.empty and delay.empty and cycles.empty:
        return "_not run_ (`sumo-acc reproduce --only safety`)\n\n"
    quick = is_quick(ctx)  # reduced runs feed no claim
    intro = "Smoke test (reduced run): numbers shown, not conclusions.\n\n" if quick else ""
    parts = [intro]
    robust = delay_table(ctx, load(ctx, DELAY_ROBUST_BATCH), facts=False)
    drows = delay_table(ctx, delay, facts=not quick)
    drows += [r for r in robust if r["method"] == "scenario MPC"]
    figs: list[tuple[str, str | None]] = []
    if drows:
        ctx.write_table(drows, DELAY_BATCH)
        figs.append(("Cost vs delay", _delay_figure(ctx, drows)))
        parts.append("### Actuation delay (normal grid)\n\n" + md_table(drows, nd=3))
        if robust:  # the scenario MPC's states are a subset: its own references beside it
            parts.append(
                "The scenario MPC runs on a subset of the grid's states (`states`); its "
                "`vs delayed IPO` is against the delayed IPO on those states:\n\n"
                + md_table(robust, nd=3)
            )
    table = hard_constraint_table(pd.concat([com, sumo], ignore_index=True))
    if len(table):
        state, evidence = c4_verdict(table)
        if quick and state != "not tested":
            state = "not tested (quick smoke test: reduced runs)"
        ctx.facts.c4 = (state, evidence)
        ctx.write_table(rows := table.to_dict("records"), BATCH)
        shown_cols = ["scenario", "controller", *COLUMNS.values()]
        parts.append(
            "### Hard constraint in the binding scenarios\n\n" + md_table(rows, shown_cols, 3)
        )
        parts.append(f"\n**c4** ({state}): {evidence}\n")
        figs += [("Gap and TTC, braking lead", _trace_figure(ctx, com))]
        figs += [("Violations per controller", _violation_figure(ctx, table))]
    crows = cycles_table(cycles)
    if crows:
        ctx.write_table(crows, CYCLES_BATCH)
        parts.append("### Drive cycles on the HFM (SUMO)\n\n" + md_table(crows, nd=3))
    shown = [(name, path) for name, path in figs if path is not None]
    return "\n".join(parts) + (links(shown) if shown else "")
