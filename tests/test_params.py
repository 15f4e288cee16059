import math

import numpy as np
import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.params import (
    GRIDS,
    TRAINING_RANGE,
    ACCParams,
    StateRange,
    is_multiple,
    validate_state,
)


def test_defaults_are_table_one(params):
    assert (params.t_g, params.tau, params.dt) == (1.0, 0.1, 0.1)
    assert (params.u_max, params.u_min, params.e_nmax) == (2.0, -3.0, 15.0)
    assert params.alpha == params.beta == params.gamma == pytest.approx(1 / 3)
    assert params.eps == 1e-8
    assert params.n_steps == 200
    assert params.j_max == pytest.approx(50.0)


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"u_min": 2.0, "u_max": 2.0}, "u_min"),
        ({"u_min": 3.0, "u_max": 2.0}, "u_min"),
        ({"tau": -0.1}, "tau"),
        ({"dt": 0.0}, "dt"),
        ({"t_g": math.nan}, "t_g"),
        ({"episode_s": 20.05}, "episode_s"),
        ({"alpha": -1.0}, "alpha"),
    ],
)
def test_invalid_params_name_the_field(kwargs, needle):
    with pytest.raises(UserInputError, match=needle) as exc:
        ACCParams(**kwargs)
    assert "\n" not in str(exc.value)


def test_params_are_frozen(params):
    with pytest.raises(AttributeError):
        params.tau = 0.2  # type: ignore[misc]


@pytest.mark.parametrize("h, n", [(5.0, 50), (2.5, 25), (2.7, 27), (0.1, 1)])
def test_horizon_steps(params, h, n):
    assert params.steps(h) == n


@pytest.mark.parametrize("h", [0.0, -1.0, 2.55, math.inf, math.nan])
def test_bad_horizon(params, h):
    with pytest.raises(UserInputError, match="horizon"):
        params.steps(h)


def test_action_mapping_is_linear_and_inverse(params):
    assert params.action_to_u(-1.0) == params.u_min
    assert params.action_to_u(1.0) == params.u_max
    for u in np.linspace(params.u_min, params.u_max, 11):
        assert params.action_to_u(params.u_to_action(u)) == pytest.approx(u)


def test_grids_are_the_papers():
    normal, cutin = GRIDS["normal"].states(), GRIDS["cutin"].states()
    assert normal.shape == cutin.shape == (75, 3)
    assert set(normal[:, 0]) == {-5.0, -2.5, 0.0, 2.5, 5.0}
    assert set(cutin[:, 0]) == {-20.0, -17.5, -15.0, -12.5, -10.0}
    assert set(normal[:, 2]) == {-3.0, 0.0, 2.0}


def test_training_range_sampling_stays_inside():
    x = TRAINING_RANGE.sample(np.random.default_rng(0), 1000)
    assert np.all(x >= TRAINING_RANGE.low) and np.all(x <= TRAINING_RANGE.high)
    with pytest.raises(UserInputError):
        StateRange(e=(1.0, -1.0))


@pytest.mark.parametrize("bad", [[1, 2], [1, 2, 3, 4], [1, math.nan, 0], "abc", [math.inf, 0, 0]])
def test_validate_state_rejects(bad):
    with pytest.raises(UserInputError, match="x0"):
        validate_state(bad)


@pytest.mark.parametrize(
    ("value", "step", "expected"),
    [(0.3, 0.1, True), (0.25, 0.1, False), (0.0, 0.01, True), (1e308, 0.01, False)],
)
def test_is_multiple(value, step, expected):
    """A multiple to rounding; a quotient that overflows is no multiple (and no OverflowError)."""
    assert is_multiple(value, step) is expected


def test_hfm_delay_beyond_float_range_is_a_user_error():
    """``episode --plant hfm --delay 1e308`` (found by tests/cli's property test) is one line."""
    from sumo_acc.plants.prius.params import check_delay

    with pytest.raises(UserInputError, match="multiple of the model step"):
        check_delay(1e308)
