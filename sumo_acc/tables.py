"""The paper's COM tables (PAPER.md sections 4.1 and 4.2), computed in the calling process.

Each table is a list of methods (a label and a :class:`ControllerSpec`); a method whose
controller is not registered (e.g. DRL before an agent exists) is left out with a note. The
paper's figures from :mod:`sumo_acc.paper` are printed beside ours, never used to compute.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc import paper
from sumo_acc.controllers import CONTROLLERS, ControllerSpec, make_controller
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.params import GRIDS, SINGLE_X0, ACCParams

SINGLE_HORIZONS = (2.5, 2.7, 2.8, 3.0, 5.0)  # PAPER.md section 4.1 [s]


@dataclass(frozen=True)
class Method:
    """A row of a comparison table."""

    label: str
    spec: ControllerSpec


def _h_label(h: float) -> str:
    return f"MPC h={h:g} s"


def default_methods(
    horizons: Sequence[float] = (5.0,), agent: Path | None = None, solver: str = "newton"
) -> list[Method]:
    """DRL (when registered), MPC at each horizon, and IPO last (the reference)."""
    methods = []
    if "drl" in CONTROLLERS:
        methods.append(Method("DRL", ControllerSpec("drl", agent=agent)))
    methods += [
        Method(_h_label(h), ControllerSpec("mpc", horizon=h, solver=solver)) for h in horizons
    ]
    methods.append(Method("IPO", ControllerSpec("ipo", solver=solver)))
    return methods


def _pct(cost: float, ref: float) -> float:
    return 100.0 * (cost - ref) / ref


def com_single(
    methods: Sequence[Method] | None = None,
    x0: Sequence[float] = SINGLE_X0,
    params: ACCParams | None = None,
) -> dict[str, Any]:
    """Section 4.1: every method from one initial state, cost vs IPO and wall time."""
    params = params or ACCParams()
    methods = list(methods or default_methods(SINGLE_HORIZONS))
    _require_ipo(methods)
    rows = []
    for m in methods:
        t0 = time.perf_counter()
        ctrl = make_controller(m.spec, params)
        build_s = time.perf_counter() - t0
        res = com_episode(ctrl, x0, params=params)
        s = res.summary
        rows.append(
            {
                "method": m.label,
                "cost": s["cost"],
                "wall_s": s["wall_s"],
                "build_s": build_s,
                "e_min": s["e_min"],
                "e_max": s["e_max"],
                "solver_failures": s["solver_failures"],
                "status": s["status"],
            }
        )
    ref = next(r["cost"] for r in rows if r["method"] == "IPO")
    for r in rows:
        r["vs_ipo_pct"] = _pct(r["cost"], ref)
        ref_row = paper.COM_SINGLE.get(r["method"], {})
        r["paper_vs_ipo_pct"] = ref_row.get("vs_ipo_pct")
        r["paper_wall_s"] = ref_row.get("wall_s")
    return {"x0": list(map(float, x0)), "rows": rows}


def _require_ipo(methods: Sequence[Method]) -> None:
    if not any(m.label == "IPO" for m in methods):
        raise UserInputError("a comparison table needs the IPO reference among its methods")


def com_grid(
    scenario: str,
    methods: Sequence[Method] | None = None,
    params: ACCParams | None = None,
    delay: float | None = None,
) -> dict[str, Any]:
    """Section 4.2 (and 4.3 with ``delay``): averages over a 75-state grid, per-state rows too.

    ``vs_ipo_pct`` compares average episode costs, as the paper does; ``mean_state_vs_ipo_pct``
    averages the per-state increases instead. IPO is always solved on the undelayed COM: it is
    the benchmark of the nominal problem.
    """
    from sumo_acc.plants import PlantSpec

    if scenario not in GRIDS:
        raise UserInputError(f"unknown grid {scenario!r}; choose one of {', '.join(GRIDS)}")
    params = params or ACCParams()
    methods = list(methods or default_methods())
    _require_ipo(methods)
    states = GRIDS[scenario].states()
    per_state: list[dict[str, Any]] = []
    summary = []
    costs: dict[str, np.ndarray] = {}
    for m in methods:
        t0 = time.perf_counter()
        ctrl = make_controller(m.spec, params)
        plant = PlantSpec("com", None if m.label == "IPO" else delay)
        c = np.empty(len(states))
        failures = 0
        for i, x0 in enumerate(states):
            res = com_episode(ctrl, x0, plant, params=params)
            c[i] = res.summary["cost"]
            failures += res.summary["solver_failures"]
            per_state.append(
                {
                    "method": m.label,
                    "e0": x0[0],
                    "e_v0": x0[1],
                    "a0": x0[2],
                    "cost": c[i],
                    "e_min": res.summary["e_min"],
                    "e_max": res.summary["e_max"],
                }
            )
        costs[m.label] = c
        summary.append(
            {
                "method": m.label,
                "mean_cost": float(c.mean()),
                "solver_failures": failures,
                "wall_s": time.perf_counter() - t0,
            }
        )
    ref = costs["IPO"]
    for row in summary:
        c = costs[row["method"]]
        row["vs_ipo_pct"] = _pct(float(c.mean()), float(ref.mean()))
        row["mean_state_vs_ipo_pct"] = float(np.mean(100.0 * (c - ref) / ref))
        row["worst_state_vs_ipo_pct"] = float(np.max(100.0 * (c - ref) / ref))
        paper_key = row["method"]
        row["paper_vs_ipo_pct"] = (
            paper.COM_GRID.get(scenario, {}).get(paper_key) if delay is None else None
        )
    for r in per_state:
        idx = int(np.flatnonzero((states == [r["e0"], r["e_v0"], r["a0"]]).all(axis=1))[0])
        r["vs_ipo_pct"] = _pct(r["cost"], float(ref[idx]))
    return {
        "scenario": scenario,
        "delay": delay,
        "n_states": len(states),
        "rows": summary,
        "per_state": per_state,
    }
