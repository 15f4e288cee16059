"""The N-vehicle episode's log and results (docs/platoons.md section 5).

The log is kept as (N, T) arrays (one row per vehicle, contiguous, so a vehicle's sums add in
the one-ego loop's order). The results are one summary per vehicle (the keys of
:func:`sumo_acc.loop.run_episode`'s), the episode's own summary and trajectories keyed by
vehicle; stage costs are computed once at the end with :func:`~sumo_acc.model.cost_terms`,
element by element as the one-ego loop does (the cost does not feed back).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.loop import summarize_columns
from sumo_acc.model import cost_terms
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import Plant
from sumo_acc.scene import StepEvents
from sumo_acc.string_stability import string_stability

if TYPE_CHECKING:
    import pandas as pd

    from sumo_acc.platoon.loop import PlatoonLoop

STATE_COLUMNS = ("t", "e", "e_v", "a", "u", "s_ego", "v_ego", "v_lead", "a_lead", "gap")
COST_COLUMNS = ("jerk", "c_e", "c_u", "c_j", "cost")
# the one-ego loop's row order (sumo_acc.loop.ControlLoop.step)
ROW_ORDER = ("t", "e", "e_v", "a", "u", *COST_COLUMNS, "s_ego", "v_ego", "v_lead", "a_lead", "gap")


class PlatoonLog:
    """Per-step arrays of N vehicles, preallocated for ``steps`` steps."""

    def __init__(self, n: int, steps: int) -> None:
        self.n, self.k = n, 0
        self.columns = {c: np.empty((n, steps)) for c in STATE_COLUMNS}
        self.solve = np.empty((n, steps))
        self.plant_columns: dict[str, np.ndarray] = {}

    def record(self, loop: PlatoonLoop, u: np.ndarray, solve: np.ndarray) -> None:
        """The step before it is taken: true states, commands, leaders, controller times."""
        k, c, x, m, lead = self.k, self.columns, loop.state, loop.motion, loop.leaders
        c["t"][:, k] = k * loop.params.dt
        c["e"][:, k], c["e_v"][:, k], c["a"][:, k] = x[:, 0], x[:, 1], x[:, 2]
        c["u"][:, k] = u
        c["s_ego"][:, k], c["v_ego"][:, k] = m.s, m.v
        c["v_lead"][:, k], c["a_lead"][:, k], c["gap"][:, k] = lead.v, lead.a, lead.gap
        self.solve[:, k] = solve

    def signals(self, plants: Sequence[Plant]) -> None:
        """The plants' per-step signals of the step just taken."""
        k = self.k
        for i, plant in enumerate(plants):
            for key, value in plant.signals().items():
                col = self.plant_columns.get(key)
                if col is None:
                    col = self.plant_columns[key] = np.full(self.columns["t"].shape, math.nan)
                col[i, k] = value
        self.k = k + 1

    def finish(self, params: ACCParams) -> dict[str, np.ndarray]:
        """All columns over the steps run, stage costs included (shape (N, steps))."""
        k = self.k
        out = {c: np.ascontiguousarray(v[:, :k]) for c, v in self.columns.items()}
        e, u, a = out["e"], out["u"], out["a"]
        out["jerk"] = (u - a) / params.tau
        terms = np.empty((3, self.n, k))
        for i in range(self.n):
            for j, (ej, uj, aj) in enumerate(zip(e[i], u[i].tolist(), a[i], strict=True)):
                terms[:, i, j] = cost_terms(ej, uj, aj, params)
        out["c_e"], out["c_u"], out["c_j"] = terms
        out["cost"] = terms[0] + terms[1] + terms[2]
        out.update({c: np.ascontiguousarray(v[:, :k]) for c, v in self.plant_columns.items()})
        return out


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

        order = [*ROW_ORDER, *(c for c in self.columns if c not in ROW_ORDER)]
        return {
            vid: pd.DataFrame({c: self.columns[c][i] for c in order})
            for i, vid in enumerate(self.vehicles)
        }


def _vehicle_summary(
    loop: PlatoonLoop, cols: dict[str, np.ndarray], solve: np.ndarray, i: int, n: int, wall: float
) -> dict[str, Any]:
    row = {c: cols[c][i] for c in ("cost", "e", "jerk", "gap", "v_ego", "v_lead", "a")}
    times = solve[i][np.isfinite(solve[i])]
    out = summarize_columns(row, times, wall, n, loop.params.dt)
    if not loop.sensor_config.perfect:
        out["dropped_samples"] = int(loop.sensor.dropped[i])
    if loop.channel.lost.any():
        out["v2v_lost"] = int(loop.channel.lost[i])
    out.update(loop.plants[i].summary())
    return out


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


def platoon_result(
    loop: PlatoonLoop,
    log: PlatoonLog,
    n_planned: int,
    wall: float,
    status: str,
    events: StepEvents | None,
    detail: str,
) -> PlatoonResult:
    """Summaries and trajectories of a finished run (see :class:`PlatoonResult`)."""
    cols = log.finish(loop.params)
    vehicles = loop.scene.vehicles
    hit = set(events.vehicles) if events is not None else set()
    collider = events.vehicles[0] if events is not None and events.vehicles else None
    summaries, diags = {}, {}
    for i, vid in enumerate(vehicles):
        s = _vehicle_summary(loop, cols, log.solve[:, : log.k], i, n_planned, wall)
        s["status"], s["collision"] = status, vid in hit
        # the closing speed on the leader after the step, for the one that ran into it
        s["impact_speed"] = max(0.0, -float(loop.state[i, 1])) if vid == collider else math.nan
        if detail or events is not None:
            s["detail"] = detail or (events.detail if events is not None else "")
        diags[vid] = loop.controllers[i].diagnostics()
        s["solver_failures"] = int(diags[vid].get("solver_failures", 0))
        summaries[vid] = s
    summary = _episode_summary(cols, len(vehicles), log.k, wall)
    summary.update(status=status, steps_planned=n_planned, completed=log.k == n_planned)
    summary["collision"] = events is not None
    if events is not None:
        summary["collision_time"] = log.k * loop.params.dt
        summary["collision_vehicles"] = list(events.vehicles)
    if detail or events is not None:
        summary["detail"] = detail or (events.detail if events is not None else "")
    return PlatoonResult(vehicles, cols, summaries, summary, diags)
