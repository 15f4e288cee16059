"""The HFM's config: its Prius figures reach the plant, bad figures are one-line errors."""

from __future__ import annotations

import dataclasses

import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants import make_plant
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius import PriusParams, PriusPlant
from sumo_acc.plants.prius.params import HFMConfig, RoadLoad

# the Prius figures (the road's fields are tests/plants/test_prius_road.py's)
ROAD = {f.name for f in dataclasses.fields(RoadLoad)}
FIGURES = [f.name for f in dataclasses.fields(HFMConfig) if f.name not in {"delay", *ROAD}]


def test_defaults_are_the_prius_params() -> None:
    assert HFMConfig().prius() == PriusParams()


@pytest.mark.parametrize("name", FIGURES)
def test_each_figure_reaches_the_plant(name: str) -> None:
    """The registered plant of a changed figure steps exactly as a PriusPlant built by hand."""
    value = getattr(PriusParams(), name) * 0.9
    params = ACCParams()
    mine = make_plant(HFMConfig(delay=0.1, **{name: value}), params)
    hand = PriusPlant(params, dataclasses.replace(PriusParams(), **{name: value}), 0.1)
    assert isinstance(mine, PriusPlant) and getattr(mine.prius, name) == value
    for plant in (mine, hand):
        plant.reset(EgoState(0.0, 15.0, 0.0))
    for u in (1.0, 1.0, -2.0, 0.5):
        assert mine.step(u) == hand.step(u)


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"soc0": 0.95}, "soc0 must lie in [soc_min, soc_max]"),
        ({"mass": -1.0}, "mass must be > 0"),
        ({"delay": 0.015}, "multiple of the model step"),
    ],
)
def test_bad_figures_are_one_line_errors(values, message) -> None:
    with pytest.raises(UserInputError) as info:
        HFMConfig(**values)
    assert message in str(info.value) and "\n" not in str(info.value)
