"""The paper's COM tables (docs/experiments.md sections 4.1, 4.2): presets over the batch engine.

Each table is a list of methods (a label and a :class:`ControllerSpec`), run as a batch built in
code (:mod:`sumo_acc.batch.presets`) with no results folder. The paper's figures from
:mod:`sumo_acc.paper` are printed beside ours, never used to compute.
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

from sumo_acc import paper
from sumo_acc.batch import presets
from sumo_acc.batch.runner import WorkerPool
from sumo_acc.controllers import ControllerSpec
from sumo_acc.errors import UserInputError
from sumo_acc.params import DEFAULT_V0, GRIDS, SINGLE_X0, ACCParams
from sumo_acc.plants import PlantSpec

SINGLE_HORIZONS = (2.5, 2.7, 2.8, 3.0, 5.0)  # docs/experiments.md section 4.1 [s]
_COM = PlantSpec("com")
_EPISODE_KEYS = ("cost", "e_min", "e_max", "solver_failures", "wall_s", "status")


@dataclass(frozen=True)
class Method:
    """A row of a comparison table."""

    label: str
    spec: ControllerSpec

    @property
    def paper_key(self) -> tuple[str, float | None]:
        """The key of :mod:`sumo_acc.paper`'s tables: (kind, MPC horizon or None)."""
        return (self.spec.kind, self.spec.horizon if self.spec.kind == "mpc" else None)


def default_methods(
    horizons: Sequence[float] = (5.0,), agent: Path | None = None, solver: str = "newton"
) -> list[Method]:
    """DRL, MPC at each horizon, and IPO last (the reference)."""
    mpc = [
        Method(f"MPC h={h:g} s", ControllerSpec("mpc", horizon=h, solver=solver)) for h in horizons
    ]
    return [
        Method("DRL", ControllerSpec("drl", agent=agent)),
        *mpc,
        Method("IPO", ControllerSpec("ipo", solver=solver)),
    ]


def _pct(cost: Any, ref: Any) -> Any:
    """Increase of ``cost`` over ``ref`` [%] (numbers or arrays)."""
    return 100.0 * (cost - ref) / ref


def _episode(record: dict[str, Any]) -> dict[str, Any]:
    """An episode's figures as the tables show them (its own wall time, not the engine's)."""
    return {k: record["episode_wall_s" if k == "wall_s" else k] for k in _EPISODE_KEYS}


def _runs(
    methods: Sequence[Method],
    scenario: dict[str, Any],
    params: ACCParams | None,
    plant: PlantSpec = _COM,
    pool: WorkerPool | None = None,
) -> list[tuple[int, int, dict[str, Any]]]:
    """(method index, state index, row) of every episode of ``methods`` on ``scenario``."""
    tables = [presets.controller_table(m.spec, name=f"m{i}") for i, m in enumerate(methods)]
    doc = presets.batch_doc("table", [scenario], tables, [presets.plant_table(plant)], params)
    return [
        (r.controller, r.episode.case.state_index, r.outcome.record) for r in presets.run(doc, pool)
    ]


def com_single(
    methods: Sequence[Method] | None = None,
    x0: Sequence[float] = SINGLE_X0,
    params: ACCParams | None = None,
) -> dict[str, Any]:
    """Section 4.1: every method from one initial state, cost vs IPO and wall time."""
    p = params or ACCParams()
    methods = list(methods or default_methods(SINGLE_HORIZONS))
    _require_ipo(methods)
    builds = [presets.build_first(m.spec, p) for m in methods]
    scenario = {"name": "single", "kind": "com", "x0": [float(v) for v in x0], "v0": DEFAULT_V0}
    rows = []
    for i, _, record in _runs(methods, scenario, params):
        r = _episode(record)
        rows.append(
            {"method": methods[i].label, "cost": r.pop("cost"), "wall_s": r.pop("wall_s")}
            | {"build_s": builds[i], **r}
        )
    ref = next(r["cost"] for r in rows if r["method"] == "IPO")
    for r, m in zip(rows, methods, strict=True):
        r["vs_ipo_pct"] = _pct(r["cost"], ref)
        ref_row = paper.COM_SINGLE.get(m.paper_key, {})
        r["paper_vs_ipo_pct"] = ref_row.get("vs_ipo_pct")
        r["paper_wall_s"] = ref_row.get("wall_s")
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
        [(_, _, row)] = _runs([Method("MPC", ControllerSpec("mpc", n * p.dt))], scenario, params)
        return bool(row["cost"] < factor * ipo_cost)

    if ok(n_lo) or not ok(n_hi):
        return {"collapsed_s": math.nan, "recovered_s": math.nan}
    while n_hi - n_lo > 1:
        mid = (n_lo + n_hi) // 2
        n_lo, n_hi = (n_lo, mid) if ok(mid) else (mid, n_hi)
    return {"collapsed_s": round(n_lo * p.dt, 10), "recovered_s": round(n_hi * p.dt, 10)}


def _require_ipo(methods: Sequence[Method]) -> None:
    if not any(m.label == "IPO" for m in methods):
        raise UserInputError("a comparison table needs the IPO reference among its methods")


def grid_runs(
    scenario: str,
    methods: Sequence[Method],
    params: ACCParams | None,
    delay: float | None,
    workers: int,
) -> list[list[dict[str, Any]]]:
    """Each method's rows over the grid, in state order; IPO on the undelayed COM.

    ``workers`` processes (1 = in this process) run both batches (delayed methods, IPO).
    """
    grid = {"name": scenario, "kind": "com", "grid": scenario, "v0": DEFAULT_V0}
    ipo = [i for i, m in enumerate(methods) if m.label == "IPO"]
    groups = (
        [ipo, [i for i in range(len(methods)) if i not in ipo]]
        if delay is not None
        else [list(range(len(methods)))]
    )
    out: list[list[dict[str, Any]]] = [[] for _ in methods]
    with WorkerPool(workers) if workers > 1 else contextlib.nullcontext() as pool:
        for g, plant in zip(groups, (PlantSpec("com"), PlantSpec("com", delay)), strict=False):
            for i, _k, r in _runs([methods[i] for i in g], grid, params, plant, pool):
                out[g[i]].append(_episode(r))
    return out


def _grid_row(
    label: str, rows: list[dict[str, Any]], ref: np.ndarray, paper_pct: float | None
) -> dict[str, Any]:
    """A method's summary over a grid; ``ref``: IPO's cost per state."""
    c = np.array([r["cost"] for r in rows])
    return {
        "method": label,
        "mean_cost": float(c.mean()),
        "solver_failures": int(sum(r["solver_failures"] for r in rows)),
        "episode_s_total": float(sum(r["wall_s"] for r in rows)),
        "vs_ipo_pct": _pct(float(c.mean()), float(ref.mean())),
        "mean_state_vs_ipo_pct": float(np.mean(_pct(c, ref))),
        "worst_state_vs_ipo_pct": float(np.max(_pct(c, ref))),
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
    _require_ipo(methods)
    states = GRIDS[scenario].states()
    t0 = time.perf_counter()
    results = grid_runs(scenario, methods, params, delay, n_workers)
    wall = time.perf_counter() - t0
    ref = np.array([r["cost"] for r in results[[m.label for m in methods].index("IPO")]])
    summary, per_state = [], []
    for m, rows in zip(methods, results, strict=True):
        paper_pct = paper.COM_GRID.get(scenario, {}).get(m.paper_key) if delay is None else None
        summary.append(_grid_row(m.label, rows, ref, paper_pct))
        per_state += [
            {"method": m.label, "e0": x0[0], "e_v0": x0[1], "a0": x0[2], **r}
            | {"vs_ipo_pct": _pct(r["cost"], float(ref[k]))}
            for k, (x0, r) in enumerate(zip(states, rows, strict=True))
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
