"""Controllers behind one protocol, registered by name (CLI flags, batch files).

Adding a controller: one module implementing :class:`Controller` with a frozen config dataclass
(light to import) and a factory ``factory(params, config)``, plus one entry in
:data:`CONTROLLERS` (see :mod:`sumo_acc.registry`). The registry imports a config's module when a
config is parsed and the factory's when a controller is built, so naming the controllers
(argument parsers, batch-file checks) imports no solver, CasADi, SciPy or torch.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sumo_acc._lazy import lazy_attributes
from sumo_acc.controllers.base import Controller, NonFiniteActionError
from sumo_acc.controllers.mpc_config import check_horizon
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.registry import Component, Registry

CONTROLLERS = Registry(
    "controller",
    {
        "mpc": Component(
            "sumo_acc.controllers.mpc_config:MPCConfig", "sumo_acc.controllers.mpc_config:build"
        ),
        "ipo": Component(
            "sumo_acc.controllers.ipo_config:IPOConfig", "sumo_acc.controllers.ipo_config:build"
        ),
        "drl": Component("sumo_acc.controllers.drl:DRLConfig", "sumo_acc.controllers.drl:build"),
        "linear": Component(
            "sumo_acc.controllers.linear:LinearACCConfig", "sumo_acc.controllers.linear:LinearACC"
        ),
        "mpc-safe": Component(
            "sumo_acc.controllers.safe_config:SafeMPCConfig",
            "sumo_acc.controllers.safe_config:build_mpc",
        ),
        "ipo-safe": Component(
            "sumo_acc.controllers.safe_config:SafeIPOConfig",
            "sumo_acc.controllers.safe_config:build_ipo",
        ),
        "scenario-mpc": Component(
            "sumo_acc.controllers.robust_mpc_config:ScenarioMPCConfig",
            "sumo_acc.controllers.robust_mpc_config:build",
        ),
        "linear-cacc": Component(
            "sumo_acc.controllers.cacc_linear:LinearCACCConfig",
            "sumo_acc.controllers.cacc_linear:build",
        ),
        "mpc-cacc": Component(
            "sumo_acc.controllers.cacc_mpc:CACCMPCConfig", "sumo_acc.controllers.cacc_mpc:build"
        ),
        "drl-safe": Component(
            "sumo_acc.controllers.drl_safe:DRLSafeConfig", "sumo_acc.controllers.drl_safe:build"
        ),
        "sumo-acc": Component(
            "sumo_acc.controllers.sumo_builtin:SumoACCConfig",
            "sumo_acc.controllers.sumo_builtin:build",
        ),
    },
)


@dataclass(frozen=True)
class ControllerSpec:
    """Compatibility constructor: a kind plus the fields of the old flat spec.

    Kept for the commands still written against it; :meth:`config` turns it into the kind's
    own config (only the fields that kind declares). New code uses the config classes.
    """

    kind: str
    horizon: float = 5.0
    agent: Path | None = None
    n_steps: int | None = None
    solver: str = "newton"
    replan_tol: float | None = None
    model_delay: float | str | None = None
    model_tau: float | None = None

    def config(self) -> Any:
        """The registered config of this kind, built from the fields it declares.

        A model delay or lag given to a kind that has none is a one-line error (the old flat
        fields stay lenient, as the commands written against them expect).
        """
        cls = CONTROLLERS.config_class(self.kind)
        names = {f.name for f in dataclasses.fields(cls)}
        for f in dataclasses.fields(self):
            strict = f.name in ("model_delay", "model_tau")
            if strict and f.name not in names and getattr(self, f.name) is not None:
                raise UserInputError(f"controller field {f.name} does not apply to {self.kind}")
        mine = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        return cls(**{k: v for k, v in mine.items() if k in names})


def with_plant_delay(config: Any, plant_delay: float | None) -> Any:
    """``config`` with ``model_delay = "auto"`` replaced by the plant's delay [s] (None: none)."""
    config = as_config(config)
    if getattr(config, "model_delay", None) != "auto":
        return config
    return dataclasses.replace(config, model_delay=plant_delay or None)


def as_config(spec: Any) -> Any:
    """A registered config, from itself or from a :class:`ControllerSpec`."""
    return spec.config() if isinstance(spec, ControllerSpec) else spec


def check_spec(spec: Any, params: ACCParams) -> None:
    """Validate a controller config (or spec) against ``params`` without building anything."""
    config = as_config(spec)
    CONTROLLERS.check(config, params)


def make_controller(spec: Any, params: ACCParams | None = None) -> Controller:
    """Build the controller a config (or a :class:`ControllerSpec`) names."""
    controller: Controller = CONTROLLERS.build(as_config(spec), params or ACCParams())
    return controller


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
    "as_config",
    "check_horizon",
    "check_spec",
    "make_controller",
    "with_plant_delay",
]
