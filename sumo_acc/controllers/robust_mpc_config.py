"""The scenario MPC's config (light: importing it imports no solver; docs/mpc.md "Robust MPC").

:class:`ScenarioMPCConfig` is what a user sets; :func:`build` makes the controller and is the
only place that imports :mod:`sumo_acc.controllers.robust_mpc` (CasADi, SciPy).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sumo_acc.controllers.mpc_config import check_horizon
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams

if TYPE_CHECKING:
    from sumo_acc.controllers.base import Controller

MAX_SCENARIOS = 64  # the stacked Newton system grows with the square of the scenario count


@dataclass(frozen=True)
class ScenarioMPCConfig:
    """Scenario MPC over sampled OU lead accelerations (docs/mpc.md section "Robust MPC")."""

    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon", "unit": "s", "abbrev": "h"}
    )
    n_scenarios: int = field(
        default=4, metadata={"help": "lead-acceleration scenarios K per solve", "unit": "-"}
    )
    lead_std: float = field(
        default=0.5,
        metadata={"help": "stationary std of the OU lead acceleration assumed", "unit": "m/s^2"},
    )
    lead_tau: float = field(
        default=2.0,
        metadata={"help": "correlation time of the OU lead acceleration assumed", "unit": "s"},
    )
    scenario_seed: int = field(
        default=0, metadata={"help": "seed of the scenario draws (per episode)", "unit": "-"}
    )

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise UserInputError(
                f"horizon must be a positive number of seconds, got {self.horizon!r}"
            )
        k = self.n_scenarios
        if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= MAX_SCENARIOS:
            raise UserInputError(
                f"n_scenarios must be an integer in [1, {MAX_SCENARIOS}], got {k!r}"
            )
        from sumo_acc.disturbance import OUConfig

        OUConfig(self.lead_std, self.lead_tau)  # the same checks as the lead's own
        if isinstance(self.scenario_seed, bool) or not isinstance(self.scenario_seed, int):
            raise UserInputError(f"scenario_seed must be an integer, got {self.scenario_seed!r}")

    def check(self, params: ACCParams) -> None:
        """The horizon is a multiple of ``dt`` and at most the episode."""
        check_horizon(self.horizon, params)


def build(params: ACCParams, config: ScenarioMPCConfig) -> Controller:
    """The scenario MPC of ``config``."""
    from sumo_acc.controllers.robust_mpc import ScenarioMPC

    return ScenarioMPC(params, config)
