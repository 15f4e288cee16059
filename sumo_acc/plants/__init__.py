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
    """The registered config of plant ``kind`` with ``fields`` (a None value: the default).

    Unknown fields and wrong types are one-line errors prefixed by ``where`` (the registry's
    loader, as for a batch table).
    """
    given = {k: v for k, v in fields.items() if v is not None}
    return PLANTS.load(kind, given, where or f"plant {kind}")


def check_config(config: Any, params: ACCParams, where: str = "") -> None:
    """Validate a plant config against ``params`` without building the plant."""
    PLANTS.check(config, params, where)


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
