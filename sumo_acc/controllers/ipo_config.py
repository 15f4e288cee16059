"""The IPO's config (light: importing it imports no solver; docs/formulation.md section 3).

:func:`build` is the only place that imports :mod:`sumo_acc.controllers.ipo` (CasADi, SciPy).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sumo_acc.controllers.mpc_config import Delay, Solver, check_delay, resolved_delay
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams

if TYPE_CHECKING:
    from sumo_acc.controllers.base import Controller


@dataclass(frozen=True)
class IPOConfig:
    """The ideal predictive optimum: one plan over the whole episode (docs/formulation.md 3)."""

    n_steps: int | None = field(
        default=None,
        metadata={"help": "plan length; none = the episode length", "unit": "steps", "abbrev": "n"},
    )
    solver: Solver = field(
        default="newton", metadata={"help": "solver: tailored Newton or IPOPT (docs/mpc.md)"}
    )
    replan_tol: float | None = field(
        default=None,
        metadata={"help": "re-solve when the state leaves the plan by this much; none = never"},
    )
    model_delay: Delay = field(
        default=None,
        metadata={
            "help": "actuation delay the plan is optimal for: seconds, auto (the plant's) or none",
            "unit": "s",
        },
    )

    def __post_init__(self) -> None:
        if self.n_steps is not None and self.n_steps < 1:
            raise UserInputError(f"n_steps must be >= 1, got {self.n_steps}")
        tol = self.replan_tol
        if tol is not None and not (math.isfinite(tol) and tol > 0):
            raise UserInputError(f"replan_tol must be a positive number, got {tol!r}")
        if self.model_delay != "auto":
            check_delay(self.model_delay, "model_delay")


def build(params: ACCParams, config: IPOConfig) -> Controller:
    """The IPO controller of ``config``."""
    from sumo_acc.controllers.ipo import IPO

    return IPO(
        params,
        n_steps=config.n_steps,
        solver=config.solver,
        replan_tol=config.replan_tol,
        delay=resolved_delay(config.model_delay),
    )
