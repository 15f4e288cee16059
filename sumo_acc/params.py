"""Parameters of the ACC car-following problem (PAPER.md section 1, Table I), in SI units.

All parameter sets are frozen dataclasses validated at construction, so an invalid value fails
where it is made, with a message naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from sumo_acc.errors import UserInputError


def _check_positive(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise UserInputError(
                f"{type(obj).__name__}.{name} must be a positive finite number, got {value!r}"
            )


def _check_finite(obj: object, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise UserInputError(
                f"{type(obj).__name__}.{name} must be a finite number, got {value!r}"
            )


def is_multiple(value: float, step: float, rel: float = 1e-9) -> bool:
    """Return True if ``value`` is an integer multiple of ``step`` (to rounding)."""
    n = round(value / step)
    return abs(value - n * step) <= rel * max(1.0, abs(value))


@dataclass(frozen=True)
class ACCParams:
    """The car-following problem of PAPER.md sections 1-2 (Table I defaults).

    The paper gives no standstill distance d_0; 2.5 m (SUMO's default ``minGap``) is used so that
    a SUMO scenario and the COM describe the same gap (see ``sumo_acc.traffic``).
    """

    t_g: float = 1.0  # time gap [s]
    tau: float = 0.1  # COM powertrain time constant [s]
    dt: float = 0.1  # control step [s]
    u_max: float = 2.0  # [m/s^2]
    u_min: float = -3.0  # [m/s^2]
    e_nmax: float = 15.0  # nominal max gap error [m]
    alpha: float = 1.0 / 3.0  # weight of the gap-error term [-]
    beta: float = 1.0 / 3.0  # weight of the input term [-]
    gamma: float = 1.0 / 3.0  # weight of the jerk term [-]
    eps: float = 1e-8  # smoothing of the absolute values [-]
    d0: float = 2.5  # standstill distance [m]
    episode_s: float = 20.0  # test/training episode length [s]

    def __post_init__(self) -> None:
        _check_positive(self, "t_g", "tau", "dt", "e_nmax", "eps", "episode_s")
        _check_finite(self, "u_max", "u_min", "alpha", "beta", "gamma", "d0")
        if self.u_min >= self.u_max:
            raise UserInputError(
                f"ACCParams: u_min ({self.u_min}) must be below u_max ({self.u_max})"
            )
        if self.u_min >= 0 or self.u_max <= 0:
            raise UserInputError(
                f"ACCParams: need u_min < 0 < u_max, got [{self.u_min}, {self.u_max}]"
            )
        for name in ("alpha", "beta", "gamma", "d0"):
            if getattr(self, name) < 0:
                raise UserInputError(f"ACCParams.{name} must be >= 0, got {getattr(self, name)}")
        if not is_multiple(self.episode_s, self.dt):
            raise UserInputError(
                f"ACCParams.episode_s ({self.episode_s}) must be a multiple of dt ({self.dt})"
            )

    @property
    def n_steps(self) -> int:
        """Control steps in one episode [-]."""
        return round(self.episode_s / self.dt)

    @property
    def j_max(self) -> float:
        """Jerk normaliser (u_max - u_min) / dt of the cost [m/s^3]."""
        return (self.u_max - self.u_min) / self.dt

    def steps(self, seconds: float, what: str = "horizon") -> int:
        """Convert a duration to a whole number of control steps, or raise a clear error."""
        if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and seconds > 0):
            raise UserInputError(f"{what} must be a positive number of seconds, got {seconds!r}")
        if not is_multiple(seconds, self.dt):
            raise UserInputError(
                f"{what} ({seconds} s) must be a positive multiple of dt ({self.dt} s)"
            )
        return round(seconds / self.dt)

    def action_to_u(self, action: float) -> float:
        """Map a normalised action in [-1, 1] linearly onto [u_min, u_max] [m/s^2]."""
        return self.u_min + (float(action) + 1.0) * 0.5 * (self.u_max - self.u_min)

    def u_to_action(self, u: float) -> float:
        """Inverse of :meth:`action_to_u`."""
        return 2.0 * (float(u) - self.u_min) / (self.u_max - self.u_min) - 1.0


@dataclass(frozen=True)
class StateRange:
    """A box of initial states [e, e_v, a] (PAPER.md section 3: the training ranges)."""

    e: tuple[float, float] = (-5.0, 5.0)  # [m]
    e_v: tuple[float, float] = (-5.0, 5.0)  # [m/s]
    a: tuple[float, float] = (-3.0, 2.0)  # [m/s^2]

    def __post_init__(self) -> None:
        for f in fields(self):
            lo, hi = getattr(self, f.name)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise UserInputError(
                    f"StateRange.{f.name} must be a finite [low, high], got {(lo, hi)}"
                )

    @property
    def low(self) -> np.ndarray:
        """Lower corner [e, e_v, a]."""
        return np.array([self.e[0], self.e_v[0], self.a[0]])

    @property
    def high(self) -> np.ndarray:
        """Upper corner [e, e_v, a]."""
        return np.array([self.e[1], self.e_v[1], self.a[1]])

    def sample(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Draw initial states uniformly from the box."""
        size = (3,) if n is None else (n, 3)
        return rng.uniform(self.low, self.high, size=size)


TRAINING_RANGE = StateRange()


@dataclass(frozen=True)
class Grid:
    """A full-factorial grid of initial states (PAPER.md section 4.2)."""

    name: str
    e: tuple[float, ...]
    e_v: tuple[float, ...] = (-5.0, -2.5, 0.0, 2.5, 5.0)
    a: tuple[float, ...] = (-3.0, 0.0, 2.0)
    note: str = field(default="", compare=False)

    def states(self) -> np.ndarray:
        """All initial states, e slowest, a fastest: shape (n, 3)."""
        return np.array([[e, ev, a] for e in self.e for ev in self.e_v for a in self.a])


GRIDS = {
    "normal": Grid("normal", e=(-5.0, -2.5, 0.0, 2.5, 5.0), note="normal car following"),
    "cutin": Grid("cutin", e=(-20.0, -17.5, -15.0, -12.5, -10.0), note="cut-in (outside training)"),
}

SINGLE_X0 = (5.0, 5.0, 0.0)  # PAPER.md section 4.1 [m, m/s, m/s^2]


def validate_state(x0: object, what: str = "x0") -> np.ndarray:
    """Return ``x0`` as a float array [e, e_v, a], or raise a one-line error."""
    try:
        arr = np.asarray(x0, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise UserInputError(f"{what} must be three numbers [e, e_v, a], got {x0!r}") from None
    if arr.shape != (3,):
        raise UserInputError(f"{what} must have 3 values [e, e_v, a], got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise UserInputError(f"{what} must be finite, got {arr.tolist()}")
    return arr
