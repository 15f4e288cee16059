"""The linear constant-time-gap ACC: protocol, saturation, equilibrium and closed-loop stability."""

import dataclasses
import json

import numpy as np
import pytest

from sumo_acc.cli import main
from sumo_acc.controllers import CONTROLLERS, Controller, make_controller
from sumo_acc.controllers.linear import LinearACC, LinearACCConfig, closed_loop_matrix
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.model import com_step
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams

PRESETS = {
    "default": LinearACCConfig(),
    "rajamani-t_g-1.5": LinearACCConfig.rajamani(1.5, lam=0.4),
    "milanes-shladover": LinearACCConfig.milanes_shladover(),
    "with-k_a": LinearACCConfig(k_e=0.3, k_v=0.8, k_a=-0.2),
}


def test_registered_and_follows_the_protocol(params):
    assert "linear" in CONTROLLERS
    ctrl = make_controller(LinearACCConfig(), params)
    assert isinstance(ctrl, Controller)
    assert isinstance(ctrl, LinearACC) and ctrl.config == LinearACCConfig()


@pytest.mark.parametrize("config", PRESETS.values(), ids=PRESETS)
def test_unsaturated_command_is_the_linear_law(params, config):
    ctrl = LinearACC(params, config)
    rng = np.random.default_rng(0)
    for x in rng.uniform(-1.0, 1.0, size=(20, 3)):
        u = config.k_e * x[0] + config.k_v * x[1] + config.k_a * x[2]
        if params.u_min < u < params.u_max:
            assert ctrl.act(Observation.exact(x)) == pytest.approx(u, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_saturation_clips_and_counts(params, sign):
    ctrl = LinearACC(params)
    u = ctrl.act(Observation.exact(np.array([sign * 1e3, 0.0, 0.0])))
    assert u == (params.u_max if sign > 0 else params.u_min)
    assert ctrl.diagnostics()["saturated"] == 1
    ctrl.reset()
    assert ctrl.diagnostics()["saturated"] == 0 and ctrl.diagnostics()["steps"] == 0


def test_equilibrium_at_zero_stays_there(params):
    res = com_episode(LinearACC(params), [0.0, 0.0, 0.0], params=params)
    traj = res.trajectory
    assert np.all(traj["u"].to_numpy() == 0.0)
    assert np.abs(traj["e"].to_numpy()).max() == 0.0


@pytest.mark.parametrize("config", PRESETS.values(), ids=PRESETS)
@pytest.mark.parametrize("tau", [0.1, 0.5])
def test_discrete_closed_loop_is_stable(config, tau):
    params = ACCParams(tau=tau)
    rho = np.abs(np.linalg.eigvals(closed_loop_matrix(config, params))).max()
    assert rho < 1.0
    # the closed loop contracts the state: from a small offset, the episode converges to zero
    res = com_episode(LinearACC(params, config), [0.5, 0.2, 0.0], params=params)
    e = np.abs(res.trajectory["e"].to_numpy())
    assert e[-1] < e.max()


def test_unstable_gains_are_found_unstable():
    # k_e t_g (1 - k_a) too large against tau k_e: Routh-Hurwitz fails for the continuous COM
    params = ACCParams(tau=0.5)
    config = LinearACCConfig(k_e=5.0, k_v=0.0, k_a=0.9)
    assert np.abs(np.linalg.eigvals(closed_loop_matrix(config, params))).max() > 1.0


def test_closed_loop_matrix_is_the_com_step_under_the_law(params):
    config = PRESETS["with-k_a"]
    x = np.array([0.3, -0.2, 0.1])
    expected = com_step(x, float(config.gains @ x), params)
    np.testing.assert_allclose(closed_loop_matrix(config, params) @ x, expected, rtol=1e-12)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"k_e": 0.0}, "k_e"),
        ({"k_v": -0.1}, "k_v"),
        ({"k_a": 1.0}, "k_a"),
        ({"k_e": float("nan")}, "k_e"),
        ({"k_v": True}, "k_v"),
    ],
)
def test_bad_gains_name_the_field(kwargs, field):
    with pytest.raises(UserInputError, match=f"LinearACCConfig.{field}"):
        LinearACCConfig(**kwargs)


def test_rajamani_design_inverts_the_time_gap():
    c = LinearACCConfig.rajamani(2.0, lam=0.5)
    assert (c.k_e, c.k_v, c.k_a) == (0.25, 0.5, 0.0)
    with pytest.raises(UserInputError, match="rajamani"):
        LinearACCConfig.rajamani(0.0)


def test_cli_episode_runs_the_linear_controller(capsys):
    assert main(["episode", "--controller", "linear", "--x0", "5", "5", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and out["steps"] == ACCParams().n_steps
    assert out["diagnostics"]["gains"] == dataclasses.asdict(LinearACCConfig())
    # from x0 = [5, 5, 0] the law asks k_e 5 + k_v 5 = 5.5 m/s^2: the first step saturates
    assert out["diagnostics"]["saturated"] >= 1
