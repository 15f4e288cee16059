"""Plants: COM (with optional delay) now; the Prius HFM plugs in through the same protocol."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState, Plant
from sumo_acc.plants.com import COMPlant
from sumo_acc.plants.prius import PriusPlant


@dataclass(frozen=True)
class PlantSpec:
    """What a user names on the command line or in a batch file."""

    kind: str = "com"
    delay: float | None = None  # actuation delay [s]; None = the plant's default


def _make_com(spec: PlantSpec, params: ACCParams) -> Plant:
    return COMPlant(params, delay=0.0 if spec.delay is None else spec.delay)


def _make_hfm(spec: PlantSpec, params: ACCParams) -> Plant:
    return PriusPlant(params, delay=spec.delay)  # None = the HFM's 0.2 s (PAPER.md 4.4)


PLANTS: dict[str, Callable[[PlantSpec, ACCParams], Plant]] = {
    "com": _make_com,
    "hfm": _make_hfm,
}


def make_plant(spec: PlantSpec, params: ACCParams | None = None) -> Plant:
    """Build the plant ``spec`` names, or raise a one-line error listing the known plants."""
    try:
        factory = PLANTS[spec.kind]
    except KeyError:
        raise UserInputError(
            f"unknown plant {spec.kind!r}; choose one of {', '.join(sorted(PLANTS))}"
        ) from None
    return factory(spec, params or ACCParams())


__all__ = ["COMPlant", "EgoState", "PLANTS", "Plant", "PlantSpec", "make_plant"]
