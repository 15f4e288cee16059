"""Parameters of the ACC problem (docs/formulation.md section 1, Table I), in SI units.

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
    """Return True if ``value`` is an integer multiple of ``step`` (to rounding).

    False where ``value / step`` overflows (e.g. a delay of 1e308 s on a 10 ms step): no
    finite count of steps makes it.
    """
    ratio = value / step
    if not math.isfinite(ratio):
        return False
    n = round(ratio)
    return abs(value - n * step) <= rel * max(1.0, abs(value))


MAX_EPISODE_STEPS = 1_000_000  # control steps per episode: the per-step log's rows [-]

# Physical ranges of ACCParams: (low, high, unit, why). Wider than any car or ACC, narrow enough
# that no product of them overflows a float (u_max = 1e308 used to raise OverflowError).
PARAM_RANGES: dict[str, tuple[float, float, str, str]] = {
    "t_g": (0.0, 10.0, "s", "ACC time gaps are about 1-3 s"),
    "tau": (1e-3, 10.0, "s", "a powertrain lag, about 0.1-1 s"),
    "dt": (1e-3, 1.0, "s", "the control step, 1 ms to 1 s"),
    "u_max": (0.0, 20.0, "m/s^2", "about 2 g, beyond any tyre's grip"),
    "u_min": (-20.0, 0.0, "m/s^2", "about 2 g, beyond any tyre's grip"),
    "e_nmax": (0.0, 1000.0, "m", "beyond any ACC sensor's range"),
    "alpha": (0.0, 1000.0, "", "a relative cost weight (the paper's are 1/3)"),
    "beta": (0.0, 1000.0, "", "a relative cost weight (the paper's are 1/3)"),
    "gamma": (0.0, 1000.0, "", "a relative cost weight (the paper's are 1/3)"),
    "eps": (0.0, 1.0, "", "the smoothing of |x|, small by design"),
    "d0": (0.0, 100.0, "m", "a standstill distance"),
    "episode_s": (0.0, 86_400.0, "s", "one day"),
}


def _check_ranges(p: object) -> None:
    for name, (lo, hi, unit, why) in PARAM_RANGES.items():
        value = getattr(p, name)
        if not lo <= value <= hi:
            raise UserInputError(
                f"{type(p).__name__}.{name} must be in [{lo:g}, {hi:g}]{' ' + unit if unit else ''}"
                f" ({why}), got {value!r}"
            )


@dataclass(frozen=True)
class ACCParams:
    """The car-following problem of docs/formulation.md sections 1-2 (Table I defaults).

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
        _check_ranges(self)
        if not is_multiple(self.episode_s, self.dt):
            raise UserInputError(
                f"ACCParams.episode_s ({self.episode_s}) must be a multiple of dt ({self.dt})"
            )
        if self.n_steps > MAX_EPISODE_STEPS:
            raise UserInputError(
                f"ACCParams: episode_s / dt = {self.n_steps} steps; at most {MAX_EPISODE_STEPS:,} "
                "(the per-step log keeps one row per step)"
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

    def u_spread_to_action(self, du: float) -> float:
        """An acceleration difference or std ``du`` [m/s^2] in :meth:`action_to_u`'s units."""
        return du * 2.0 / (self.u_max - self.u_min)


@dataclass(frozen=True)
class StateRange:
    """A box of initial states [e, e_v, a] (docs/formulation.md section 3: the training ranges)."""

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
    """A full-factorial grid of initial states (docs/experiments.md section 4.2)."""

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

SINGLE_X0 = (5.0, 5.0, 0.0)  # docs/experiments.md section 4.1 [m, m/s, m/s^2]


DEFAULT_V0 = 20.0  # ego initial speed for COM runs [m/s]; the COM's cost does not depend on it
MAX_SEED = 2**31 - 1  # any seed: SUMO's --seed is a C int
MAX_SPEED = 100.0  # any speed a user gives [m/s] (360 km/h: beyond any road)


def check_speed(v: float, what: str = "v0") -> float:
    """Return ``v`` [m/s] if it is finite and in [0, :data:`MAX_SPEED`], else raise one line."""
    if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v)):
        raise UserInputError(f"{what} must be a finite speed in m/s, got {v!r}")
    if not 0 <= v <= MAX_SPEED:
        raise UserInputError(f"{what} must be in [0, {MAX_SPEED:g}] m/s, got {v:g}")
    return float(v)


# |e|, |e_v|, |a| of any ACC state: beyond a sensor's range, any road speed, 2 g [m, m/s, m/s^2]
STATE_BOUND = (1000.0, 100.0, 20.0)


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
    if np.any(np.abs(arr) > STATE_BOUND):
        raise UserInputError(
            f"{what} = {arr.tolist()} is out of range: need |e| <= {STATE_BOUND[0]:g} m, "
            f"|e_v| <= {STATE_BOUND[1]:g} m/s, |a| <= {STATE_BOUND[2]:g} m/s^2"
        )
    return arr
