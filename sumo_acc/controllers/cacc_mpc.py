"""Distributed MPC (CACC-MPC): the MPC with the predecessor's last plan as the lead's motion.

The paper's MPC predicts with the leader at constant speed (a_lead = 0 over the horizon). The
CACC-MPC reads the predecessor's V2V message (``obs.v2v``, docs/observation.md section 3): its
acceleration at the send time and, from an MPC predecessor, its planned commands from then on.
It propagates the predecessor's acceleration through the COM lag under that plan, drops the
steps that have passed since the message was sent, and predicts with that lead acceleration
(zero after the plan's end); a message without a plan (the scene's lead, a linear car) gives
its acceleration held for ``hold`` seconds. Only the first ``plan_trust`` seconds of a plan
are used (then a_lead = 0, the paper's prediction): the plan's far end is stale when it acts,
and following it amplified spacing errors down the platoon. No message, or one older than
``max_age``: the paper's prediction (a_lead = 0), counted as a fallback step. docs/platoons.md
section 6.2.

The horizon problem is the condensed one of :mod:`sumo_acc.controllers._condensed` with the
lead's accelerations as extra (known) entries of the initial state, solved by its primal-dual
projected Newton method; it models no actuation delay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from sumo_acc.controllers.mpc_config import check_horizon
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams


@dataclass(frozen=True)
class CACCMPCConfig:
    """The CACC-MPC's horizon and V2V handling (docs/platoons.md section 6.2)."""

    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon", "unit": "s", "abbrev": "h"}
    )
    max_age: float = field(
        default=0.5, metadata={"help": "oldest V2V message used before falling back", "unit": "s"}
    )
    hold: float = field(
        default=1.0,
        metadata={"help": "how long a planless sender's acceleration is held", "unit": "s"},
    )
    # The far part of a predecessor's plan is stale by the time it acts (it replans every step
    # as news from further up arrives); following all of it amplified errors down the string
    # (docs/platoons.md section 6.2, "Plan trust").
    plan_trust: float = field(
        default=1.0,
        metadata={"help": "how far ahead the predecessor's plan is followed", "unit": "s"},
    )

    def __post_init__(self) -> None:
        for name in ("horizon", "max_age", "hold", "plan_trust"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (
                isinstance(value, (int, float)) and math.isfinite(value) and value >= 0
            ):
                raise UserInputError(
                    f"CACCMPCConfig.{name} must be a finite number >= 0 [s], got {value!r}"
                )
        if self.horizon <= 0:
            raise UserInputError(f"CACCMPCConfig.horizon must be > 0 s, got {self.horizon!r}")

    def check(self, params: ACCParams) -> None:
        """The horizon is a multiple of ``dt`` and at most the episode."""
        check_horizon(self.horizon, params)


def build(params: ACCParams, config: CACCMPCConfig) -> Any:
    """The CACC-MPC of ``config``."""
    from sumo_acc.controllers.cacc_mpc_solver import CACCMPC

    return CACCMPC(params, config)
