"""A classic linear constant-time-gap ACC: u = k_e e + k_v e_v + k_a a, saturated.

The feedback law, its default gains and their sources are in docs/platoons.md section 3; its
string stability (the transfer function from predecessor to follower speed) is computed by
:mod:`sumo_acc.string_stability` (docs/platoons.md section 2). The law is static and memoryless,
so the controller keeps only counters between steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sumo_acc.controllers.modes import ModeSwitch, modes_on
from sumo_acc.errors import UserInputError
from sumo_acc.model import affine_map, com_step
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams


def saturate(u: float, params: ACCParams) -> tuple[float, bool]:
    """``u`` clipped to [u_min, u_max] [m/s^2], and whether it was clipped."""
    if u > params.u_max or u < params.u_min:
        return min(max(u, params.u_min), params.u_max), True
    return u, False


@dataclass(frozen=True)
class LinearACCConfig:
    """Gains of the linear ACC law (docs/platoons.md section 3, with sources).

    The defaults are Rajamani's constant time-gap design (Vehicle Dynamics and Control) for the
    study's time gap t_g = 1 s with convergence rate lambda = 0.1 1/s (Plexe's ``accLambda``):
    k_e = lambda / t_g, k_v = 1 / t_g, k_a = 0. For another time gap use :meth:`rajamani`.
    """

    k_e: float = field(default=0.1, metadata={"help": "gap-error gain", "unit": "1/s^2"})
    k_v: float = field(default=1.0, metadata={"help": "relative-speed gain", "unit": "1/s"})
    k_a: float = field(default=0.0, metadata={"help": "own-acceleration gain", "unit": "-"})

    def __post_init__(self) -> None:
        for name in ("k_e", "k_v", "k_a"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (
                isinstance(value, (int, float)) and math.isfinite(value)
            ):
                raise UserInputError(
                    f"LinearACCConfig.{name} must be a finite number, got {value!r}"
                )
        # k_e > 0 makes e = 0 the only equilibrium; k_a < 1 keeps the lag's damping positive
        # (the s^2 coefficient 1 - k_a of docs/platoons.md section 3).
        if self.k_e <= 0:
            raise UserInputError(f"LinearACCConfig.k_e must be > 0 [1/s^2], got {self.k_e}")
        if self.k_v < 0:
            raise UserInputError(f"LinearACCConfig.k_v must be >= 0 [1/s], got {self.k_v}")
        if self.k_a >= 1:
            raise UserInputError(f"LinearACCConfig.k_a must be < 1 [-], got {self.k_a}")

    @classmethod
    def rajamani(cls, t_g: float, lam: float = 0.1) -> LinearACCConfig:
        """Rajamani's design for time gap ``t_g`` [s] and convergence rate ``lam`` [1/s]."""
        if not (math.isfinite(t_g) and t_g > 0 and math.isfinite(lam) and lam > 0):
            raise UserInputError(f"rajamani: need t_g > 0 and lam > 0, got {t_g!r}, {lam!r}")
        return cls(k_e=lam / t_g, k_v=1.0 / t_g, k_a=0.0)

    @classmethod
    def milanes_shladover(cls) -> LinearACCConfig:
        """The gap-control gains of Milanes and Shladover (2014), SUMO's ``ACC`` defaults."""
        return cls(k_e=0.23, k_v=0.07, k_a=0.0)

    @property
    def gains(self) -> np.ndarray:
        """The row K with u = K [e, e_v, a] before saturation."""
        return np.array([self.k_e, self.k_v, self.k_a])


class LinearACC:
    """The linear law of :class:`LinearACCConfig`, clipped to [u_min, u_max] of ``params``.

    With a set speed in the observation it runs the ACC modes (docs/observation.md section 4):
    the cruise law without a leader, the lower of the follow and cruise commands with one.
    """

    name = "linear"

    def __init__(self, params: ACCParams | None = None, config: LinearACCConfig | None = None):
        self.params = params or ACCParams()
        self.config = config or LinearACCConfig()
        self._k = tuple(float(k) for k in self.config.gains)
        self.modes = ModeSwitch(self.params)
        self.reset()

    def reset(self) -> None:
        """Clear the counters."""
        self.steps = 0
        self.saturated = 0
        self.modes.reset()

    @property
    def acc_mode(self) -> float:
        """The law applied at the last step (docs/observation.md section 4; NaN: none yet)."""
        return self.modes.mode

    def act(self, obs: Observation) -> float:
        """Return u [m/s^2] for the measured state [e [m], e_v [m/s], a [m/s^2]]."""
        state = obs.state
        k_e, k_v, k_a = self._k
        u = k_e * float(state[0]) + k_v * float(state[1]) + k_a * float(state[2])
        self.steps += 1
        u, clipped = saturate(u, self.params)
        self.saturated += clipped
        if modes_on(obs):
            return self.modes.select(obs, u if obs.leader else None, self.modes.cruise(obs))
        return u

    def diagnostics(self) -> dict[str, Any]:
        """Steps, how many of them saturated the input, and the gains used."""
        c = self.config
        return {
            "steps": self.steps,
            "saturated": self.saturated,
            "solver_failures": 0,
            "gains": {"k_e": c.k_e, "k_v": c.k_v, "k_a": c.k_a},
            **self.modes.diagnostics(),
        }


def closed_loop_matrix(config: LinearACCConfig, params: ACCParams) -> np.ndarray:
    """The COM's discrete closed loop x_{k+1} = (A + B K) x_k without saturation.

    A and B are the COM's own step (RK4 with zero-order hold, docs/formulation.md section 1)
    taken through :func:`~sumo_acc.model.affine_map`; the lead drives at constant speed.
    """
    a, b = affine_map(lambda x, u: com_step(x, u, params), 3)
    return np.array(a) + np.outer(np.array(b), config.gains)
