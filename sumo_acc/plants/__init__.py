"""Plants behind one protocol, registered by name: the COM (with optional delay), the Prius HFM.

As for controllers (:mod:`sumo_acc.registry`): each plant has a frozen config dataclass in a light
module and a factory imported only to build, so naming the plants (argument parsers, batch-file
checks) imports neither CasADi nor the HFM's compiled kernel.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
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


@dataclass(frozen=True)
class PlantSpec:
    """Compatibility constructor: a kind and a delay (None = the plant's default).

    Kept for the commands still written against it; :meth:`config` turns it into the kind's
    own config. New code uses the config classes (``COMConfig``, ``HFMConfig``).
    """

    kind: str = "com"
    delay: float | None = None

    def config(self) -> Any:
        """The registered config of this kind (the delay, if given)."""
        cls = PLANTS.config_class(self.kind)
        names = {f.name for f in dataclasses.fields(cls)}
        given = {"delay": self.delay} if self.delay is not None else {}
        return cls(**{k: v for k, v in given.items() if k in names})


def as_config(spec: Any) -> Any:
    """A registered config, from itself or from a :class:`PlantSpec`."""
    return spec.config() if isinstance(spec, PlantSpec) else spec


def check_spec(spec: Any, params: ACCParams, what: str = "delay") -> None:
    """Validate a plant config (or spec) against ``params`` without building the plant."""
    if isinstance(spec, PlantSpec):
        PLANTS.entry(spec.kind)
        check_delay_bound(spec.delay, params, what)
    PLANTS.check(as_config(spec), params)


def make_plant(spec: Any, params: ACCParams | None = None) -> Plant:
    """Build the plant a config (or a :class:`PlantSpec`) names."""
    plant: Plant = PLANTS.build(as_config(spec), params or ACCParams())
    return plant


_LAZY = {"COMPlant": "sumo_acc.plants.com", "PriusPlant": "sumo_acc.plants.prius"}


__getattr__ = lazy_attributes(__name__, _LAZY)


__all__ = [
    "COMPlant",
    "EgoState",
    "PLANTS",
    "Plant",
    "PlantSpec",
    "PriusPlant",
    "as_config",
    "check_delay_bound",
    "check_spec",
    "make_plant",
]
