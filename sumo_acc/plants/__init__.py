"""Plants behind one protocol, registered by name: the COM (with optional delay), the Prius HFM.

As for controllers (:mod:`sumo_acc.registry`): each plant has a frozen config dataclass in a light
module and a factory imported only to build, so naming the plants (argument parsers, batch-file
checks) imports neither CasADi nor the HFM's compiled kernel.
"""

from __future__ import annotations

from typing import Any

from sumo_acc._lazy import lazy_attributes
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.registry import Component, Registry
from sumo_acc.validation import check_delay_bound

PLANTS = Registry(
    "plant",
    {
        "com": Component("sumo_acc.plants.com:COMConfig", "sumo_acc.plants.com:build"),
        "hfm": Component(
            "sumo_acc.plants.prius.params:HFMConfig", "sumo_acc.plants.prius.params:build"
        ),
    },
)


def plant_config(kind: str = "com", where: str = "", **fields: Any) -> Any:
    """:meth:`PLANTS.config <sumo_acc.registry.Registry.config>`, the COM by default."""
    return PLANTS.config(kind, where, **fields)


check_config = PLANTS.check  # the public name; the logic is the registry's


def make_plant(config: Any, params: ACCParams | None = None) -> Plant:
    """Build the plant a registered config describes."""
    plant: Plant = PLANTS.build(config, params or ACCParams())
    return plant


_LAZY = {"COMPlant": "sumo_acc.plants.com", "PriusPlant": "sumo_acc.plants.prius"}


__getattr__ = lazy_attributes(__name__, _LAZY)


__all__ = [
    "COMPlant",
    "EgoState",
    "PLANTS",
    "Plant",
    "PriusPlant",
    "check_config",
    "check_delay_bound",
    "plant_config",
    "make_plant",
]
