"""Seeded lead-acceleration disturbances (docs/mpc.md section "Robust MPC").

An Ornstein-Uhlenbeck lead acceleration: da = -a / T dt + sigma sqrt(2 / T) dW, stationary
with standard deviation ``sigma`` [m/s^2] and autocorrelation exp(-|t| / T) (T the correlation
time [s]). It is sampled exactly at the control steps, a_{k+1} = phi a_k + sigma sqrt(1 - phi^2)
xi_k with phi = exp(-dt / T), held over each step, and started from its stationary law. The
same sampler draws the scenarios of :mod:`sumo_acc.controllers.robust_mpc`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sumo_acc.errors import UserInputError

LEAD_STREAM = 0x1EAD0  # the lead disturbance's own stream of the episode seed


@dataclass(frozen=True)
class OUConfig:
    """An Ornstein-Uhlenbeck lead acceleration (docs/mpc.md section "Robust MPC")."""

    std: float = field(default=0.5, metadata={"help": "stationary std", "unit": "m/s^2"})
    tau: float = field(default=2.0, metadata={"help": "correlation time", "unit": "s"})

    def __post_init__(self) -> None:
        for name, lo in (("std", 0.0), ("tau", 1e-3)):
            v = getattr(self, name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            if not (ok and v >= lo and v <= 100.0):
                raise UserInputError(f"lead OU {name} must be a number in [{lo:g}, 100], got {v!r}")

    def phi(self, dt: float) -> float:
        """The one-step autocorrelation exp(-dt / tau) [-]."""
        return math.exp(-dt / self.tau)


def lead_rng(seed: int) -> np.random.Generator:
    """The lead disturbance's generator for an episode of seed ``seed`` (not the sensor's)."""
    return np.random.default_rng([LEAD_STREAM, int(seed)])


def ou_paths(
    config: OUConfig, n: int, dt: float, rng: np.random.Generator, a0: np.ndarray | None = None
) -> np.ndarray:
    """``len(a0)`` OU paths of ``n`` steps [m/s^2], shape (len(a0), n), path[:, 0] = a0.

    ``a0`` (default: one path drawn from the stationary law) are the accelerations now.
    """
    start = rng.normal(0.0, config.std, 1) if a0 is None else np.asarray(a0, dtype=float)
    return ou_from_noise(config, dt, start, rng.standard_normal((start.size, max(n - 1, 0))))


def ou_from_noise(config: OUConfig, dt: float, a0: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """OU paths from ``a0`` (S,) [m/s^2] driven by standard normal innovations ``xi`` (S, n-1)."""
    phi = config.phi(dt)
    out = np.empty((xi.shape[0], xi.shape[1] + 1))
    out[:, 0] = a0
    kick = config.std * math.sqrt(1.0 - phi * phi)
    for k in range(1, out.shape[1]):
        out[:, k] = phi * out[:, k - 1] + kick * xi[:, k - 1]
    return out


def ou_lead_profile(config: OUConfig, n: int, dt: float, seed: int, v0: float) -> np.ndarray:
    """One lead acceleration per step [m/s^2] for an episode of seed ``seed``.

    The OU path, except that the lead never reverses: from speed ``v0`` [m/s] a step's
    deceleration is cut to what brings it to a stop within the step.
    """
    a = ou_paths(config, n, dt, lead_rng(seed))[0]
    v = float(v0)
    for k in range(n):
        a[k] = max(a[k], -v / dt)
        v += a[k] * dt
    return a
