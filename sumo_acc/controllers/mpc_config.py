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
# A delay a controller is told [s]: a number, "auto" (the plant's, bound where the controller
# meets its plant) or None (none); docs/mpc.md "Actuation delay"
Delay = float | Literal["auto"] | None
# Where the prediction's lead acceleration comes from (docs/mpc.md "Lead-acceleration preview")
Preview = Literal["none", "measured", "v2v"]
PREVIEWS = ("none", "measured", "v2v")
# How the Newton iterations are computed (docs/mpc.md "Choosing a method"): dense reproduces the
# paper's numbers bitwise; the Riccati methods are faster and move them at rounding level
NewtonMethod = Literal["dense", "dense-riccati", "riccati"]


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


def check_delay(delay: float | None, what: str) -> float:
    """A delay [s] a controller assumes: None (none) or a finite number >= 0; returns seconds."""
    if delay is None:
        return 0.0
    ok = isinstance(delay, (int, float)) and not isinstance(delay, bool)
    if not (ok and math.isfinite(delay) and delay >= 0):
        raise UserInputError(f"{what} must be None or a number of seconds >= 0, got {delay!r}")
    return float(delay)


def check_tau(tau: float | None) -> float | None:
    """The lag [s] an MPC's model assumes: None (the problem's) or a finite number > 0."""
    ok = tau is None or (isinstance(tau, (int, float)) and math.isfinite(tau) and tau > 0)
    if not ok:
        raise UserInputError(f"MPC tau must be None or a number of seconds > 0, got {tau!r}")
    return tau


def check_preview(preview: str, decay: float | None) -> None:
    """A preview source of :data:`PREVIEWS` and a decay time [s]: None (held) or > 0."""
    if preview not in PREVIEWS:
        raise UserInputError(f"MPC preview must be one of {', '.join(PREVIEWS)}, got {preview!r}")
    ok = decay is None or (isinstance(decay, (int, float)) and math.isfinite(decay) and decay > 0)
    if not ok:
        raise UserInputError(
            f"MPC preview_decay must be None or a number of seconds > 0, got {decay!r}"
        )


# The prediction model's delay and lag, as every MPC variant's config declares them
MODEL_DELAY_META = {
    "help": "actuation delay the prediction carries: seconds, auto (the plant's) or none",
    "unit": "s",
}
MODEL_TAU_META = {"help": "actuator lag the model assumes; none = the problem's", "unit": "s"}


@dataclass(frozen=True)
class MPCConfig:
    """Receding-horizon MPC on the COM (docs/formulation.md section 3, docs/mpc.md)."""

    horizon: float = field(
        default=5.0, metadata={"help": "prediction horizon", "unit": "s", "abbrev": "h"}
    )
    solver: Solver = field(
        default="newton", metadata={"help": "solver: tailored Newton or IPOPT (docs/mpc.md)"}
    )
    model_delay: Delay = field(default=None, metadata=MODEL_DELAY_META)
    model_tau: float | None = field(default=None, metadata=MODEL_TAU_META)
    preview: Preview = field(
        default="none",
        metadata={"help": "lead acceleration in the prediction: none, measured or v2v"},
    )
    preview_decay: float | None = field(
        default=None,
        metadata={
            "help": "decay time of the previewed lead acceleration; none = held",
            "unit": "s",
        },
    )

    newton_method: NewtonMethod = field(
        default="dense",
        metadata={
            "help": "Newton method: dense (the reference), dense-riccati (its iteration with a "
            "refined Riccati step) or riccati (all in state space, O(n)); docs/mpc.md",
            "abbrev": "newton",
        },
    )

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise UserInputError(
                f"horizon must be a positive number of seconds, got {self.horizon!r}"
            )
        if self.model_delay != "auto":
            check_delay(self.model_delay, "model_delay")
        check_tau(self.model_tau)
        check_preview(self.preview, self.preview_decay)
        if self.preview != "none" and self.solver != "newton":
            raise UserInputError(
                f"preview {self.preview!r} needs solver newton, got {self.solver!r}"
            )
        if self.preview != "none" and self.newton_method == "riccati":
            raise UserInputError(
                f"preview {self.preview!r} needs newton_method dense or dense-riccati, "
                f"got {self.newton_method!r}"
            )

    def check(self, params: ACCParams) -> None:
        """The horizon is a multiple of ``dt`` and at most the episode."""
        check_horizon(self.horizon, params)


def build(params: ACCParams, config: MPCConfig) -> Controller:
    """The MPC controller of ``config``."""
    from sumo_acc.controllers.mpc import MPC

    return MPC(
        params,
        horizon=config.horizon,
        solver=config.solver,
        delay=resolved_delay(config.model_delay),
        tau=config.model_tau,
        preview=config.preview,
        preview_decay=config.preview_decay,
        newton_method=config.newton_method,
    )


def resolved_delay(delay: Delay) -> float | None:
    """The delay a controller is built with: "auto" not bound to a plant yet means none."""
    # "auto" is bound where the controller meets its plant (controllers.with_plant_delay); a
    # check that builds before that builds the controller without a delay.
    return None if delay == "auto" else delay
