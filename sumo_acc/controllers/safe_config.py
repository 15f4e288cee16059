"""Configs of the hard-constrained MPC and IPO (light: no solver imported; docs/safety.md 4).

:func:`build_mpc` and :func:`build_ipo` are the only places that import
:mod:`sumo_acc.controllers.safe_mpc` (CasADi).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from sumo_acc.controllers.mpc_config import (
    MODEL_DELAY_META,
    MODEL_TAU_META,
    Delay,
    check_delay,
    check_horizon,
    check_tau,
    resolved_delay,
)
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.safety import SafetyParams

if TYPE_CHECKING:
    from sumo_acc.controllers.base import Controller

LeadModel = Literal["constant", "braking", "measured"]
QPSolver = Literal["interior-point", "ipopt"]  # the constrained steps' (docs/safety.md 4)


def _safety(d_min: float, t_min: float) -> SafetyParams:
    return SafetyParams(d_min=d_min, t_min=t_min)


@dataclass(frozen=True)
class SafeMPCConfig:
    """MPC with the safety gap as a hard constraint under a lead model (docs/safety.md 4)."""

    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon", "unit": "s", "abbrev": "h"}
    )
    lead_model: LeadModel = field(
        default="braking",
        metadata={"help": "lead the constraint holds against: constant, braking or measured"},
    )
    b_lead: float = field(
        default=6.0,
        metadata={"help": "the braking lead model's deceleration", "unit": "m/s^2"},
    )
    d_min: float = field(default=2.0, metadata={"help": "safety gap at standstill", "unit": "m"})
    t_min: float = field(default=0.5, metadata={"help": "safety gap's time part", "unit": "s"})
    model_delay: Delay = field(default=None, metadata=MODEL_DELAY_META)
    model_tau: float | None = field(default=None, metadata=MODEL_TAU_META)
    qp_solver: QPSolver = field(
        default="interior-point",
        metadata={"help": "solver of the constrained steps: interior-point (tailored) or ipopt"},
    )

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise UserInputError(
                f"horizon must be a positive number of seconds, got {self.horizon!r}"
            )
        if not (math.isfinite(self.b_lead) and self.b_lead > 0):
            raise UserInputError(f"b_lead must be a positive number of m/s^2, got {self.b_lead!r}")
        _safety(self.d_min, self.t_min)
        if self.model_delay != "auto":
            check_delay(self.model_delay, "model_delay")
        check_tau(self.model_tau)

    def check(self, params: ACCParams) -> None:
        """The horizon is a multiple of ``dt`` and at most the episode."""
        check_horizon(self.horizon, params)


@dataclass(frozen=True)
class SafeIPOConfig:
    """The whole-episode optimum under the hard safety constraint (docs/safety.md 4)."""

    brake_decel: float | None = field(
        default=None,
        metadata={
            "help": "the known lead brakes to standstill at this; none = it cruises",
            "unit": "m/s^2",
        },
    )
    brake_start: float = field(
        default=0.0, metadata={"help": "when the known lead starts braking", "unit": "s"}
    )
    d_min: float = field(default=2.0, metadata={"help": "safety gap at standstill", "unit": "m"})
    t_min: float = field(default=0.5, metadata={"help": "safety gap's time part", "unit": "s"})
    n_steps: int | None = field(
        default=None,
        metadata={"help": "plan length; none = the episode length", "unit": "steps"},
    )

    def __post_init__(self) -> None:
        _safety(self.d_min, self.t_min)
        if self.n_steps is not None and self.n_steps < 1:
            raise UserInputError(f"n_steps must be >= 1, got {self.n_steps}")
        d = self.brake_decel
        if d is not None and not (math.isfinite(d) and d > 0):
            raise UserInputError(f"brake_decel must be none or a number > 0, got {d!r}")
        if not (math.isfinite(self.brake_start) and self.brake_start >= 0):
            raise UserInputError(f"brake_start must be a number >= 0, got {self.brake_start!r}")

    @property
    def lead_brake(self) -> tuple[float, float] | None:
        """(t_start [s], decel [m/s^2]) of the known lead, or None for a cruising one."""
        d = self.brake_decel
        return None if d is None else (self.brake_start, d)


def build_mpc(params: ACCParams, config: SafeMPCConfig) -> Controller:
    """The constrained MPC of ``config``."""
    from sumo_acc.controllers.safe_mpc import SafeMPC

    return SafeMPC(
        params,
        horizon=config.horizon,
        lead_model=config.lead_model,
        b_lead=config.b_lead,
        sp=_safety(config.d_min, config.t_min),
        delay=resolved_delay(config.model_delay),
        tau=config.model_tau,
        qp_solver=config.qp_solver,
    )


def build_ipo(params: ACCParams, config: SafeIPOConfig) -> Controller:
    """The constrained IPO of ``config``."""
    from sumo_acc.controllers.safe_mpc import SafeIPO

    return SafeIPO(
        params,
        n_steps=config.n_steps,
        lead_brake=config.lead_brake,
        sp=_safety(config.d_min, config.t_min),
    )
