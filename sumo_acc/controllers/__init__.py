"""Controllers behind one protocol, registered by name (CLI flags, batch files).

Adding a controller: one module implementing :class:`Controller` with a frozen config dataclass
(light to import) and a factory ``factory(params, config)``, plus one entry in
:data:`CONTROLLERS` (see :mod:`sumo_acc.registry`). The registry imports a config's module when a
config is parsed and the factory's when a controller is built, so naming the controllers
(argument parsers, batch-file checks) imports no solver, CasADi, SciPy or torch.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from sumo_acc._lazy import lazy_attributes
from sumo_acc.controllers.base import Controller, NonFiniteActionError
from sumo_acc.controllers.mpc_config import check_horizon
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


def with_plant_delay(config: Any, plant_delay: float | None) -> Any:
    """``config`` with ``model_delay = "auto"`` replaced by the plant's delay [s] (None: none)."""
    if getattr(config, "model_delay", None) != "auto":
        return config
    return dataclasses.replace(config, model_delay=plant_delay or None)


# the public names; the logic is the registry's, once for every role
controller_config = CONTROLLERS.config
check_config = CONTROLLERS.check


def make_controller(config: Any, params: ACCParams | None = None) -> Controller:
    """Build the controller a registered config describes."""
    controller: Controller = CONTROLLERS.build(config, params or ACCParams())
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
    "NonFiniteActionError",
    "SumoBuiltinACC",
    "check_config",
    "check_horizon",
    "controller_config",
    "make_controller",
    "with_plant_delay",
]
