"""Baseline: SUMO's own ``ACC`` car-following model as a controller.

SUMO's ``ACC`` model (Milanes & Shladover's ACC, ``carFollowModel="ACC"``) with the ego's vType
``tau`` = t_g and ``minGap`` = d_0 decides the ego's next speed. Each step the controller asks it
through a callable the SUMO scene provides (``vehicle.getFollowSpeed`` for the leader the sensor
sees now) and turns the answer into a command, u = (v_next - v) / dt clipped to [u_min, u_max],
which then goes through the same plant as every other controller (COM, delayed COM, HFM) and is
scored with the same cost. With the ego's vType ``accel`` = u_max the upper clip is SUMO's own
acceleration limit; SUMO alone would brake harder than -u_min when its model asks for it (up to
``emergencyDecel``), here it is bounded like every other controller. So the comparison is
between decision laws on one plant, not between plants. The controller never imports the
traffic package: the scene binds the callable (``sumo_acc.traffic.bind_scene``); without a SUMO
scene it fails with a one-line error.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from sumo_acc.controllers.modes import MODE_CRUISE, MODE_FOLLOW
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams

# () -> (ego speed now [m/s], the car-following model's ego speed one step later [m/s])
FollowSpeed = Callable[[], tuple[float, float]]


@dataclass(frozen=True)
class SumoACCConfig:
    """SUMO's ACC model has no settings of its own here (SUMO's ``ACC`` defaults, see above)."""


def build(params: ACCParams, config: SumoACCConfig) -> SumoBuiltinACC:
    """The SUMO ACC controller."""
    return SumoBuiltinACC(params)


class SumoBuiltinACC:
    """SUMO's ``ACC`` model deciding, the study's plant executing (see the module docstring)."""

    name = "sumo-acc"

    def __init__(self, params: ACCParams | None = None) -> None:
        self.params = params or ACCParams()
        self._follow: FollowSpeed | None = None
        self.reset()

    def bind_follow_speed(self, follow: FollowSpeed) -> None:
        """Attach the scene's car-following model (called by ``sumo_acc.traffic.bind_scene``)."""
        self._follow = follow

    def reset(self) -> None:
        """Clear the counters."""
        self.steps = 0
        self.clipped = 0
        self.acc_mode = MODE_FOLLOW  # leader presence: SUMO's model switches its modes itself

    def act(self, obs: Observation) -> float:
        """The command that makes the ego reach SUMO's ACC speed after one step [m/s^2].

        SUMO's model reads the traffic itself (the scene's callable), not ``obs``; with a set
        speed (the ACC modes, docs/observation.md section 4) that is its desired speed.
        """
        if self._follow is None:
            raise UserInputError(
                "controller 'sumo-acc' is SUMO's own ACC model and needs a SUMO scenario: "
                "use 'sumo-acc sumo --route routes/<file>.rou.xml --controller sumo-acc'"
            )
        p = self.params
        self.acc_mode = MODE_FOLLOW if obs.leader else MODE_CRUISE
        v, v_next = self._follow()
        u = (v_next - v) / p.dt
        self.steps += 1
        if not p.u_min <= u <= p.u_max:
            self.clipped += 1
        return float(np.clip(u, p.u_min, p.u_max))

    def diagnostics(self) -> dict[str, Any]:
        """Steps and how many commands were clipped to the input bounds."""
        return {"steps": self.steps, "clipped": self.clipped, "solver_failures": 0}
