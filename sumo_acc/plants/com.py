"""The COM as a plant, optionally with a transport delay of the command (PAPER.md section 4.3)."""

from __future__ import annotations

import math

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.model import ego_step
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState


class COMPlant:
    """First-order-lag ego (the COM) integrated with RK4, with an optional actuation delay.

    The applied input is u(t - delay). A delay that is not a multiple of ``dt`` splits the step
    where the delayed command switches, so any delay >= 0 is exact for a piecewise-constant
    command. Before the episode the vehicle is taken to have been in steady state, i.e. the
    commands it received before t = 0 equal its initial acceleration a0.
    """

    def __init__(self, params: ACCParams | None = None, delay: float = 0.0) -> None:
        self.params = params or ACCParams()
        if not (isinstance(delay, (int, float)) and math.isfinite(delay) and delay >= 0):
            raise UserInputError(f"delay must be a finite number of seconds >= 0, got {delay!r}")
        self.dt = self.params.dt
        self.delay = float(delay)
        m = math.floor(self.delay / self.dt + 1e-9)
        rest = self.delay - m * self.dt
        self._m = m
        self._r = 0.0 if rest < 1e-9 else rest
        self._x = np.zeros(3)
        self._history: list[float] = []
        self._a0 = 0.0
        self._applied = 0.0

    def _cmd(self, j: int) -> float:
        return self._history[j] if j >= 0 else self._a0

    def reset(self, ego: EgoState) -> EgoState:
        """Start from ``ego``; see the class docstring for the command history before t = 0."""
        self._x = np.array([ego.s, ego.v, ego.a], dtype=float)
        self._history = []
        self._a0 = float(ego.a)
        self._applied = self._a0
        return ego

    def step(self, u: float) -> EgoState:
        """Advance one control step with command ``u`` [m/s^2]."""
        k = len(self._history)
        self._history.append(float(u))
        p = self.params
        if self.delay == 0.0:
            self._applied = float(u)
            self._x = ego_step(self._x, self._applied, p)
        elif self._r == 0.0:
            self._applied = self._cmd(k - self._m)
            self._x = ego_step(self._x, self._applied, p)
        else:
            early = self._cmd(k - self._m - 1)
            self._applied = self._cmd(k - self._m)
            x = ego_step(self._x, early, p, h=self._r)
            self._x = ego_step(x, self._applied, p, h=self.dt - self._r)
        return EgoState(float(self._x[0]), float(self._x[1]), float(self._x[2]))

    def signals(self) -> dict[str, float]:
        """The input applied at the end of the last step [m/s^2]."""
        return {"u_applied": self._applied}

    def summary(self) -> dict[str, float]:
        """The COM has no energy model: nothing to report."""
        return {}
