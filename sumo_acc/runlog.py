"""The control loop's log and summaries: (N, T) arrays of the steps run, one summary per vehicle.

:class:`RunLog` keeps what :func:`sumo_acc.loop.run_vehicles` records at every step and stacks
it into (N, T) arrays once the episode ends (:class:`Finished`); :func:`vehicle_summary` makes
one vehicle's summary of them (cost, gap-error and jerk statistics, the safety metrics, solve
times, how the episode ended, the ACC modes' :func:`mode_summary`; docs/runner.md section "The
loop"). Nothing here steps a vehicle: the control step is :mod:`sumo_acc.loop`'s.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.model import cost_terms
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import Plant
from sumo_acc.safety import safety_metrics
from sumo_acc.scene import StepEvents

if TYPE_CHECKING:
    from sumo_acc.loop import VehicleLoop

__all__ = [
    "COST_COLUMNS",
    "CONSTRAINT_COLUMNS",
    "ROW_ORDER",
    "STATE_COLUMNS",
    "Finished",
    "RunLog",
    "log_order",
    "mode_summary",
    "summarize",
    "summarize_columns",
    "vehicle_summary",
]

# How a hard-constrained controller met its constraint (docs/safety.md section 4): summary
# columns of the controllers that report them, absent for the others.
CONSTRAINT_COLUMNS = ("constraint_active_steps", "infeasible_steps", "slack_max")
STATE_COLUMNS = ("t", "e", "e_v", "a", "u", "s_ego", "v_ego", "v_lead", "a_lead", "gap")
COST_COLUMNS = ("jerk", "c_e", "c_u", "c_j", "cost")
# the columns of a vehicle's per-step log, in order (plant signals follow)
ROW_ORDER = ("t", "e", "e_v", "a", "u", *COST_COLUMNS, "s_ego", "v_ego", "v_lead", "a_lead", "gap")
_SUMMARY_INPUTS = ("cost", "e", "jerk", "gap", "v_ego", "v_lead", "a")


class RunLog:
    """The per-step log of N vehicles, stacked into (N, T) arrays by :meth:`finish`.

    A step keeps its values as the loop made them (floats for one ego, arrays for N): the loop
    and the scenes build new ones every step, so nothing is copied per step. Each vehicle's row
    of the stacked arrays is contiguous, so its sums add in the order of a one-vehicle log.
    """

    def __init__(self, n: int, plants: Sequence[Plant] = ()) -> None:
        self.n = n
        self._steps: list[tuple[Any, ...]] = []
        self._signals: list[list[dict[str, float]]] = []
        self._modes: list[tuple[float, float]] = []  # (leader present, ACC mode) per step
        # Plants that keep their own signal log (``signal_log``) are read once, at the end;
        # otherwise every plant is asked every step (:meth:`signals`).
        self._plants = list(plants)
        self.polls = not (self._plants and all(hasattr(p, "signal_log") for p in self._plants))

    @property
    def k(self) -> int:
        """Steps logged."""
        return len(self._steps)

    def record(self, loop: VehicleLoop, u: np.ndarray | float, solve: np.ndarray | float) -> None:
        """The step before it is taken: true states, commands, leaders, controller times.

        ``u`` and ``solve`` are arrays of N, or floats for one ego (the one-ego run's step).
        """
        m, lead = loop.motion, loop.leaders
        self._steps.append((loop.state, u, m.s, m.v, lead.v, lead.a, lead.gap, solve))

    def mode(self, loop: VehicleLoop) -> None:
        """The one ego's leader presence and ACC mode at the step (a scene with a set speed)."""
        mode = float(getattr(loop.controllers[0], "acc_mode", math.nan))
        self._modes.append((float(bool(loop.leaders.vehicle)), mode))

    def signals(self, plants: Sequence[Plant]) -> None:
        """The plants' per-step signals of the step just taken (when :attr:`polls`)."""
        self._signals.append([plant.signals() for plant in plants])

    def _stacked(self, values: Sequence[Any], *shape: int) -> np.ndarray:
        """Per-step values as one array of shape (N, steps, *shape), each row contiguous."""
        arr = np.array(values, dtype=float).reshape(len(values), self.n, *shape)
        return np.ascontiguousarray(arr.swapaxes(0, 1))

    def finish(self, params: ACCParams) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """All columns over the steps run (shape (N, steps)) and the controller times [s].

        A controller time is NaN where the controller was not called. Stage costs come from
        :func:`~sumo_acc.model.cost_terms` element by element (the cost does not feed back, so
        it is computed once, after the run).
        """
        k, n = self.k, self.n
        x, u, s, v, v_lead, a_lead, gap, solve = zip(*self._steps, strict=True) if k else [()] * 8
        xs = self._stacked(x, 3)
        t = np.broadcast_to([j * params.dt for j in range(k)], (n, k))
        out = {"t": np.ascontiguousarray(t)}
        out.update(e=xs[..., 0].copy(), e_v=xs[..., 1].copy(), a=xs[..., 2].copy())
        named = {"u": u, "s_ego": s, "v_ego": v, "v_lead": v_lead, "a_lead": a_lead, "gap": gap}
        out.update({c: self._stacked(values) for c, values in named.items()})
        out["jerk"] = (out["u"] - out["a"]) / params.tau
        terms = np.empty((3, n, k))
        for i in range(n):
            # Python floats: the same libm operations as on numpy scalars, element by element
            # (the bits of a one-step cost), at half the cost
            e, u_i, a = (out[c][i].tolist() for c in ("e", "u", "a"))
            steps = list(map(cost_terms, e, u_i, a, itertools.repeat(params, k)))
            terms[:, i] = np.array(steps, dtype=float).reshape(k, 3).T
        out["c_e"], out["c_u"], out["c_j"] = terms
        out["cost"] = terms[0] + terms[1] + terms[2]
        if self._modes:  # docs/observation.md section 4
            leader, mode = zip(*self._modes, strict=True)
            out["leader_present"], out["acc_mode"] = self._stacked(leader), self._stacked(mode)
        out.update(self._signal_columns())
        return out, self._stacked(solve)

    def _signal_columns(self) -> dict[str, np.ndarray]:
        """Each plant signal as (N, steps), NaN where a plant did not report it."""
        cols: dict[str, np.ndarray] = {}
        if not self.polls:  # each plant's own log of the steps since its reset
            for i, plant in enumerate(self._plants):
                for key, values in plant.signal_log().items():  # type: ignore[attr-defined]
                    col = cols.get(key)
                    if col is None:
                        col = cols[key] = np.full((self.n, self.k), math.nan)
                    col[i] = values
            return cols
        same = self._same_names()
        if same is not None:  # the usual log: one array of all values, cut into columns
            values = np.array(
                [[tuple(s.values()) for s in step] for step in self._signals], dtype=float
            ).reshape(self.k, self.n, len(same))
            return {name: np.ascontiguousarray(values[..., c].T) for c, name in enumerate(same)}
        for j, step in enumerate(self._signals):
            for i, signals in enumerate(step):
                for key, value in signals.items():
                    col = cols.get(key)
                    if col is None:
                        col = cols[key] = np.full((self.n, self.k), math.nan)
                    col[i, j] = value
        return cols

    def _same_names(self) -> tuple[str, ...] | None:
        """The signals' names if every plant reported the same ones, in one order, every step."""
        if not self._signals:
            return None
        names = tuple(self._signals[0][0]) if self.n else ()
        return names if all(tuple(s) == names for step in self._signals for s in step) else None


@dataclass
class Finished:
    """How an episode of :func:`run_vehicles` ended, with its log's columns."""

    columns: dict[str, np.ndarray]  # shape (N, steps), see RunLog.finish
    solve: np.ndarray  # controller time per vehicle and step [s] (NaN: not called)
    steps_planned: int
    wall_s: float
    status: str  # "ok", "collision" or "nonfinite_action"
    events: StepEvents | None  # the collision's
    detail: str


def vehicle_summary(loop: VehicleLoop, run: Finished, i: int) -> dict[str, Any]:
    """Vehicle ``i``'s summary: :func:`summarize_columns`, how the episode ended, its controller.

    ``collision`` is True for the vehicles the collision names (a one-ego scene's ego always);
    ``impact_speed`` is the closing speed on the leader after the step [m/s] of the one that ran
    into it, NaN for the others.
    """
    cols, ev = run.columns, run.events
    times = run.solve[i][np.isfinite(run.solve[i])]
    row = {c: cols[c][i] for c in _SUMMARY_INPUTS}
    out = summarize_columns(row, times, run.wall_s, run.steps_planned, loop.params.dt)
    out["status"] = run.status
    vid = loop.vehicles[i]
    hit = ev is not None and (loop.one or vid in ev.vehicles)
    out["collision"] = hit
    collider = ev is not None and (loop.one or bool(ev.vehicles) and ev.vehicles[0] == vid)
    x = loop.state if loop.one else loop.state[i]  # after the step
    out["impact_speed"] = max(0.0, -float(x[1])) if collider else math.nan
    if hit and ev is not None:
        out["collision_time"] = len(cols["t"][i]) * loop.params.dt
        out["collision_vehicles"] = list(ev.vehicles)
    detail = run.detail or (ev.detail if ev is not None else "")
    if detail:
        out["detail"] = detail
    if not loop.sensor_config.perfect:  # the default's columns stay today's (batch schema)
        out["dropped_samples"] = int(loop.sensor.dropped[i])
    if loop.channel.lost.any():
        out["v2v_lost"] = int(loop.channel.lost[i])
    if loop.modes:
        out.update(mode_summary(cols["acc_mode"][i], cols["leader_present"][i], loop.params.dt))
    out.update(loop.plants[i].summary())
    diag = loop.controllers[i].diagnostics()
    out["solver_failures"] = int(diag.get("solver_failures", 0))
    out.update({k: diag[k] for k in CONSTRAINT_COLUMNS if k in diag})
    return out


def mode_summary(mode: np.ndarray, leader: np.ndarray, dt: float) -> dict[str, Any]:
    """Mode switches, time in cruise and time without a leader of an episode with modes [s].

    ``mode`` is the ACC mode per step (NaN: a controller without the modes, which keeps the
    virtual leader), ``leader`` 1.0 where a real leader was in range (docs/observation.md 4).
    """
    known = mode[np.isfinite(mode)]
    return {
        "mode_switches": int(np.count_nonzero(np.diff(known) != 0)),
        "cruise_s": float(np.count_nonzero(mode == 0.0) * dt),
        "no_leader_s": float(np.count_nonzero(leader == 0.0) * dt),
    }


def log_order(columns: Mapping[str, np.ndarray]) -> list[str]:
    """The columns of a vehicle's per-step log in order: :data:`ROW_ORDER`, then the signals."""
    return [*ROW_ORDER, *(c for c in columns if c not in ROW_ORDER)]


def _stats(values: np.ndarray, prefix: str) -> dict[str, float]:
    if values.size == 0:
        return {f"{prefix}_min": math.nan, f"{prefix}_mean": math.nan, f"{prefix}_max": math.nan}
    return {
        f"{prefix}_min": float(values.min()),
        f"{prefix}_mean": float(values.mean()),
        f"{prefix}_max": float(values.max()),
    }


def summarize(
    rows: list[dict[str, float]],
    solve_s: np.ndarray,
    wall_s: float,
    steps_planned: int,
    dt: float = 0.1,
) -> dict[str, Any]:
    """:func:`summarize_columns` of a per-step log kept as rows."""

    def column(key: str) -> np.ndarray:
        return np.array([r[key] for r in rows], dtype=float)

    return summarize_columns(
        {k: column(k) for k in _SUMMARY_INPUTS}, solve_s, wall_s, steps_planned, dt
    )


def summarize_columns(
    columns: Mapping[str, np.ndarray],
    solve_s: np.ndarray,
    wall_s: float,
    steps_planned: int,
    dt: float = 0.1,
) -> dict[str, Any]:
    """Episode cost, gap-error and jerk statistics, safety metrics, solve-time statistics.

    ``columns`` holds one vehicle's per-step ``cost``, ``e``, ``jerk``, ``gap``, ``v_ego``,
    ``v_lead`` and ``a`` (shape (T,)). ``completed`` is True when all ``steps_planned`` steps
    ran; the cost of an episode that stopped early (a collision) sums fewer steps and is not
    comparable with a complete one's.
    """
    steps = len(columns["cost"])
    out: dict[str, Any] = {"cost": float(columns["cost"].sum()) if steps else 0.0}
    out.update(_stats(columns["e"], "e"))
    out.update(_stats(columns["jerk"], "jerk"))
    if steps:
        gap, v_ego, v_lead, a = (columns[c] for c in ("gap", "v_ego", "v_lead", "a"))
        out.update(safety_metrics(gap, v_ego, v_lead, a, dt))
    out["steps"] = steps
    out["steps_planned"] = steps_planned
    # cost sums the steps run: only episodes that completed compare (docs/traffic.md)
    out["completed"] = steps == steps_planned
    out["wall_s"] = wall_s
    if solve_s.size:
        out["solve_s_median"] = float(np.median(solve_s))
        out["solve_s_p99"] = float(np.percentile(solve_s, 99))
        out["solve_s_max"] = float(solve_s.max())
        out["solve_s_total"] = float(solve_s.sum())
    return out
