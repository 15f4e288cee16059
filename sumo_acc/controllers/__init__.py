"""Controllers behind one protocol, and the names users give them (CLI, batch files).

Adding a controller: one module implementing :class:`Controller`, plus one entry in
:data:`CONTROLLERS` mapping its name to a factory. The factories import their controller's
module when called, so naming the controllers (argument parsers, batch-file checks) imports no
solver, CasADi, SciPy or torch.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from sumo_acc._lazy import lazy_attributes
from sumo_acc.controllers.base import Controller, NonFiniteActionError
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams


@dataclass(frozen=True)
class ControllerSpec:
    """A controller as a user names it."""

    kind: str
    horizon: float = 5.0  # MPC prediction horizon [s]
    agent: Path | None = None  # trained DRL agent (zip); None = the shipped one
    n_steps: int | None = None  # IPO plan length [steps]; None = the episode length
    solver: str = "newton"  # MPC/IPO solver: "newton" (tailored) or "ipopt"
    replan_tol: float | None = None  # IPO: re-solve when the state leaves the plan by this much
    # IPO: the plant delay it plans for; MPC: the delay its prediction assumes [s];
    # "auto" = the plant's delay (with_plant_delay); None = none (docs/mpc.md "Actuation delay")
    delay: float | Literal["auto"] | None = None
    tau: float | None = None  # MPC: the lag its model assumes [s]; None = the problem's


def with_plant_delay(spec: ControllerSpec, plant_delay: float | None) -> ControllerSpec:
    """``spec`` with ``delay = "auto"`` replaced by the plant's delay [s] (None: no delay)."""
    if spec.delay != "auto":
        return spec
    return dataclasses.replace(spec, delay=plant_delay or None)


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


def check_spec(spec: ControllerSpec, params: ACCParams) -> None:
    """Validate ``spec`` against ``params`` without building anything (one-line errors)."""
    if spec.kind not in CONTROLLERS:
        raise UserInputError(
            f"unknown controller {spec.kind!r}; choose one of {', '.join(sorted(CONTROLLERS))}"
        )
    if spec.kind == "mpc":
        check_horizon(spec.horizon, params)
    for name, kinds in (("delay", ("mpc", "ipo")), ("tau", ("mpc",))):
        if getattr(spec, name) is not None and spec.kind not in kinds:
            raise UserInputError(
                f"controller field {name} applies to {' and '.join(kinds)} only, not {spec.kind}"
            )
    if spec.kind == "drl" and spec.agent is not None and not Path(spec.agent).is_file():
        raise UserInputError(f"agent file {spec.agent} not found")


def _make_mpc(spec: ControllerSpec, params: ACCParams) -> Controller:
    from sumo_acc.controllers.mpc import MPC

    check_horizon(spec.horizon, params)
    return MPC(params, horizon=spec.horizon, solver=spec.solver, delay=_delay(spec), tau=spec.tau)


def _make_ipo(spec: ControllerSpec, params: ACCParams) -> Controller:
    from sumo_acc.controllers.ipo import IPO

    return IPO(
        params,
        n_steps=spec.n_steps,
        solver=spec.solver,
        replan_tol=spec.replan_tol,
        delay=_delay(spec),
    )


def _delay(spec: ControllerSpec) -> float | None:
    # "auto" is resolved where the controller meets its plant; building before that (a check
    # of the other fields) builds the controller without a delay.
    return None if spec.delay == "auto" else spec.delay


def _make_drl(spec: ControllerSpec, params: ACCParams) -> Controller:
    from sumo_acc.controllers.drl import DRLController

    return DRLController(spec.agent, params)


def _make_linear(spec: ControllerSpec, params: ACCParams) -> Controller:
    from sumo_acc.controllers.linear import LinearACC  # gains: LinearACCConfig defaults for now

    return LinearACC(params)


def _make_sumo_acc(spec: ControllerSpec, params: ACCParams) -> Controller:
    from sumo_acc.controllers.sumo_builtin import SumoBuiltinACC

    return SumoBuiltinACC(params)


CONTROLLERS: dict[str, Callable[[ControllerSpec, ACCParams], Controller]] = {
    "mpc": _make_mpc,
    "ipo": _make_ipo,
    "drl": _make_drl,
    "linear": _make_linear,
    "sumo-acc": _make_sumo_acc,
}


def make_controller(spec: ControllerSpec, params: ACCParams | None = None) -> Controller:
    """Build the controller ``spec`` names, or raise a one-line error listing the known ones."""
    try:
        factory = CONTROLLERS[spec.kind]
    except KeyError:
        raise UserInputError(
            f"unknown controller {spec.kind!r}; choose one of {', '.join(sorted(CONTROLLERS))}"
        ) from None
    return factory(spec, params or ACCParams())


_LAZY = {
    "IPO": "sumo_acc.controllers.ipo",
    "MPC": "sumo_acc.controllers.mpc",
    "SumoBuiltinACC": "sumo_acc.controllers.sumo_builtin",
}


__getattr__ = lazy_attributes(__name__, _LAZY)


__all__ = [
    "CONTROLLERS",
    "IPO",
    "MPC",
    "Controller",
    "ControllerSpec",
    "NonFiniteActionError",
    "SumoBuiltinACC",
    "check_horizon",
    "check_spec",
    "make_controller",
    "with_plant_delay",
]
