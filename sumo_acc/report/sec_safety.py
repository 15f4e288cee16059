"""Beyond the paper: the hard safety constraint and claim c4 (docs/safety.md sections 4-5).

The batch is ``experiments/beyond_safety.toml``. Plain functions DataFrame -> DataFrame; rows are
selected by columns (``controller_kind``, ``lead_model``, ``brake_decel``, ``scenario_brake``),
never by labels. A constrained IPO row is kept only where the lead it was planned for is the
scenario's (its ``brake_start``/``brake_decel`` give the scenario's ``scenario_brake``).
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from sumo_acc.batch.scenarios import brake_key
from sumo_acc.batch.store import EPISODES, load_episodes
from sumo_acc.report.context import Context
from sumo_acc.report.markdown import md_table

BATCH = "beyond_safety"  # experiments/beyond_safety.toml
KEY = "safety"  # reproduce --only key and report heading
TITLE = "Beyond the paper: the hard safety constraint (claim c4)"
COLUMNS = {  # result column -> table heading
    "cost": "cost",
    "safety_violations": "violations [steps]",
    "ttc_min": "min TTC [s]",
    "gap_min": "min gap [m]",
    "collided": "collision",
    "impact_speed": "impact speed [m/s]",
    "infeasible_steps": "infeasible steps",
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


def hard_constraint_table(df: pd.DataFrame) -> pd.DataFrame:
    """One row per scenario, controller kind and lead model: cost, violations, TTC, gap, impact.

    Costs are means over the scenario's episodes, violations sums, TTC and gap minima, the
    collision flag and impact speed the worst episode's.
    """
    keys = ["scenario", "controller_kind", "lead_model"]
    df = matched(df)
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


def load(ctx: Context) -> pd.DataFrame:
    """The batch's episodes that ran (empty when it was not run)."""
    folder = ctx.res.root / BATCH
    if not (folder / EPISODES).is_file():
        return pd.DataFrame()
    df = load_episodes(folder)
    return df[df["status"] != "failed"] if len(df) else df


def section(ctx: Context) -> str:
    """Markdown: the hard-constraint table and c4's verdict."""
    df = load(ctx)
    if df.empty:
        return "_not run_ (`sumo-acc batch experiments/beyond_safety.toml`)\n\n"
    table = hard_constraint_table(df)
    state, evidence = c4_verdict(table)
    intro = "Smoke test (reduced run): numbers shown, not conclusions.\n\n" if ctx.quick else ""
    ctx.write_table(rows := table.to_dict("records"), BATCH)
    return intro + md_table(rows, nd=3) + f"\n**c4** ({state}): {evidence}\n"
