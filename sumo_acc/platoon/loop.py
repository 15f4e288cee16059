"""The control loop for N controlled vehicles in one scene (docs/platoons.md section 5).

Each vehicle has its own controller and plant; the scene reports each one's leader. Per step
the loop forms the N true ACC states as arrays, passes them through the one sensor stage
(:mod:`sumo_acc.sensor`, with the V2V channel), asks the controllers (a controller that drives
several vehicles and offers ``act_batch`` is called once for all of them), steps the plants
and the scene, and logs into (N, T) arrays. N = 1 behind a point lead is the one-ego loop
(:func:`sumo_acc.loop.run_episode`) to the bit.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import commands_wanted
from sumo_acc.model import gap_error
from sumo_acc.observation import ObservationBatch, V2VMessage
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.platoon.result import PlatoonLog, PlatoonResult, platoon_result
from sumo_acc.platoon.scene import Leaders, Motion, PlatoonScene
from sumo_acc.scene import StepEvents
from sumo_acc.sensor import PERFECT, Sensor, SensorConfig, V2VChannel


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


class PlatoonLoop:
    """N controlled vehicles (``controllers[i]`` and ``plants[i]``) in ``scene``."""

    def __init__(
        self,
        scene: PlatoonScene,
        controllers: Sequence[Controller],
        plants: Sequence[Plant],
        params: ACCParams | None = None,
        sensor: SensorConfig = PERFECT,
    ) -> None:
        n = len(scene.vehicles)
        if not len(controllers) == len(plants) == n:
            raise UserInputError(
                f"the scene has {n} controlled vehicles; got {len(controllers)} controllers "
                f"and {len(plants)} plants"
            )
        self.scene, self.plants = scene, list(plants)
        self.controllers = list(controllers)
        self.groups = controller_groups(self.controllers)
        self.params = params or ACCParams()
        self.sensor_config = sensor
        m = max(commands_wanted(c, p) for c, p in zip(controllers, plants, strict=True))
        self.sensor = Sensor(sensor, self.params.dt, n, m)
        self.channel = V2VChannel(sensor, self.params.dt, n)
        self._plans = [getattr(c, "planned_inputs", None) for c in self.controllers]
        self.k = 0
        self.motion = Motion(np.zeros(n), np.zeros(n), np.zeros(n))
        self.leaders = Leaders(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, dtype=int))
        self.state = np.zeros((n, 3))

    @property
    def n(self) -> int:
        """Number of controlled vehicles."""
        return len(self.plants)

    def reset(self, x0: Any, v0: float, seed: int = 0) -> np.ndarray:
        """Start from ACC states ``x0`` (shape (N, 3), or one (3,) for all), first speed ``v0``."""
        x0 = np.broadcast_to(np.asarray(x0, dtype=float), (self.n, 3))
        if not np.all(np.isfinite(x0)):
            raise UserInputError(f"platoon x0 must be finite, got {x0.tolist()}")
        motion = self.scene.reset(x0, float(v0), self.params)
        egos = [
            plant.reset(EgoState(s, v, a))
            for plant, s, v, a in zip(self.plants, *(m.tolist() for m in motion), strict=True)
        ]
        self.motion = _motion(egos)
        self.k = 0
        self._observe()
        for ctrl, _ in self.groups:
            ctrl.reset()
        self.sensor.reset(self.state, seed)
        self.channel.reset()
        return self.state

    def _observe(self) -> None:
        self.leaders = lead = self.scene.observe()
        m = self.motion
        x = np.empty((self.n, 3))
        x[:, 0] = gap_error(lead.gap, m.v, self.params)
        x[:, 1] = lead.v - m.v
        x[:, 2] = m.a
        self.state = x

    def observe(self) -> tuple[ObservationBatch, np.ndarray]:
        """Every vehicle's observation and a mask of the samples that arrived."""
        x, lead, sensor = self.state, self.leaders, self.sensor
        z, arrived = sensor.measure(x)
        v_lead = lead.v if z is x else lead.v + (z[:, 1] - x[:, 1])
        v2v = tuple(self.channel.receive(lead.sender, sensor.rng))
        cmds = sensor.commands.copy()
        t = self.k * self.params.dt
        return ObservationBatch(z, x, t, self.motion.v, v_lead, lead.a, cmds, v2v), arrived

    def act(self, batch: ObservationBatch, arrived: np.ndarray, solve: np.ndarray) -> np.ndarray:
        """The commands of all vehicles [m/s^2]; each one's controller time into ``solve``."""
        u = self.sensor.last_u.copy()  # held where the sample was dropped
        for ctrl, idx in self.groups:
            live = idx if self.sensor_config.perfect else idx[arrived[idx]]
            t0 = time.perf_counter()
            if live.size > 1:  # one call for all (the group was checked to have act_batch)
                sub = batch if live.size == self.n else batch.take(live)
                u[live] = ctrl.act_batch(sub)  # type: ignore[attr-defined]
            elif live.size == 1:  # act, not act_batch: N = 1 is the one-ego loop to the bit
                u[live[0]] = float(ctrl.act(batch.row(int(live[0]))))
            if live.size:
                solve[live] = (time.perf_counter() - t0) / live.size
        return u

    def step(self, u: np.ndarray) -> StepEvents:
        """Apply the commands ``u`` (shape (N,)) for one step; broadcast, move, observe."""
        x, t = self.state, self.k * self.params.dt
        self.sensor.sent(u)
        messages = [V2VMessage(t, self.scene.lead_accel(), self.scene.lead_accel())]
        for i, (a, ui) in enumerate(zip(x[:, 2].tolist(), u.tolist(), strict=True)):
            plan = self._plans[i]
            messages.append(V2VMessage(t, a, ui) if plan is None else V2VMessage(t, a, ui, plan()))
        self.channel.send(messages)
        plants = self.plants
        self.motion = _motion([p.step(ui) for p, ui in zip(plants, u.tolist(), strict=True)])
        events = self.scene.advance(self.motion)
        self.k += 1
        self._observe()
        return events

    def close(self) -> None:
        """Close the scene."""
        self.scene.close()

    def __enter__(self) -> PlatoonLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _motion(egos: Sequence[EgoState]) -> Motion:
    s, v, a = (np.array(c) for c in zip(*egos, strict=True))
    return Motion(s, v, a)


def run_platoon(
    loop: PlatoonLoop, x0: Any, v0: float, n_steps: int | None = None, seed: int = 0
) -> PlatoonResult:
    """Run every vehicle's controller on ``loop`` for ``n_steps`` (default: the episode).

    Stops early on a collision or a non-finite command, as :func:`sumo_acc.loop.run_episode`
    does. Results: one summary per vehicle, the episode's own, trajectories keyed by vehicle
    (:class:`~sumo_acc.platoon.result.PlatoonResult`).
    """
    n = loop.params.n_steps if n_steps is None else int(n_steps)
    t_start = time.perf_counter()
    loop.reset(x0, v0, seed)
    log = PlatoonLog(loop.n, n)
    solve = np.zeros(loop.n)
    status, events, detail = "ok", None, ""
    for k in range(n):
        batch, arrived = loop.observe()
        solve[:] = math.nan
        u = loop.act(batch, arrived, solve)
        bad = np.flatnonzero(~np.isfinite(u))
        if bad.size:
            i = int(bad[0])
            name = loop.controllers[i].name
            vid = loop.scene.vehicles[i]
            detail = f"controller {name} of {vid} returned {u[i]} at t={k * loop.params.dt:.1f} s"
            status = "nonfinite_action"
            break
        log.record(loop, u, solve)
        out = loop.step(u)
        log.signals(loop.plants)
        if out.collision:
            status, events = "collision", out
            break
    wall = time.perf_counter() - t_start
    return platoon_result(loop, log, n, wall, status, events, detail)
