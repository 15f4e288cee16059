"""The COM as a plant, with an optional transport delay (docs/formulation.md section 1).

The plant adds the standstill rule of ``docs/plants.md`` (section "Standstill") to the COM's
first-order lag: a vehicle never drives backwards, and one held at rest by a braking command has
v = 0 and a = 0. Controllers' prediction models keep the plain COM.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.model import AffineMap, affine_map, affine_step, delay_split, ego_step
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState
from sumo_acc.validation import check_delay_bound

_STOP_BISECTIONS = 52  # halvings of the step to locate the stop time (to float resolution)

State = tuple[float, float, float]


def standstill_step(x: np.ndarray, u: float, p: ACCParams, h: float) -> np.ndarray:
    """Advance the ego [s [m], v [m/s], a [m/s^2]] by ``h`` [s] under the standstill rule.

    The rule (``docs/plants.md``, section "Standstill"): at rest (v = 0) with a command u <= 0 the
    vehicle is held (v = 0, a = 0, s fixed); at rest with u > 0 it starts with the lag from a = 0.
    When the COM's speed would cross zero within the step, the vehicle stops at the crossing
    (located by bisection on the RK4 step length) and the rest of the step follows the same rule.
    """
    if x[1] <= 0.0 and x[2] <= 0.0:
        if u <= 0.0:
            return np.array([x[0], 0.0, 0.0])
        x = np.array([x[0], 0.0, 0.0])  # released: the brake's hold ends, the lag starts at 0
    x1 = ego_step(x, u, p, h=h)
    if x1[1] >= 0.0:
        return x1
    lo, hi = 0.0, h  # v(lo) >= 0 > v(hi)
    for _ in range(_STOP_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if ego_step(x, u, p, h=mid)[1] >= 0.0:
            lo = mid
        else:
            hi = mid
    stop = np.array([ego_step(x, u, p, h=lo)[0], 0.0, 0.0])
    return standstill_step(stop, u, p, h - lo) if u > 0.0 and h - lo > 0.0 else stop


@dataclass(frozen=True)
class COMConfig:
    """The COM plant as a user sets it (docs/formulation.md section 1)."""

    delay: float = field(default=0.0, metadata={"help": "actuation delay", "unit": "s"})

    def __post_init__(self) -> None:
        if not (math.isfinite(self.delay) and self.delay >= 0):
            raise UserInputError(
                f"delay must be a finite number of seconds >= 0, got {self.delay!r}"
            )

    def check(self, params: ACCParams) -> None:
        """The delay is at most the episode."""
        check_delay_bound(self.delay, params)


@functools.lru_cache(maxsize=32)
def _maps(params: ACCParams, h: float) -> AffineMap:
    """The COM's RK4 step of length ``h`` [s] as ``A x + B u`` (computed once per process)."""
    return affine_map(lambda x, u: ego_step(x, u, params, h=h), 3)


def build(params: ACCParams, config: COMConfig) -> COMPlant:
    """The COM plant of ``config``."""
    return COMPlant(params, delay=config.delay)


class COMPlant:
    """First-order-lag ego (the COM) integrated with RK4, with an optional actuation delay.

    The applied input is u(t - delay). A delay that is not a multiple of ``dt`` splits the step
    where the delayed command switches, so any delay >= 0 is exact for a piecewise-constant
    command. Before the episode the vehicle is taken to have been in steady state, i.e. the
    commands it received before t = 0 equal its initial acceleration a0. Every (sub)step follows
    the standstill rule (:func:`standstill_step`).

    The RK4 step of the linear COM is itself linear, so it is evaluated as ``A x + B u`` with
    the matrices taken from :func:`~sumo_acc.model.ego_step` once (equal to the RK4 step to
    rounding, about 1e-16 relative); only a step that starts at rest or ends below zero speed
    takes the standstill rule's path.
    """

    def __init__(self, params: ACCParams | None = None, delay: float = 0.0) -> None:
        self.params = params or ACCParams()
        if not (isinstance(delay, (int, float)) and math.isfinite(delay) and delay >= 0):
            raise UserInputError(f"delay must be a finite number of seconds >= 0, got {delay!r}")
        self.dt = self.params.dt
        self.delay = float(delay)
        self._m, self._r = delay_split(self.delay, self.dt)
        self._full = _maps(self.params, self.dt)
        if self._r:
            self._early_map = _maps(self.params, self._r)
            self._late_map = _maps(self.params, self.dt - self._r)
        self._x = (0.0, 0.0, 0.0)
        self._history: list[float] = []
        self._a0 = 0.0
        self._applied = 0.0
        self._applied_log: list[float] = []  # the applied input of every step since reset

    def _cmd(self, j: int) -> float:
        return self._history[j] if j >= 0 else self._a0

    def reset(self, ego: EgoState) -> EgoState:
        """Start from ``ego``; see the class docstring for the command history before t = 0."""
        self._x = (float(ego.s), float(ego.v), float(ego.a))
        self._history = []
        self._a0 = float(ego.a)
        self._applied = self._a0
        self._applied_log = []
        return ego

    def step(self, u: float) -> EgoState:
        """Advance one control step with command ``u`` [m/s^2]."""
        k = len(self._history)
        u = float(u)
        self._history.append(u)
        if self.delay == 0.0:
            self._applied = u
            self._x = self._advance(self._full, self.dt, self._x, u)
        elif self._r == 0.0:
            self._applied = self._cmd(k - self._m)
            self._x = self._advance(self._full, self.dt, self._x, self._applied)
        else:
            early = self._cmd(k - self._m - 1)
            self._applied = self._cmd(k - self._m)
            x = self._advance(self._early_map, self._r, self._x, early)
            self._x = self._advance(self._late_map, self.dt - self._r, x, self._applied)
        self._applied_log.append(self._applied)
        s, v, a = self._x
        return EgoState(s, v, a)

    def _advance(self, maps: AffineMap, h: float, x: State, u: float) -> State:
        """One (sub)step of length ``h`` [s]: the affine map, or the standstill rule's path."""
        if x[1] > 0.0 or x[2] > 0.0:
            x1 = affine_step(maps, x, u)
            if x1[1] >= 0.0:
                return x1
        s, v, a = standstill_step(np.array(x), u, self.params, h)
        return (float(s), float(v), float(a))

    def signals(self) -> dict[str, float]:
        """The input applied at the end of the last step [m/s^2]."""
        return {"u_applied": self._applied}

    def signal_log(self) -> dict[str, list[float]]:
        """:meth:`signals` of every step since :meth:`reset`, by name [m/s^2].

        The loop's log reads it once per episode instead of every step (docs/runner.md section
        "The loop"); the list is the plant's own, valid until the next :meth:`reset`.
        """
        return {"u_applied": self._applied_log}

    def summary(self) -> dict[str, float]:
        """The COM has no energy model: nothing to report."""
        return {}
