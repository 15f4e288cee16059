"""The control loop, once: sensor, controllers, plants, traffic, log and summary for N vehicles.

:class:`VehicleLoop` is the one implementation of a control step (docs/runner.md section "The
loop"): the true ACC states of the controlled vehicles, the one sensor stage
(:mod:`sumo_acc.sensor`, with the V2V channel), the controllers (a controller that drives
several vehicles and offers ``act_batch`` is called once for all of them), the plants and the
scene, logged into (N, T) arrays (the log and the summaries: :mod:`sumo_acc.runlog`, whose
names this module re-exports). :func:`run_vehicles` runs an episode of it. Two thin names
configure it: :class:`ControlLoop` (one ego and a :class:`~sumo_acc.scene.Scene`: pure COM
runs, SUMO runs, the gymnasium environments; :func:`run_episode`) and
:class:`~sumo_acc.platoon.PlatoonLoop` (N vehicles and a platoon scene;
:func:`~sumo_acc.platoon.run_platoon`).

The vehicle set has two representations, chosen by the scene, and every step is written once
over both by numpy broadcasting: a one-ego scene reports floats (a
:class:`~sumo_acc.scene.LeadView`, an :class:`~sumo_acc.plants.base.EgoState`; the state has
shape (3,)), a platoon scene arrays (:class:`~sumo_acc.scene.Leaders`,
:class:`~sumo_acc.scene.Motion`; shape (N, 3)). The one-ego form keeps the single-ego step at
plain-float cost (a gymnasium step); the array form makes N cars array work.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sumo_acc import runlog
from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.model import cost_terms, gap_error
from sumo_acc.observation import EMPTY, Observation, ObservationBatch, V2VMessage
from sumo_acc.params import DEFAULT_V0, ACCParams, validate_state
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.runlog import *  # noqa: F403  (the log's names stay importable from here)
from sumo_acc.runlog import Finished, RunLog, log_order, vehicle_summary
from sumo_acc.scene import LeadView, Motion, Scene, StepEvents
from sumo_acc.sensor import PERFECT, Sensor, SensorConfig, V2VChannel

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "DEFAULT_V0",
    "ControlLoop",
    "EpisodeResult",
    "StepOutcome",
    "VehicleLoop",
    "acc_state",
    "commands_wanted",
    "controller_groups",
    "run_episode",
    "run_vehicles",
    *runlog.__all__,
]


def acc_state(lead: Any, ego: Any, p: ACCParams) -> np.ndarray:
    """The ACC states [e [m], e_v [m/s], a [m/s^2]] (docs/formulation.md section 1), formed once.

    ``lead`` and ``ego`` hold floats (one vehicle: shape (3,)) or arrays of shape (N,) (one row
    per vehicle: shape (N, 3), C-ordered like every state the loop hands out).
    """
    x = np.array((gap_error(lead.gap, ego.v, p), lead.v - ego.v, ego.a))
    return x if x.ndim == 1 else np.ascontiguousarray(x.T)


def commands_wanted(controller: Controller, plant: Plant) -> int:
    """How many of the last commands the observation carries (docs/observation.md section 1).

    As many as the controller asks for (its optional ``observation_commands``, default 0) or
    the plant's delay holds unapplied (ceil(delay / dt) for a plant with a ``delay`` [s]),
    whichever is more.
    """
    asked = int(getattr(controller, "observation_commands", 0))
    delay = getattr(plant, "delay", 0.0) or 0.0
    return max(asked, math.ceil(delay / plant.dt - 1e-9))


def controller_groups(controllers: Sequence[Controller]) -> list[tuple[Controller, np.ndarray]]:
    """The distinct controllers and the vehicles each drives (indices), in vehicle order.

    One instance may drive several vehicles only if it offers ``act_batch`` (it then keeps no
    per-vehicle memory); a controller with warm starts or plans needs one instance per vehicle.
    """
    groups: dict[int, tuple[Controller, list[int]]] = {}
    for i, ctrl in enumerate(controllers):
        groups.setdefault(id(ctrl), (ctrl, []))[1].append(i)
    out = []
    for ctrl, idx in groups.values():
        if len(idx) > 1 and not hasattr(ctrl, "act_batch"):
            raise UserInputError(
                f"controller {ctrl.name!r} drives vehicles {idx} but has no act_batch: "
                "give each vehicle its own instance"
            )
        out.append((ctrl, np.array(idx)))
    return out


@dataclass
class StepOutcome:
    """The result of one step of :meth:`ControlLoop.step` (a gymnasium environment's step)."""

    state: np.ndarray  # ACC state after the step
    row: dict[str, float]  # the step's command u and stage cost terms c_e, c_u, c_j, cost
    events: StepEvents


class VehicleLoop:
    """The controlled vehicles of ``scene`` (``plants[i]``, ``controllers[i]``), one sensor stage.

    ``one`` says the scene is a one-ego :class:`~sumo_acc.scene.Scene` (floats) rather than a
    platoon scene (arrays, ``scene.vehicles``). ``state`` is the true ACC state; the
    controllers see :meth:`observe_batch` (:meth:`observe_one` for one ego) of it.
    """

    def __init__(
        self,
        scene: Any,
        plants: Sequence[Plant],
        params: ACCParams | None,
        sensor: SensorConfig,
        controllers: Sequence[Controller],
        one: bool,
    ) -> None:
        self.scene, self.plants, self.one = scene, list(plants), one
        self.vehicles: tuple[str, ...] = ("ego",) if one else tuple(scene.vehicles)
        self.params = params or ACCParams()
        self.bind(controllers)
        self._use_sensor(sensor, max((commands_wanted(c, p) for c, p in self._pairs()), default=0))
        self.k = 0
        self.motion: Any = EgoState(0.0, 0.0, 0.0)
        self.leaders: Any = None
        self.state: np.ndarray = np.zeros(3) if one else np.zeros((self.n, 3))
        # the driver's set speed [m/s] of a one-ego scene; NaN: none, the virtual-leader rule
        # (docs/observation.md section 4)
        self.v_set = float(getattr(scene, "set_speed", math.nan)) if one else math.nan
        self.modes = math.isfinite(self.v_set)

    @property
    def n(self) -> int:
        """Number of controlled vehicles."""
        return len(self.plants)

    def bind(self, controllers: Sequence[Controller]) -> None:
        """Drive the vehicles with ``controllers`` (one per vehicle, or none yet)."""
        self.controllers = list(controllers)
        self.groups = controller_groups(self.controllers)
        self._plans = [getattr(c, "planned_inputs", None) for c in self.controllers]

    def _pairs(self) -> zip[tuple[Controller, Plant]]:
        return zip(self.controllers, self.plants, strict=False)

    def reset(self, x0: Any, v0: float, seed: int = 0, n_commands: int | None = None) -> Any:
        """Start from ACC state(s) ``x0`` with (the first) ego speed ``v0`` [m/s]; the state.

        ``seed`` seeds the sensor stage; the observations carry the last ``n_commands`` (default:
        what the bound controllers and plants want, :func:`commands_wanted`).
        """
        p = self.params
        if self.one:
            self.motion = self.plants[0].reset(self.scene.reset(validate_state(x0), float(v0), p))
        else:
            x0 = np.broadcast_to(np.asarray(x0, dtype=float), (self.n, 3))
            if not np.all(np.isfinite(x0)):
                raise UserInputError(f"platoon x0 must be finite, got {x0.tolist()}")
            motion = self.scene.reset(x0, float(v0), p)
            starts = zip(self.plants, *(c.tolist() for c in motion), strict=True)
            self.motion = _motion([plant.reset(EgoState(s, v, a)) for plant, s, v, a in starts])
        self.k = 0
        self._observe()
        m = self.sensor.m if n_commands is None else n_commands
        self.restart_sensor(self.sensor_config, seed, m)
        self.channel.reset()
        return self.state

    def restart_sensor(
        self, config: SensorConfig, seed: int | np.random.Generator, n_commands: int
    ) -> None:
        """Use sensor ``config`` from the current state on (a gymnasium environment's noise)."""
        if config != self.sensor_config or n_commands != self.sensor.m:
            self._use_sensor(config, n_commands)
        self.sensor.reset(self.state, seed)

    def _use_sensor(self, config: SensorConfig, n_commands: int) -> None:
        self.sensor_config = config
        self.sensor = Sensor(config, self.params.dt, self.n, n_commands)
        self.channel = V2VChannel(config, self.params.dt, self.n)
        self._perfect = config.perfect
        # the commands are recorded only where they are read: the buffer, or a held command
        self._record = bool(n_commands) or not self._perfect

    def _observe(self) -> None:
        self.leaders = lead = self.scene.observe()
        self.state = acc_state(lead, self.motion, self.params)

    def observe_one(self) -> Observation | None:
        """The one ego's observation, or None when the sample is dropped (docs/observation.md).

        The measurement is ``state`` itself under a perfect sensor.
        """
        lead, x, sensor = self.leaders, self.state, self.sensor
        if self._perfect:  # the measurement is the state, every sample arrives
            z = x
        else:
            z, arrived = sensor.measure(x)
            if not arrived[0]:
                return None
        v_lead = lead.v if z is x else lead.v + (z[1] - x[1])
        commands = sensor.commands[0].copy() if sensor.m else EMPTY  # a snapshot, not the buffer
        t, leader = self.k * self.params.dt, bool(lead.vehicle)
        return Observation(
            z, x, t, self.motion.v, v_lead, lead.a, commands, None, leader, self.v_set
        )

    def observe_batch(self) -> tuple[ObservationBatch, np.ndarray]:
        """Every vehicle's observation (a platoon scene) and a mask of the samples that arrived."""
        x, lead, sensor = self.state, self.leaders, self.sensor
        z, arrived = sensor.measure(x)
        v_lead = lead.v if z is x else lead.v + (z[:, 1] - x[:, 1])
        v2v = tuple(self.channel.receive(lead.sender, sensor.rng))
        t = self.k * self.params.dt
        batch = ObservationBatch(
            z, x, t, self.motion.v, v_lead, lead.a, sensor.commands.copy(), v2v
        )
        return batch, arrived

    def act(self, solve: np.ndarray) -> np.ndarray:
        """Observe, then every vehicle's command [m/s^2]; each one's controller time in ``solve``.

        A vehicle whose sample was dropped holds its last command (docs/observation.md 2).
        """
        u = self.sensor.last_u.copy()
        if self.one:
            obs = self.observe_one()
            if obs is not None:
                t0 = time.perf_counter()
                u[0] = float(self.controllers[0].act(obs))
                solve[0] = time.perf_counter() - t0
            return u
        batch, arrived = self.observe_batch()
        for ctrl, idx in self.groups:
            live = idx if self._perfect else idx[arrived[idx]]
            t0 = time.perf_counter()
            if live.size > 1:  # one call for all (the group was checked to have act_batch)
                sub = batch if live.size == self.n else batch.take(live)
                u[live] = ctrl.act_batch(sub)  # type: ignore[attr-defined]
            elif live.size == 1:  # act, not act_batch: a vehicle alone acts as the one ego
                u[live[0]] = float(ctrl.act(batch.row(int(live[0]))))
            if live.size:
                solve[live] = (time.perf_counter() - t0) / live.size
        return u

    def act_one(self) -> tuple[float, float]:
        """The one ego's :meth:`act`: its command [m/s^2] and controller time [s] (NaN: held).

        Plain floats: the one-ego run's step (:func:`run_vehicles`) builds no per-step arrays.
        """
        obs = self.observe_one()
        if obs is None:  # a dropped sample: the last command is held (docs/observation.md 2)
            return float(self.sensor.last_u[0]), math.nan
        t0 = time.perf_counter()
        u = float(self.controllers[0].act(obs))
        return u, time.perf_counter() - t0

    def advance_one(self, u: float) -> StepEvents:
        """The one ego's :meth:`advance` with its command ``u`` [m/s^2]."""
        if self._record:
            self.sensor.sent(u)
        self.motion = ego = self.plants[0].step(u)
        events: StepEvents = self.scene.advance(ego)
        self.k += 1
        self._observe()
        return events

    def advance(self, u: Sequence[float] | np.ndarray) -> StepEvents:
        """Apply the commands ``u`` (one per vehicle) [m/s^2] for one step: send, move, observe."""
        us = u.tolist() if isinstance(u, np.ndarray) else u
        if self._record:
            self.sensor.sent(np.asarray(u, dtype=float))
        if not self.one:  # a one-ego scene's lead sends nothing (docs/observation.md 3)
            self._broadcast(us)
        egos = [plant.step(ui) for plant, ui in zip(self.plants, us, strict=True)]
        self.motion = egos[0] if self.one else _motion(egos)
        events: StepEvents = self.scene.advance(self.motion)
        self.k += 1
        self._observe()
        return events

    def _broadcast(self, us: Sequence[float]) -> None:
        t, lead_a = self.k * self.params.dt, self.scene.lead_accel()
        messages = [V2VMessage(t, lead_a, lead_a)]
        for a, ui, plan in zip(self.state[:, 2].tolist(), us, self._plans, strict=True):
            messages.append(V2VMessage(t, a, ui) if plan is None else V2VMessage(t, a, ui, plan()))
        self.channel.send(messages)

    def close(self) -> None:
        """Close the scene."""
        self.scene.close()

    def __enter__(self) -> VehicleLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _motion(egos: Sequence[EgoState]) -> Motion:
    s, v, a = (np.array(c) for c in zip(*egos, strict=True))
    return Motion(s, v, a)


class ControlLoop(VehicleLoop):
    """One ego in a one-ego ``scene`` on ``plant``: the :class:`VehicleLoop` with N = 1.

    The gymnasium environments step it themselves (:meth:`step`); :func:`run_episode` runs a
    controller on it.
    """

    def __init__(
        self,
        scene: Scene,
        plant: Plant,
        params: ACCParams | None = None,
        sensor: SensorConfig = PERFECT,
    ) -> None:
        super().__init__(scene, [plant], params, sensor, (), one=True)

    @property
    def plant(self) -> Plant:
        """The ego's plant."""
        return self.plants[0]

    @property
    def ego(self) -> EgoState:
        """The ego's motion now."""
        ego: EgoState = self.motion
        return ego

    @property
    def lead(self) -> LeadView | None:
        """What the ego's sensor reports about its leader now (None before ``reset``)."""
        lead: LeadView | None = self.leaders
        return lead

    def reset(  # type: ignore[override]
        self, x0: Any, v0: float = DEFAULT_V0, seed: int = 0, n_commands: int = 0
    ) -> np.ndarray:
        """Start an episode from ACC state ``x0`` with ego speed ``v0`` [m/s]; return the state."""
        state: np.ndarray = super().reset(x0, v0, seed, n_commands)
        return state

    def observe(self) -> Observation | None:
        """What the controller sees now (:meth:`VehicleLoop.observe_one`)."""
        return self.observe_one()

    def step(self, u: float) -> StepOutcome:
        """Apply command ``u`` [m/s^2] for one step; the stage cost c(x_k, u_k) with it."""
        x = self.state
        c_e, c_u, c_j = cost_terms(x[0], u, x[2], self.params)
        row = {"u": u, "c_e": c_e, "c_u": c_u, "c_j": c_j, "cost": c_e + c_u + c_j}
        events = self.advance((u,))
        return StepOutcome(self.state, row, events)

    def __enter__(self) -> ControlLoop:
        return self


def run_vehicles(
    loop: VehicleLoop, x0: Any, v0: float, n_steps: int | None = None, seed: int = 0
) -> Finished:
    """Run the bound controllers on ``loop`` for ``n_steps`` (default: the episode length).

    Stops early on a collision or a non-finite command; a non-finite command is reported and
    never applied. ``seed`` seeds the sensor stage.
    """
    n = loop.params.n_steps if n_steps is None else int(n_steps)
    t_start = time.perf_counter()
    loop.reset(x0, v0, seed, max((commands_wanted(c, p) for c, p in loop._pairs()), default=0))
    log = RunLog(loop.n, loop.plants)
    run = _run_one if loop.one else _run_many
    status, events, detail = run(loop, log, n)
    wall = time.perf_counter() - t_start
    cols, times = log.finish(loop.params)
    return Finished(cols, times, n, wall, status, events, detail)


def _nonfinite(loop: VehicleLoop, i: int, u: float, k: int) -> str:
    """The run's detail when vehicle ``i``'s controller returned ``u`` at step ``k``."""
    whose = "" if loop.one else f" of {loop.vehicles[i]}"
    name = loop.controllers[i].name
    return f"controller {name}{whose} returned {u} at t={k * loop.params.dt:.1f} s"


def _run_one(loop: VehicleLoop, log: RunLog, n: int) -> tuple[str, StepEvents | None, str]:
    """:func:`run_vehicles`' steps for one ego, in plain floats: the status, events, detail.

    The same steps as :func:`_run_many` (the same floats logged), without the per-step arrays
    of N commands and controller times.
    """
    act, advance, record, mode = loop.act_one, loop.advance_one, log.record, loop.modes
    polls = log.polls
    for k in range(n):
        u, solve = act()
        if not math.isfinite(u):
            return "nonfinite_action", None, _nonfinite(loop, 0, u, k)
        record(loop, u, solve)
        if mode:
            log.mode(loop)
        out = advance(u)
        if polls:
            log.signals(loop.plants)
        if out.collision:
            return "collision", out, ""
    return "ok", None, ""


def _run_many(loop: VehicleLoop, log: RunLog, n: int) -> tuple[str, StepEvents | None, str]:
    """:func:`run_vehicles`' steps for N vehicles (a platoon scene): the status, events, detail."""
    status, events, detail = "ok", None, ""
    unsolved = np.full(loop.n, math.nan)
    for k in range(n):
        solve = unsolved.copy()  # a new array per step: the log keeps it
        u = loop.act(solve)
        us = u.tolist()
        if not all(map(math.isfinite, us)):
            i = next(i for i, ui in enumerate(us) if not math.isfinite(ui))
            status, detail = "nonfinite_action", _nonfinite(loop, i, us[i], k)
            break
        log.record(loop, u, solve)
        if loop.modes:
            log.mode(loop)
        out = loop.advance(us)
        if log.polls:
            log.signals(loop.plants)
        if out.collision:
            status, events = "collision", out
            break
    return status, events, detail


@dataclass
class EpisodeResult:
    """A finished one-ego episode: per-step log and summary.

    The log is kept as its columns (``log``: name -> values per step, in the log's order,
    :func:`~sumo_acc.runlog.log_order`); ``rows`` (one dict per step) and ``trajectory`` (a
    DataFrame, so a run that reports only its summary never imports pandas: the CLI's start-up
    time) are built on first read. Once built, the rows are the log: a scene's runner may add
    its own columns to them (SUMO's vehicle ids, highway-env's leader), and
    :meth:`log_columns` then reads them.
    """

    log: dict[str, Any]
    summary: dict[str, Any]
    diagnostics: dict[str, Any] = field(default_factory=dict)

    @functools.cached_property
    def rows(self) -> list[dict[str, float]]:
        """The per-step log, one dict per control step (column -> float)."""
        values = (self.log[c].tolist() for c in self.log)
        return [dict(zip(self.log, r, strict=True)) for r in zip(*values, strict=True)]

    def log_columns(self) -> dict[str, Any]:
        """The per-step log by column: ``log``, or the rows' columns once they were built.

        A column some rows lack is None there (as in a DataFrame of the rows).
        """
        if "rows" not in self.__dict__:  # never read, so never added to
            return self.log
        names = dict.fromkeys(k for row in self.rows for k in row)
        return {k: [row.get(k) for row in self.rows] for k in names}

    @functools.cached_property
    def trajectory(self) -> pd.DataFrame:
        """The per-step log, one row per control step."""
        import pandas as pd

        return pd.DataFrame(self.rows)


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
    controller.reset()
    loop.bind([controller])
    run = run_vehicles(loop, x0, v0, n_steps, seed)
    log = {c: run.columns[c][0] for c in log_order(run.columns)}
    summary = vehicle_summary(loop, run, 0)
    return EpisodeResult(log, summary, controller.diagnostics())
