"""Scenario MPC over sampled lead accelerations (docs/mpc.md section "Robust MPC")."""

import numpy as np
import pytest

from sumo_acc.controllers import CONTROLLERS, MPC, make_controller
from sumo_acc.controllers.robust_mpc import ScenarioMPC, ScenarioProblem
from sumo_acc.controllers.robust_mpc_config import ScenarioMPCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation

X0 = [5.0, 5.0, 0.0]
LEAD = [0.4 * np.sin(0.2 * k) for k in range(200)]


def _short(params):
    return params.__class__(**{**params.__dict__, "episode_s": 4.0})


def test_one_scenario_without_noise_is_the_nominal_mpc(params):
    p = _short(params)
    nominal = com_episode(MPC(p, 3.0), X0, params=p)
    scen = com_episode(ScenarioMPC(p, ScenarioMPCConfig(3.0, 1, 0.0)), X0, params=p)
    assert scen.summary["cost"] == pytest.approx(nominal.summary["cost"], rel=1e-7)
    # behind a moving lead it is the preview MPC with the acceleration decaying over lead_tau
    preview = MPC(p, 3.0, preview="measured", preview_decay=1.5)
    a = com_episode(preview, X0, params=p, lead_accel=LEAD).summary["cost"]
    cfg = ScenarioMPCConfig(3.0, 1, 0.0, lead_tau=1.5)
    b = com_episode(ScenarioMPC(p, cfg), X0, params=p, lead_accel=LEAD).summary["cost"]
    assert b == pytest.approx(a, rel=1e-7)


def test_first_input_is_shared_and_the_scenarios_differ(params):
    ctrl = ScenarioMPC(params, ScenarioMPCConfig(5.0, 5, 1.0, 1.0))
    u = ctrl.act(Observation.exact(np.array([2.0, -3.0, 0.5]))._replace(a_lead=0.5))
    plans = ctrl.scenario_inputs()
    assert plans.shape == (5, ctrl.n)
    assert np.all(plans[:, 0] == u)
    assert np.ptp(plans[:, 1:], axis=0).max() > 1e-3  # recourse: later inputs differ
    np.testing.assert_allclose(ctrl.lead[:, 0], 0.5)
    assert np.ptp(ctrl.lead[:, -1]) > 0.1


def test_solution_is_a_kkt_point_of_the_stacked_problem(params):
    """Projected gradient of the mean scenario cost vanishes; each block is that scenario's."""
    ctrl = ScenarioMPC(params, ScenarioMPCConfig(5.0, 3, 0.8, 1.0))
    x = np.array([2.0, -3.0, 0.5])
    ctrl.act(Observation.exact(x)._replace(a_lead=-0.5))
    pr: ScenarioProblem = ctrl.problem
    one = MPC(params, 5.0)._condensed
    plans, k = ctrl.scenario_inputs(), 3
    g = np.zeros(pr.n)  # d/dV of the mean cost, assembled from the nominal problem's pieces
    for s in range(k):
        z = one.M @ plans[s] + one.C @ x + one.lead_matrix @ ctrl.lead[s]
        gs = one.M.T @ (one.w * z / np.sqrt(z * z + params.eps)) / k
        g[pr.index[s]] += gs
    v = ctrl.v
    pg = v - np.clip(v - g, pr.lb, pr.ub)
    assert np.abs(pg).max() < 1e-6
    mean = np.mean([_cost(one, plans[s], x, ctrl.lead[s]) for s in range(k)])
    z = pr.M @ v + pr.C @ x + pr.offset(ctrl.lead)
    assert mean == pytest.approx(float(pr.w @ np.sqrt(z * z + params.eps)), rel=1e-12)


def _cost(problem, u, x, lead):
    z = problem.M @ u + problem.C @ x + problem.lead_matrix @ lead
    return float(problem.w @ np.sqrt(z * z + problem.params.eps))


def test_episodes_are_reproducible_per_seed(params):
    p = _short(params)
    runs = [
        com_episode(
            make_controller(ScenarioMPCConfig(2.0, 2, 0.5, scenario_seed=s), p),
            X0,
            params=p,
            lead_accel=LEAD,
        ).summary["cost"]
        for s in (3, 3, 4)
    ]
    assert runs[0] == runs[1] != runs[2]
    assert CONTROLLERS.kind_of(ScenarioMPCConfig()) == "scenario-mpc"


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"n_scenarios": 0}, "n_scenarios"),
        ({"n_scenarios": 2.5}, "n_scenarios"),
        ({"lead_std": -0.1}, "lead OU std"),
        ({"lead_tau": 0.0}, "lead OU tau"),
        ({"horizon": -1.0}, "horizon"),
    ],
)
def test_bad_settings_are_refused(kwargs, match):
    with pytest.raises(UserInputError, match=match):
        ScenarioMPCConfig(**kwargs)
