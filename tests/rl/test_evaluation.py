import numpy as np
import pytest

from sumo_acc.controllers.drl import DRLController
from sumo_acc.params import GRIDS
from sumo_acc.rl.evaluation import (
    com_episode_costs,
    episode_costs,
    selection_figures,
    selection_states,
    validation_states,
)


def _linear(obs):
    # a stabilising linear law: the ego never comes to rest, where the COM plant's standstill
    # rule (docs/plants.md) would part it from the error dynamics the vectorised run steps
    return np.tanh(0.05 * obs[:, :1] + 0.4 * obs[:, 1:2])


@pytest.mark.parametrize("which", ["shipped-agent", "linear"])
def test_vectorised_com_costs_equal_the_env_episodes(which):
    policy = DRLController().actor if which == "shipped-agent" else _linear
    states = np.vstack([validation_states(5), GRIDS["cutin"].states()[::15]])
    np.testing.assert_allclose(
        com_episode_costs(policy, states), episode_costs(policy, states), rtol=1e-10
    )


def test_vectorised_costs_refuse_nonfinite_actions():
    with pytest.raises(FloatingPointError):
        com_episode_costs(lambda obs: np.full((len(obs), 1), np.nan), validation_states(2))


def test_selection_states_fill_each_grid_box_and_are_not_the_grid():
    states = selection_states(200)
    assert set(states) == set(GRIDS)
    for name, grid in GRIDS.items():
        x, g = states[name], grid.states()
        assert x.shape == (200, 3)
        # inside the grid's box, and spread over it: each coordinate reaches near both ends
        assert np.all(x >= g.min(axis=0)) and np.all(x <= g.max(axis=0))
        span = g.max(axis=0) - g.min(axis=0)
        assert np.all(x.min(axis=0) < g.min(axis=0) + 0.05 * span)
        assert np.all(x.max(axis=0) > g.max(axis=0) - 0.05 * span)
        assert not np.any(np.all(np.isclose(x[:, None, :], g[None, :, :]), axis=2))
    # fixed: the same states every call, none shared with the training validation set
    again = selection_states(200)
    assert all(np.array_equal(states[k], again[k]) for k in states)
    assert not np.any(np.isin(states["normal"], validation_states()))


def test_selection_figures_are_the_ratio_of_averages_to_the_reference():
    states = selection_states(8)
    own = {k: float(com_episode_costs(_linear, x).mean()) for k, x in states.items()}
    # against its own mean cost a policy is at 0 %; against half of it, at +100 %
    at_par = selection_figures(_linear, states, own)
    assert all(abs(v) < 1e-9 for v in at_par.values())
    half = selection_figures(_linear, states, {k: v / 2 for k, v in own.items()})
    assert half["normal"] == pytest.approx(100.0) and half["cutin"] == pytest.approx(100.0)
    skew = selection_figures(_linear, states, {"normal": own["normal"], "cutin": own["cutin"] / 4})
    assert skew["score"] == pytest.approx((skew["normal"] + skew["cutin"]) / 2)
    assert skew["cutin"] == pytest.approx(300.0)
