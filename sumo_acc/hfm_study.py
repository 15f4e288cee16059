"""docs/experiments.md section 4.4: the controllers on the HFM behind a constant-speed lead.

A preset over the shipped batch file ``experiments/sec4_4_hfm_speeds.toml`` (its controllers,
x0, plant and speeds are the defaults; ``sumo-acc reproduce`` runs the same file): the speeds,
the MPC horizon and the HFM delay can be changed. Each row also carries the same controller's
cost on the COM from the same x0 (the COM's cost does not depend on v0), so the table shows what
the HFM's modelling errors (delay, mode switches, PI overshoot, power limit) cost.
"""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import pandas as pd

from sumo_acc.batch import presets
from sumo_acc.paths import data_dir

BATCH_FILE = "sec4_4_hfm_speeds.toml"  # in experiments/
V0S = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)  # the file's ego initial speeds [m/s]
_SUMMARY = ("e_min", "e_mean", "e_max", "jerk_min", "jerk_max")
_ENERGY = ("engine_starts", "fuel_energy_J", "battery_energy_J", "status")


@dataclass
class HFMStudy:
    """Rows (one per controller and v0) and the per-step trajectories keyed (controller, v0)."""

    rows: list[dict[str, Any]]
    trajectories: dict[tuple[str, float], pd.DataFrame] = field(default_factory=dict)
    config: dict[str, Any] = field(default_factory=dict)


def study_doc(
    v0s: Sequence[float] | None = None, horizon: float | None = None, delay: float | None = None
) -> dict[str, Any]:
    """The batch file's mapping with the given speeds [m/s], MPC horizon [s] and HFM delay [s]."""
    doc = tomllib.loads((data_dir("experiments") / BATCH_FILE).read_text(encoding="utf-8"))
    doc.pop("quick", None)
    doc["batch"]["trajectories"] = False  # run in this process: each result keeps its log
    if v0s is not None:
        doc["scenarios"][0]["v0"] = [float(v) for v in v0s]
    for table in doc["controllers"]:
        if table["kind"] == "mpc" and horizon is not None:
            table["horizon"] = horizon
    if delay is not None:
        doc["plants"][0]["delay"] = delay
    return doc


def com_doc(doc: dict[str, Any]) -> dict[str, Any]:
    """The COM reference of ``doc``: its controllers from its x0 at one speed, on the COM."""
    ref = copy.deepcopy(doc)
    ref["batch"].update(name=f"{doc['batch']['name']}_com", trajectories=False)
    ref["scenarios"][0]["v0"] = 20.0
    ref["plants"] = [{"kind": "com"}]
    return ref


def _row(run: presets.Run, cost_com: float) -> dict[str, Any]:
    r, case = run.outcome.record, run.episode.case
    assert run.outcome.result is not None
    traj = run.outcome.result.trajectory
    return {
        "controller": run.episode.controller.kind,
        "v0": case.v0,
        "v_lead": case.v0 + case.x0[1],
        "cost": r["cost"],
        "cost_com": cost_com,
        "vs_com_pct": 100.0 * (r["cost"] / cost_com - 1.0),
        **{k: r[k] for k in _SUMMARY},
        "u_max": float(traj["u"].max()),
        "a_max": float(traj["a"].max()),
        **{k: r[k] for k in _ENERGY},
        "wall_s": r["episode_wall_s"],
    }


def run_hfm_speeds(
    v0s: Sequence[float] | None = None, horizon: float | None = None, delay: float | None = None
) -> HFMStudy:
    """Run the section's batch (and its COM reference) in this process; see :func:`study_doc`."""
    doc = study_doc(v0s, horizon, delay)
    com = {r.controller: r.outcome.record["cost"] for r in presets.run(com_doc(doc))}
    runs = sorted(presets.run(doc), key=lambda r: (r.controller, r.episode.index))  # by controller
    rows, trajs = [], {}
    for r in runs:
        rows.append(_row(r, com[r.controller]))
        assert r.outcome.result is not None  # run in this process: the result is kept
        trajs[(rows[-1]["controller"], rows[-1]["v0"])] = r.outcome.result.trajectory
    first = runs[0].episode
    config = {
        "batch_file": f"experiments/{BATCH_FILE}",
        "x0": list(first.case.x0),
        "v0s": sorted({r.episode.case.v0 for r in runs}),
        "delay": delay,
        "controllers": {
            r.episode.controller.kind: dataclasses.asdict(r.episode.controller.config) for r in runs
        },
        "episode_s": first.params.episode_s,
    }
    return HFMStudy(rows, trajs, config)
