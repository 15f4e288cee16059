"""The controller protocol shared by MPC, IPO, DRL and the baselines."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Controller(Protocol):
    """A feedback law on the ACC state [e [m], e_v [m/s], a [m/s^2]] returning u [m/s^2]."""

    name: str

    def reset(self) -> None:
        """Forget everything from the previous episode (warm starts, plans, counters)."""
        ...

    def act(self, state: np.ndarray) -> float:
        """Return the commanded acceleration u [m/s^2] for the current state."""
        ...

    def diagnostics(self) -> dict[str, Any]:
        """Solver status, failure counts and the like since the last reset (JSON-serialisable)."""
        ...


class NonFiniteActionError(RuntimeError):
    """A controller produced NaN or inf: reported, never applied."""
