"""The controller protocol shared by MPC, IPO, DRL and the baselines (docs/observation.md).

A controller acts on an :class:`~sumo_acc.observation.Observation`: the measured ACC state
[e [m], e_v [m/s], a [m/s^2]] in ``obs.state`` plus optional context (speeds, the leader's
acceleration, the last commands sent, a V2V message). Two optional members extend it:

- ``observation_commands: int``, how many of the last commands the controller wants in
  ``obs.commands`` (0 when absent; the loop gives at least what a delayed plant holds);
- ``act_batch(batch) -> np.ndarray``, the commands for N vehicles in one call
  (:class:`~sumo_acc.observation.ObservationBatch`), for a controller whose per-vehicle calls
  share nothing (the numpy DRL actor). The N-vehicle loop uses it for a controller that drives
  several vehicles (``sumo_acc.platoon``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:  # annotations only: naming the controllers (CLI parsers) builds nothing
    import numpy as np

    from sumo_acc.observation import Observation, ObservationBatch


@runtime_checkable
class Controller(Protocol):
    """A feedback law on what the sensor reports, returning the command u [m/s^2]."""

    name: str

    def reset(self) -> None:
        """Forget everything from the previous episode (warm starts, plans, counters)."""
        ...

    def act(self, obs: Observation) -> float:
        """Return the commanded acceleration u [m/s^2] for the current observation."""
        ...

    def diagnostics(self) -> dict[str, Any]:
        """Solver status, failure counts and the like since the last reset (JSON-serialisable)."""
        ...


@runtime_checkable
class BatchController(Controller, Protocol):
    """A controller that can act for N vehicles at once (see the module docstring)."""

    def act_batch(self, batch: ObservationBatch) -> np.ndarray:
        """The commands u [m/s^2] of the batch's vehicles, shape (N,)."""
        ...


class NonFiniteActionError(RuntimeError):
    """A controller produced NaN or inf: reported, never applied."""
