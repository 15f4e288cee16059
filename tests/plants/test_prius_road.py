"""Road grade and headwind on the HFM (docs/prius.md section 3.1): force balance and energy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.prius import PriusParams, PriusPlant
from sumo_acc.plants.prius.params import HFMConfig, RoadLoad, build
from sumo_acc.plants.prius.vehicle import drag

ROADS = {
    "flat": RoadLoad(),
    "uphill-4%": RoadLoad(grade_pct=4.0),
    "hills": RoadLoad(grade_pct=-1.0, grade_amp_pct=3.0, grade_wavelength=250.0),
    "headwind": RoadLoad(headwind=12.0),
    "tailwind-hills": RoadLoad(grade_amp_pct=2.0, headwind=-25.0),
}
COMMANDS = [0.0] * 50 + [1.2] * 50 + [-2.5] * 80 + [0.3] * 60


def _drive(road: RoadLoad, compiled: bool, v0: float = 15.0) -> tuple[PriusPlant, list[EgoState]]:
    plant = PriusPlant(road=road, compiled=compiled)
    plant.reset(EgoState(0.0, v0, 0.0))
    return plant, [plant.step(u) for u in COMMANDS]


@pytest.mark.parametrize("road", ROADS.values(), ids=ROADS)
def test_energy_balance_closes_and_compiled_equals_python(road):
    plant, states = _drive(road, compiled=False)
    assert abs(plant.energy_balance()["relative_error"]) < 1e-9
    compiled, states_c = _drive(road, compiled=True)
    assert np.allclose(np.array(states_c), np.array(states), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("road", list(ROADS.values())[1:], ids=list(ROADS)[1:])
def test_steady_state_at_reset_holds_on_the_road(road):
    """The reset's steady state includes the road: a zero command holds the speed at first."""
    plant = PriusPlant(road=road, compiled=False)
    plant.reset(EgoState(0.0, 20.0, 0.0))
    assert plant.step(0.0).a == pytest.approx(0.0, abs=0.05)


def test_the_flat_road_in_still_air_is_todays_plant_bit_for_bit():
    today = PriusPlant(compiled=False)
    flat = PriusPlant(road=RoadLoad(), compiled=False)
    for plant in (today, flat):
        plant.reset(EgoState(0.0, 15.0, 0.0))
    assert [today.step(u) for u in COMMANDS] == [flat.step(u) for u in COMMANDS]


def test_uphill_and_headwind_slow_the_car_the_llc_does_not_foresee():
    """Under the same commands the unmodelled road load costs speed; the LLC's integrator
    recovers most of it, so the loss is bounded by what the first seconds of error allow."""
    _, flat = _drive(RoadLoad(), compiled=False)
    for road in (RoadLoad(grade_pct=4.0), RoadLoad(headwind=12.0)):
        _, loaded = _drive(road, compiled=False)
        assert loaded[100].v < flat[100].v
        assert flat[100].v - loaded[100].v < 1.0


def test_grade_force_and_drag_formulas():
    p = PriusParams()
    road = RoadLoad(grade_pct=5.0)
    theta = math.atan(0.05)
    mg = p.mass * p.gravity
    assert road.grade_force(123.0, p) == pytest.approx(
        mg * (math.sin(theta) + p.crr * (math.cos(theta) - 1))
    )
    assert drag(20.0, 0.4, 0.0) == 0.4 * 20.0 * 20.0
    assert drag(5.0, 0.4, -10.0) == pytest.approx(-0.4 * 25.0)  # a tailwind pushes


def test_config_fields_build_the_road_and_reject_bad_values():
    cfg = HFMConfig(grade_pct=2.0, headwind=5.0)
    assert build(ACCParams(), cfg).road == RoadLoad(grade_pct=2.0, headwind=5.0)
    assert cfg.prius() == HFMConfig().prius()
    for bad in ({"grade_pct": 40.0}, {"headwind": math.nan}, {"grade_wavelength": 0.0}):
        with pytest.raises(UserInputError, match="HFMConfig"):
            HFMConfig(**bad)
