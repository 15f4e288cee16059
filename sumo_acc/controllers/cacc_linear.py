"""The linear CACC: Ploeg's PD law with the predecessor's acceleration fed forward over V2V.

u = k_p e + k_d de/dt + k_ff a_{i-1}(t - theta_c), de/dt = e_v - t_g a, with the predecessor's
acceleration from the V2V message the sensor stage delivers (``obs.v2v``,
docs/observation.md section 3); the static counterpart of Ploeg et al. (2011)
(docs/platoons.md sections 2.3 and 6.2). When no message has arrived or the last one is older
than ``max_age``, the car degrades to the string-stable linear ACC (the registered ``linear``
law with its default gains) and counts the step (``diagnostics()["fallback_steps"]``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sumo_acc.controllers.linear import LinearACCConfig, saturate
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation, V2VMessage
from sumo_acc.params import ACCParams

_AGE_TOL = 1e-9  # [s]: time stamps are multiples of dt computed in floating point


@dataclass(frozen=True)
class LinearCACCConfig:
    """Gains of the linear CACC (docs/platoons.md section 6.2; defaults Ploeg et al. 2011)."""

    k_p: float = field(default=0.2, metadata={"help": "CACC gap-error gain", "unit": "1/s^2"})
    k_d: float = field(default=0.7, metadata={"help": "CACC gap-error-rate gain", "unit": "1/s"})
    k_ff: float = field(
        default=1.0, metadata={"help": "feed-forward gain on the predecessor's accel", "unit": "-"}
    )
    max_age: float = field(
        default=0.5, metadata={"help": "oldest V2V message used before falling back", "unit": "s"}
    )

    def __post_init__(self) -> None:
        for name, lo in (("k_p", 1e-12), ("k_d", 0.0), ("k_ff", 0.0), ("max_age", 0.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not (
                isinstance(value, (int, float)) and math.isfinite(value) and value >= lo
            ):
                raise UserInputError(
                    f"LinearCACCConfig.{name} must be a finite number >= {lo:g}, got {value!r}"
                )

    def feedback(self, t_g: float) -> LinearACCConfig:
        """The feedback part as linear-ACC gains: k_e = k_p, k_v = k_d, k_a = -k_d t_g."""
        return LinearACCConfig(k_e=self.k_p, k_v=self.k_d, k_a=-self.k_d * t_g)


def fresh(msg: V2VMessage | None, t: float, max_age: float) -> bool:
    """Whether ``msg`` exists and was sent at most ``max_age`` [s] before ``t`` [s]."""
    return msg is not None and t - msg.t <= max_age + _AGE_TOL


class LinearCACC:
    """The law of :class:`LinearCACCConfig`, clipped to [u_min, u_max] of ``params``."""

    name = "linear-cacc"

    def __init__(self, params: ACCParams | None = None, config: LinearCACCConfig | None = None):
        self.params = params or ACCParams()
        self.config = config or LinearCACCConfig()
        self._k = self.config.feedback(self.params.t_g).gains
        self._acc = LinearACCConfig().gains
        self.reset()

    def reset(self) -> None:
        """Clear the counters."""
        self.steps = self.saturated = self.fallback_steps = 0

    def act(self, obs: Observation) -> float:
        """U [m/s^2] from the measured [e, e_v, a] and the predecessor's V2V acceleration."""
        x = np.asarray(obs.state, dtype=float)
        msg = obs.v2v
        self.steps += 1
        if fresh(msg, obs.t, self.config.max_age):
            assert msg is not None
            u = float(self._k @ x) + self.config.k_ff * msg.a
        else:
            self.fallback_steps += 1
            u = float(self._acc @ x)
        u, clipped = saturate(u, self.params)
        self.saturated += clipped
        return u

    def diagnostics(self) -> dict[str, Any]:
        """Steps, saturated steps, ACC fallback steps (no fresh message) and the gains."""
        c = self.config
        return {
            "steps": self.steps,
            "saturated": self.saturated,
            "fallback_steps": self.fallback_steps,
            "solver_failures": 0,
            "gains": {"k_p": c.k_p, "k_d": c.k_d, "k_ff": c.k_ff},
        }


def build(params: ACCParams, config: LinearCACCConfig) -> LinearCACC:
    """The linear CACC of ``config``."""
    return LinearCACC(params, config)
