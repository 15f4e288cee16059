"""The MPC's config (light: importing it imports no solver; docs/formulation.md section 3).

:class:`MPCConfig` is what a user sets (batch file, command line); :func:`build` makes the
controller and is the only place that imports :mod:`sumo_acc.controllers.mpc` (CasADi, SciPy).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams

if TYPE_CHECKING:
    from sumo_acc.controllers.base import Controller

Solver = Literal["newton", "ipopt"]  # tailored Newton or IPOPT (docs/mpc.md)


def check_horizon(horizon: float, params: ACCParams, what: str = "MPC horizon") -> int:
    """Return the horizon in control steps, or raise a one-line error saying what is allowed.

    The horizon must be a positive multiple of ``dt`` and at most the episode
    (``params.episode_s``): a longer prediction than the run it controls buys nothing, and the
    solvers' memory grows with the square of the horizon's steps (a 1000 s horizon asks for
    gigabytes before the first step).
    """
    if not (isinstance(horizon, (int, float)) and math.isfinite(horizon) and horizon > 0):
        raise UserInputError(f"{what} must be a positive number of seconds, got {horizon!r}")
    if horizon > params.episode_s * (1 + 1e-9):
        raise UserInputError(
            f"{what} ({horizon:g} s) must be at most the episode length ({params.episode_s:g} s)"
        )
    return params.steps(horizon, what)


@dataclass(frozen=True)
class MPCConfig:
    """Receding-horizon MPC on the COM (docs/formulation.md section 3, docs/mpc.md)."""

    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon", "unit": "s", "abbrev": "h"}
    )
    solver: Solver = field(
        default="newton", metadata={"help": "solver: tailored Newton or IPOPT (docs/mpc.md)"}
    )

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise UserInputError(
                f"horizon must be a positive number of seconds, got {self.horizon!r}"
            )

    def check(self, params: ACCParams) -> None:
        """The horizon is a multiple of ``dt`` and at most the episode."""
        check_horizon(self.horizon, params)


def build(params: ACCParams, config: MPCConfig) -> Controller:
    """The MPC controller of ``config``."""
    from sumo_acc.controllers.mpc import MPC

    return MPC(params, horizon=config.horizon, solver=config.solver)
