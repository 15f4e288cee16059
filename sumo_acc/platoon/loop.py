"""N controlled vehicles in one platoon scene (docs/platoons.md section 5): the one loop's name.

:class:`PlatoonLoop` is :class:`sumo_acc.loop.VehicleLoop` over a
:class:`~sumo_acc.platoon.scene.PlatoonScene` (arrays, one entry per vehicle); the control step
is the loop's, written once for the one-ego case and N vehicles. :func:`run_platoon` runs an
episode and returns one summary per vehicle, the episode's own and trajectories keyed by
vehicle. N = 1 behind a point lead is the one-ego loop (:func:`sumo_acc.loop.run_episode`) to
the bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import VehicleLoop, controller_groups, run_vehicles
from sumo_acc.observation import ObservationBatch
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import Plant
from sumo_acc.platoon.result import PlatoonResult, platoon_result
from sumo_acc.platoon.scene import PlatoonScene
from sumo_acc.scene import StepEvents
from sumo_acc.sensor import PERFECT, SensorConfig

__all__ = ["PlatoonLoop", "controller_groups", "run_platoon"]


class PlatoonLoop(VehicleLoop):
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
        super().__init__(scene, plants, params, sensor, controllers, one=False)

    def reset(self, x0: Any, v0: float, seed: int = 0, n_commands: int | None = None) -> np.ndarray:
        """Start from ACC states ``x0`` (shape (N, 3), or one (3,) for all), first speed ``v0``.

        Resets the controllers too (an environment's agents are reset with the loop).
        """
        state: np.ndarray = super().reset(x0, v0, seed, n_commands)
        for ctrl, _ in self.groups:
            ctrl.reset()
        return state

    def observe(self) -> tuple[ObservationBatch, np.ndarray]:
        """Every vehicle's observation and a mask of the samples that arrived."""
        return self.observe_batch()

    def step(self, u: np.ndarray) -> StepEvents:
        """Apply the commands ``u`` (shape (N,)) for one step; broadcast, move, observe."""
        return self.advance(u)

    def __enter__(self) -> PlatoonLoop:
        return self


def run_platoon(
    loop: PlatoonLoop, x0: Any, v0: float, n_steps: int | None = None, seed: int = 0
) -> PlatoonResult:
    """Run every vehicle's controller on ``loop`` for ``n_steps`` (default: the episode).

    Stops early on a collision or a non-finite command, as :func:`sumo_acc.loop.run_episode`
    does (:func:`sumo_acc.loop.run_vehicles`). Results: one summary per vehicle, the episode's
    own, trajectories keyed by vehicle (:class:`~sumo_acc.platoon.result.PlatoonResult`).
    """
    return platoon_result(loop, run_vehicles(loop, x0, v0, n_steps, seed))
