"""The COM plant: exact integration of the shared model, with and without a transport delay."""

import math

import numpy as np
import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.model import ego_step
from sumo_acc.plants import PLANTS, EgoState, Plant, PlantSpec, make_plant
from sumo_acc.plants.com import COMPlant


def test_is_a_plant(params):
    assert isinstance(COMPlant(params), Plant)


def test_undelayed_plant_is_the_model(params):
    plant = COMPlant(params)
    plant.reset(EgoState(0.0, 20.0, 0.5))
    x = np.array([0.0, 20.0, 0.5])
    for u in np.linspace(-3, 2, 30):
        ego = plant.step(u)
        x = ego_step(x, u, params)
        assert (ego.s, ego.v, ego.a) == pytest.approx(tuple(x), abs=1e-12)


@pytest.mark.parametrize("delay", [0.1, 0.2, 0.4])
def test_delay_multiple_of_dt_shifts_the_command(params, delay):
    rng = np.random.default_rng(0)
    cmds = rng.uniform(-3, 2, 60)
    m = round(delay / params.dt)
    a0 = -1.0
    delayed, plain = COMPlant(params, delay=delay), COMPlant(params)
    delayed.reset(EgoState(0.0, 10.0, a0))
    plain.reset(EgoState(0.0, 10.0, a0))
    # Before t = 0 the vehicle held a0 (steady state), so the delayed plant first sees a0.
    shifted = np.concatenate([np.full(m, a0), cmds[:-m]])
    for u, us in zip(cmds, shifted, strict=True):
        d, p = delayed.step(u), plain.step(us)
        assert (d.s, d.v, d.a) == pytest.approx((p.s, p.v, p.a), abs=1e-12)
        assert delayed.signals()["u_applied"] == us


def test_fractional_delay_matches_first_order_lag_closed_form(params):
    # Step 0 -> 2 m/s^2 at t = 0 through a 0.15 s delay: a(t) = 2 (1 - exp(-(t - 0.15)/tau)).
    # Integrate with a fine plant step (dt/20) so RK4's error is negligible.
    fine = type(params)(dt=params.dt / 20, episode_s=params.episode_s)
    plant = COMPlant(fine, delay=0.15)
    plant.reset(EgoState(0.0, 0.0, 0.0))
    for k in range(1, 200):
        a = plant.step(2.0).a
        t = k * fine.dt
        exact = 0.0 if t <= 0.15 else 2.0 * (1 - math.exp(-(t - 0.15) / params.tau))
        assert a == pytest.approx(exact, abs=1e-6)


def test_fractional_delay_at_control_rate_lies_between_neighbours(params):
    outs = {}
    for d in (0.1, 0.15, 0.2):
        plant = COMPlant(params, delay=d)
        plant.reset(EgoState(0.0, 0.0, 0.0))
        outs[d] = [plant.step(2.0).a for _ in range(10)]
    for lo, mid, hi in zip(outs[0.2], outs[0.15], outs[0.1], strict=True):
        assert lo - 1e-15 <= mid <= hi + 1e-15


@pytest.mark.parametrize("delay", [-0.1, math.nan, math.inf])
def test_bad_delay(params, delay):
    with pytest.raises(UserInputError, match="delay"):
        COMPlant(params, delay=delay)


def test_registry(params):
    assert "com" in PLANTS
    plant = make_plant(PlantSpec("com", 0.2), params)
    assert plant.delay == 0.2
    with pytest.raises(UserInputError, match="unknown plant 'nope'"):
        make_plant(PlantSpec("nope"), params)
