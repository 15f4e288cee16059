"""The paper's COM tables (docs/experiments.md sections 4.1, 4.2): presets over the batch engine.

Each table is a list of methods (a label and a registered controller config), run as a batch
built in code (:mod:`sumo_acc.batch.presets`) with no results folder. Rows are told apart by
their columns as the report tells them (:func:`sumo_acc.report.results.with_methods`: the
controller kind and horizon), and compared with IPO by the report's own
:func:`~sumo_acc.report.results.pct`; the paper's figures (:mod:`sumo_acc.paper`, keyed by the
same method identity) are printed beside ours, never used to compute.
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sumo_acc import paper
from sumo_acc.batch import presets
from sumo_acc.batch.runner import WorkerPool
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.controllers.ipo_config import IPOConfig
from sumo_acc.controllers.mpc_config import MPCConfig, Solver
from sumo_acc.errors import UserInputError
from sumo_acc.params import DEFAULT_V0, GRIDS, SINGLE_X0, ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.report.results import IPO, pct, with_methods

SINGLE_HORIZONS = (2.5, 2.7, 2.8, 3.0, 5.0)  # docs/experiments.md section 4.1 [s]
_EPISODE_KEYS = ("cost", "e_min", "e_max", "solver_failures", "wall_s", "status")


@dataclass(frozen=True)
class Method:
    """A row of a comparison table: its label and its controller's registered config."""

    label: str
    config: Any


def default_methods(
    horizons: Sequence[float] = (5.0,), agent: Path | None = None, solver: Solver = "newton"
) -> list[Method]:
    """DRL, MPC at each horizon, and IPO last (the reference)."""
    mpc = [Method(f"MPC h={h:g} s", MPCConfig(horizon=h, solver=solver)) for h in horizons]
    return [
        Method("DRL", DRLConfig(agent=agent)),
        *mpc,
        Method("IPO", IPOConfig(solver=solver)),
    ]


def _episode(record: dict[str, Any]) -> dict[str, Any]:
    """An episode's figures as the tables show them (its own wall time, not the engine's)."""
    return {k: record["episode_wall_s" if k == "wall_s" else k] for k in _EPISODE_KEYS}


def _runs(
    methods: Sequence[Method],
    scenario: dict[str, Any],
    params: ACCParams | None,
    plant: Any = None,
    pool: WorkerPool | None = None,
) -> pd.DataFrame:
    """Every episode of ``methods`` on ``scenario``: columns ``record``, ``m`` (method index)."""
    tables = [presets.controller_table(m.config, name=f"m{i}") for i, m in enumerate(methods)]
    plants = [presets.plant_table(plant or COMConfig())]
    doc = presets.batch_doc("table", [scenario], tables, plants, params)
    runs = presets.run(doc, pool)
    df = pd.DataFrame([r.outcome.record for r in runs]).assign(m=[r.controller for r in runs])
    df["record"] = [r.outcome.record for r in runs]
    return with_methods(df)


def _ipo(methods: Sequence[Method]) -> list[int]:
    """The methods that are the IPO reference (by controller kind), or a one-line error."""
    ipo = [i for i, m in enumerate(methods) if CONTROLLERS.kind_of(m.config) == IPO.kind]
    if not ipo:
        raise UserInputError("a comparison table needs the IPO reference among its methods")
    return ipo


def com_single(
    methods: Sequence[Method] | None = None,
    x0: Sequence[float] = SINGLE_X0,
    params: ACCParams | None = None,
) -> dict[str, Any]:
    """Section 4.1: every method from one initial state, cost vs IPO and wall time."""
    p = params or ACCParams()
    methods = list(methods or default_methods(SINGLE_HORIZONS))
    _ipo(methods)
    builds = [presets.build_first(m.config, p) for m in methods]
    scenario = {"name": "single", "kind": "com", "x0": [float(v) for v in x0], "v0": DEFAULT_V0}
    df = _runs(methods, scenario, params)
    ref = df["record"][df["method"] == IPO].iloc[0]["cost"]
    rows = []
    for r in df.itertuples():
        e = _episode(r.record)
        ours = {"method": methods[r.m].label, "cost": e.pop("cost"), "wall_s": e.pop("wall_s")}
        ref_row = paper.COM_SINGLE.get(r.method.paper_key, {})
        rows.append(
            ours
            | {"build_s": builds[r.m], **e, "vs_ipo_pct": pct(ours["cost"], ref)}
            | {"paper_vs_ipo_pct": ref_row.get("vs_ipo_pct"), "paper_wall_s": ref_row.get("wall_s")}
        )
    return {"x0": list(map(float, x0)), "rows": rows, "collapse": collapse_horizon(ref, x0, params)}


def collapse_horizon(
    ipo_cost: float,
    x0: Sequence[float] = SINGLE_X0,
    params: ACCParams | None = None,
    lo: float = 2.5,
    hi: float = 5.0,
    factor: float = 2.0,
) -> dict[str, float]:
    """Bisect, on the dt grid, the shortest horizon whose MPC cost is below ``factor`` x IPO.

    Section 4.1's acute jump: below the returned ``collapsed_s`` the MPC's episode cost is more
    than ``factor`` times the optimum, from ``recovered_s`` on it is not (assuming, as the sweep
    shows, one jump). ``lo`` must collapse and ``hi`` must not. Each probe is a one-episode batch.
    """
    p = params or ACCParams()
    n_lo, n_hi = p.steps(lo), p.steps(hi)
    scenario = {"name": "single", "kind": "com", "x0": [float(v) for v in x0], "v0": DEFAULT_V0}

    def ok(n: int) -> bool:
        [cost] = _runs([Method("MPC", MPCConfig(horizon=n * p.dt))], scenario, params)["cost"]
        return bool(cost < factor * ipo_cost)

    if ok(n_lo) or not ok(n_hi):
        return {"collapsed_s": math.nan, "recovered_s": math.nan}
    while n_hi - n_lo > 1:
        mid = (n_lo + n_hi) // 2
        n_lo, n_hi = (n_lo, mid) if ok(mid) else (mid, n_hi)
    return {"collapsed_s": round(n_lo * p.dt, 10), "recovered_s": round(n_hi * p.dt, 10)}


def grid_runs(
    scenario: str,
    methods: Sequence[Method],
    params: ACCParams | None,
    delay: float | None,
    workers: int,
) -> pd.DataFrame:
    """Every method's episodes over the grid (see :func:`_runs`); IPO on the undelayed COM.

    ``workers`` processes (1 = in this process) run both batches (delayed methods, IPO).
    """
    grid = {"name": scenario, "kind": "com", "grid": scenario, "v0": DEFAULT_V0}
    ipo = _ipo(methods)
    others = [i for i in range(len(methods)) if i not in ipo]
    groups = [(ipo, COMConfig()), (others, COMConfig(delay=delay))] if delay is not None else []
    groups = groups or [(list(range(len(methods))), COMConfig())]
    parts = []
    with WorkerPool(workers) if workers > 1 else contextlib.nullcontext() as pool:
        for g, plant in groups:
            df = _runs([methods[i] for i in g], grid, params, plant, pool)
            parts.append(df.assign(m=[g[i] for i in df["m"]]))
    return pd.concat(parts, ignore_index=True).sort_values("m", kind="stable")


def _grid_row(label: str, rows: pd.DataFrame, ref: np.ndarray, paper_pct: Any) -> dict[str, Any]:
    """A method's summary over a grid; ``ref``: IPO's cost per state (state order)."""
    c = np.array(rows["cost"].tolist())
    per_state = [pct(ci, ri) for ci, ri in zip(c.tolist(), ref.tolist(), strict=True)]
    return {
        "method": label,
        "mean_cost": float(c.mean()),
        "solver_failures": int(sum(rows["solver_failures"])),
        "episode_s_total": float(sum(rows["episode_wall_s"])),
        "vs_ipo_pct": pct(float(c.mean()), float(ref.mean())),
        "mean_state_vs_ipo_pct": float(np.mean(per_state)),
        "worst_state_vs_ipo_pct": float(np.max(per_state)),
        "paper_vs_ipo_pct": paper_pct,
    }


def com_grid(
    scenario: str,
    methods: Sequence[Method] | None = None,
    params: ACCParams | None = None,
    delay: float | None = None,
    workers: int | None = None,
) -> dict[str, Any]:
    """Section 4.2 (and 4.3 with ``delay``): averages over a 75-state grid, per-state rows too.

    ``vs_ipo_pct`` compares average episode costs, as the paper does; ``mean_state_vs_ipo_pct``
    averages the per-state increases instead. IPO is always solved on the undelayed COM: it is
    the benchmark of the nominal problem. Episodes run on ``workers`` processes.
    """
    if scenario not in GRIDS:
        raise UserInputError(f"unknown grid {scenario!r}; choose one of {', '.join(GRIDS)}")
    n_workers = (os.cpu_count() or 1) if workers is None else workers
    if n_workers < 1:
        raise UserInputError(f"workers must be >= 1, got {n_workers}")
    methods = list(methods or default_methods())
    states = GRIDS[scenario].states()
    t0 = time.perf_counter()
    df = grid_runs(scenario, methods, params, delay, n_workers)
    wall = time.perf_counter() - t0
    ref = np.array(df[df["m"] == _ipo(methods)[0]]["cost"].tolist())
    summary, per_state = [], []
    for i, m in enumerate(methods):
        rows = df[df["m"] == i]
        key = rows["method"].iloc[0]
        paper_pct = paper.COM_GRID.get(scenario, {}).get(key.paper_key) if delay is None else None
        summary.append(_grid_row(m.label, rows, ref, paper_pct))
        per_state += [
            {"method": m.label, "e0": x0[0], "e_v0": x0[1], "a0": x0[2], **_episode(rec)}
            | {"vs_ipo_pct": pct(rec["cost"], float(ref[k]))}
            for k, (x0, rec) in enumerate(zip(states, rows["record"], strict=True))
        ]
    return {
        "scenario": scenario,
        "delay": delay,
        "n_states": len(states),
        "workers": n_workers,
        "wall_s": wall,
        "rows": summary,
        "per_state": per_state,
    }
