"""The control loop, once: state read-out, sensor, controller, plant, traffic, log and summary.

Pure COM runs, SUMO runs and both gymnasium environments go through :class:`ControlLoop`; only
the :class:`~sumo_acc.scene.Scene` and the :class:`~sumo_acc.plants.base.Plant` differ. What the
controller sees is an :class:`~sumo_acc.observation.Observation` from the loop's one sensor stage
(:meth:`ControlLoop.observe`, docs/observation.md); the cost always uses the true state.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.model import cost_terms, gap_error
from sumo_acc.observation import EMPTY, Observation
from sumo_acc.params import DEFAULT_V0, ACCParams, validate_state
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.safety import safety_metrics
from sumo_acc.scene import LeadView, Scene, StepEvents
from sumo_acc.sensor import PERFECT, Sensor, SensorConfig

if TYPE_CHECKING:
    import pandas as pd


def acc_state(lead: LeadView, ego: EgoState, p: ACCParams) -> np.ndarray:
    """The ACC state [e [m], e_v [m/s], a [m/s^2]] (docs/formulation.md section 1), formed once."""
    return np.array([gap_error(lead.gap, ego.v, p), lead.v - ego.v, ego.a])


def commands_wanted(controller: Controller, plant: Plant) -> int:
    """How many of the last commands the observation carries (docs/observation.md section 1).

    As many as the controller asks for (its optional ``observation_commands``, default 0) or
    the plant's delay holds unapplied (ceil(delay / dt) for a plant with a ``delay`` [s]),
    whichever is more.
    """
    asked = int(getattr(controller, "observation_commands", 0))
    delay = getattr(plant, "delay", 0.0) or 0.0
    return max(asked, math.ceil(delay / plant.dt - 1e-9))


@dataclass
class StepOutcome:
    """The result of one control step."""

    state: np.ndarray  # ACC state after the step
    row: dict[str, float]  # log row of the step (state before, input, cost terms, signals)
    events: StepEvents


class ControlLoop:
    """One scene and one plant, stepped at ``params.dt``, with the sensor stage ``sensor``.

    ``state`` is the true ACC state; :meth:`observe` is what a controller sees of it.
    """

    def __init__(
        self,
        scene: Scene,
        plant: Plant,
        params: ACCParams | None = None,
        sensor: SensorConfig = PERFECT,
    ) -> None:
        self.scene = scene
        self.plant = plant
        self.params = params or ACCParams()
        self.sensor_config = sensor
        self.sensor = Sensor(sensor, self.params.dt)
        self.k = 0
        self.ego = EgoState(0.0, 0.0, 0.0)
        self.lead: LeadView | None = None
        self.state = np.zeros(3)
        # the driver's set speed [m/s]; NaN: none, the virtual-leader rule (docs/observation.md 4)
        self.v_set = float(getattr(scene, "set_speed", math.nan))
        self.modes = math.isfinite(self.v_set)

    def reset(
        self, x0: Any, v0: float = DEFAULT_V0, seed: int = 0, n_commands: int = 0
    ) -> np.ndarray:
        """Start an episode from ACC state ``x0`` with ego speed ``v0`` [m/s]; return the state.

        ``seed`` seeds the sensor stage; the observations carry the last ``n_commands``.
        """
        x0 = validate_state(x0)
        ego = self.scene.reset(x0, float(v0), self.params)
        self.ego = self.plant.reset(ego)
        self.k = 0
        self.lead = self.scene.observe()
        self.state = acc_state(self.lead, self.ego, self.params)
        self.restart_sensor(self.sensor_config, seed, n_commands)
        return self.state

    def restart_sensor(
        self, config: SensorConfig, seed: int | np.random.Generator, n_commands: int
    ) -> None:
        """Use sensor ``config`` from the current state on (a gymnasium environment's noise)."""
        if config != self.sensor_config or n_commands != self.sensor.m:
            self.sensor_config = config
            self.sensor = Sensor(config, self.params.dt, 1, n_commands)
        self.sensor.reset(self.state, seed)

    def observe(self) -> Observation | None:
        """What the controller sees now, or None when the sample is dropped (docs/observation.md).

        The measurement is ``state`` itself under a perfect sensor.
        """
        lead = self.lead
        assert lead is not None, "reset() first"
        sensor = self.sensor
        x = self.state
        z, arrived = sensor.measure(x)
        if not arrived[0]:
            return None
        v_lead = lead.v if z is x else lead.v + (z[1] - x[1])
        t = self.k * self.params.dt
        commands = sensor.commands[0].copy() if sensor.m else EMPTY  # a snapshot, not the buffer
        leader = bool(lead.vehicle)
        return Observation(z, x, t, self.ego.v, v_lead, lead.a, commands, None, leader, self.v_set)

    def step(self, u: float) -> StepOutcome:
        """Apply command ``u`` [m/s^2] for one step; log the stage cost c(x_k, u_k)."""
        p = self.params
        x = self.state
        lead = self.lead
        assert lead is not None, "reset() first"
        c_e, c_u, c_j = cost_terms(x[0], u, x[2], p)
        row = {
            "t": self.k * p.dt,
            "e": x[0],
            "e_v": x[1],
            "a": x[2],
            "u": u,
            "jerk": (u - x[2]) / p.tau,
            "c_e": c_e,
            "c_u": c_u,
            "c_j": c_j,
            "cost": c_e + c_u + c_j,
            "s_ego": self.ego.s,
            "v_ego": self.ego.v,
            "v_lead": lead.v,
            "a_lead": lead.a,
            "gap": lead.gap,
        }
        if self.modes:  # a set speed: log the leader's presence (docs/observation.md 4)
            row["leader_present"] = float(bool(lead.vehicle))
        self.ego = self.plant.step(u)
        if self.sensor.m:  # the commands the observation carries (none: skip, the env's path)
            self.sensor.sent(u)
        row.update(self.plant.signals())
        events = self.scene.advance(self.ego)
        self.k += 1
        self.lead = self.scene.observe()
        self.state = acc_state(self.lead, self.ego, p)
        return StepOutcome(self.state, row, events)

    def close(self) -> None:
        """Close the scene."""
        self.scene.close()

    def __enter__(self) -> ControlLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass
class EpisodeResult:
    """A finished episode: per-step log and summary.

    The log is kept as its rows and becomes a DataFrame on the first read of ``trajectory``, so
    a run that reports only its summary never imports pandas (the CLI's start-up time).
    """

    rows: list[dict[str, float]]
    summary: dict[str, Any]
    diagnostics: dict[str, Any] = field(default_factory=dict)

    @functools.cached_property
    def trajectory(self) -> pd.DataFrame:
        """The per-step log, one row per control step."""
        import pandas as pd

        return pd.DataFrame(self.rows)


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

    keys = ("cost", "e", "jerk", "gap", "v_ego", "v_lead", "a")
    return summarize_columns({k: column(k) for k in keys}, solve_s, wall_s, steps_planned, dt)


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


# How a hard-constrained controller met its constraint (docs/safety.md section 4): summary
# columns of the controllers that report them, absent for the others.
CONSTRAINT_COLUMNS = ("constraint_active_steps", "infeasible_steps", "slack_max")


def run_episode(
    controller: Controller,
    loop: ControlLoop,
    x0: Any,
    v0: float = DEFAULT_V0,
    n_steps: int | None = None,
    seed: int = 0,
) -> EpisodeResult:
    """Run ``controller`` on ``loop`` from ``x0`` for ``n_steps`` (default: the episode length).

    The controller acts on :meth:`ControlLoop.observe`; on a dropped sample it is not called
    and the last command is held (docs/observation.md section 2). ``seed`` seeds the sensor.
    The episode stops early on a collision or a non-finite command; the summary says which
    (``status`` is ``"ok"``, ``"collision"`` or ``"nonfinite_action"``). A non-finite command is
    reported and never applied.
    """
    n = loop.params.n_steps if n_steps is None else int(n_steps)
    t_start = time.perf_counter()
    controller.reset()
    state = loop.reset(x0, v0, seed, commands_wanted(controller, loop.plant))
    rows: list[dict[str, float]] = []
    solve = np.empty(n)
    solved = 0
    status, detail = "ok", ""
    collision: StepEvents | None = None
    u = float(state[2])  # held on a dropped sample: the steady state's command before t = 0
    modes = loop.modes  # log the ACC mode (docs/observation.md section 4)
    for k in range(n):
        obs = loop.observe()
        if obs is not None:
            t0 = time.perf_counter()
            u = float(controller.act(obs))
            solve[solved] = time.perf_counter() - t0
            solved += 1
        if not math.isfinite(u):
            status, detail = (
                "nonfinite_action",
                f"controller {controller.name} returned {u} at t={k * loop.params.dt:.1f} s",
            )
            break
        out = loop.step(u)
        if modes:
            out.row["acc_mode"] = float(getattr(controller, "acc_mode", math.nan))
        rows.append(out.row)
        state = out.state
        if out.events.collision:
            status, collision = "collision", out.events
            break
    wall = time.perf_counter() - t_start
    summary = summarize(rows, solve[: min(solved, len(rows))], wall, n, loop.params.dt)
    summary["status"] = status
    summary.update(_collision_fields(collision, len(rows) * loop.params.dt, state))
    detail = collision.detail if collision is not None else detail
    if detail:
        summary["detail"] = detail
    diag = controller.diagnostics()
    summary.update(_extras(loop, diag, rows))
    return EpisodeResult(rows, summary, diag)


def _extras(loop: ControlLoop, diag: dict[str, Any], rows: list[dict[str, float]]) -> dict:
    """The summary's sensor, plant, solver, constraint and ACC-mode entries."""
    out: dict[str, Any] = {}
    if not loop.sensor_config.perfect:  # the default's columns stay today's (batch schema)
        out["dropped_samples"] = int(loop.sensor.dropped[0])
    out.update(loop.plant.summary())
    out["solver_failures"] = int(diag.get("solver_failures", 0))
    out.update({k: diag[k] for k in CONSTRAINT_COLUMNS if k in diag})
    if loop.modes:
        out.update(mode_summary(rows, loop.params.dt))
    return out


def mode_summary(rows: list[dict[str, float]], dt: float) -> dict[str, Any]:
    """Mode switches, time in cruise and time without a leader of an episode with modes [s]."""
    mode = np.array([r["acc_mode"] for r in rows])
    leader = np.array([r["leader_present"] for r in rows])
    known = mode[np.isfinite(mode)]  # NaN: a controller without the modes (the virtual leader)
    return {
        "mode_switches": int(np.count_nonzero(np.diff(known) != 0)),
        "cruise_s": float(np.count_nonzero(mode == 0.0) * dt),
        "no_leader_s": float(np.count_nonzero(leader == 0.0) * dt),
    }


def _collision_fields(events: StepEvents | None, t: float, state: np.ndarray) -> dict[str, Any]:
    """``collision``, ``impact_speed`` and, after one, its time [s] and vehicles."""
    if events is None:
        return {"collision": False, "impact_speed": math.nan}
    return {
        "collision": True,
        "impact_speed": max(0.0, -float(state[1])),  # closing speed after the step [m/s]
        "collision_time": t,
        "collision_vehicles": list(events.vehicles),
    }
