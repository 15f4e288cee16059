"""The N-vehicle episode's results (docs/platoons.md section 5).

One summary per vehicle (:func:`sumo_acc.runlog.vehicle_summary`, the keys of
:func:`sumo_acc.loop.run_episode`'s), the episode's own summary and trajectories keyed by
vehicle, from the one loop's log (:class:`sumo_acc.runlog.RunLog`, (N, T) arrays).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.loop import VehicleLoop
from sumo_acc.runlog import (
    COST_COLUMNS,
    ROW_ORDER,
    STATE_COLUMNS,
    Finished,
    RunLog,
    log_order,
    vehicle_summary,
)
from sumo_acc.string_stability import string_stability

if TYPE_CHECKING:
    import pandas as pd

PlatoonLog = RunLog  # the log's former name
__all__ = ["COST_COLUMNS", "ROW_ORDER", "STATE_COLUMNS", "PlatoonLog", "PlatoonResult"]


@dataclass
class PlatoonResult:
    """A finished N-vehicle episode.

    ``summaries[vid]``: the vehicle's summary (the one-ego episode's keys); ``summary``: the
    episode's own (status, steps, total cost, string stability for N >= 2); ``columns``: the
    log, each of shape (N, steps), row i = ``vehicles[i]``.
    """

    vehicles: tuple[str, ...]
    columns: dict[str, np.ndarray]
    summaries: dict[str, dict[str, Any]]
    summary: dict[str, Any]
    diagnostics: dict[str, dict[str, Any]] = field(default_factory=dict)

    def trajectory(self, vehicle: str) -> pd.DataFrame:
        """One vehicle's per-step log, the one-ego loop's columns (pandas on first use)."""
        return self.trajectories[vehicle]

    @functools.cached_property
    def trajectories(self) -> dict[str, pd.DataFrame]:
        """Every vehicle's per-step log, keyed by vehicle id."""
        import pandas as pd

        order = log_order(self.columns)
        return {
            vid: pd.DataFrame({c: self.columns[c][i] for c in order})
            for i, vid in enumerate(self.vehicles)
        }


def _episode_summary(cols: dict[str, np.ndarray], n: int, steps: int, wall: float) -> dict:
    out: dict[str, Any] = {
        "vehicles": n,
        "steps": steps,
        "cost": float(cols["cost"].sum()),
        "cost_mean": float(cols["cost"].sum(axis=1).mean()) if n else math.nan,
        "wall_s": wall,
    }
    if n >= 2 and steps >= 2:
        e = np.vstack([np.full(steps, math.nan), cols["e"]])
        v = np.vstack([cols["v_lead"][0], cols["v_ego"]])
        ss = string_stability(cols["t"][0], e, v)
        out["string_ratio_max"] = ss.largest
        out["string_worst_car"] = ss.worst_car
        out["string_stable"] = ss.stable
    return out


def platoon_result(loop: VehicleLoop, run: Finished) -> PlatoonResult:
    """Summaries and trajectories of a finished run (see :class:`PlatoonResult`)."""
    cols, events, vehicles = run.columns, run.events, loop.vehicles
    steps = cols["t"].shape[1]
    summaries = {vid: vehicle_summary(loop, run, i) for i, vid in enumerate(vehicles)}
    diags = {vid: loop.controllers[i].diagnostics() for i, vid in enumerate(vehicles)}
    summary = _episode_summary(cols, len(vehicles), steps, run.wall_s)
    summary.update(status=run.status, steps_planned=run.steps_planned)
    summary["completed"] = steps == run.steps_planned
    summary["collision"] = events is not None
    if events is not None:
        summary["collision_time"] = steps * loop.params.dt
        summary["collision_vehicles"] = list(events.vehicles)
    detail = run.detail or (events.detail if events is not None else "")
    if detail:
        summary["detail"] = detail
    return PlatoonResult(vehicles, cols, summaries, summary, diags)
