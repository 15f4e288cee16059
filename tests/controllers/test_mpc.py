"""Receding-horizon MPC: the horizon collapse of section 4.1, warm starts and failure handling."""

import numpy as np
import pytest

from sumo_acc.controllers import CONTROLLERS, IPO, MPC, Controller, ControllerSpec, make_controller
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation
from sumo_acc.params import SINGLE_X0


@pytest.fixture(scope="module")
def ipo_cost(params):
    return com_episode(IPO(params), SINGLE_X0, params=params).summary["cost"]


@pytest.mark.parametrize("horizon", [2.5, 2.7])
def test_short_horizons_collapse(params, ipo_cost, horizon):
    cost = com_episode(MPC(params, horizon), SINGLE_X0, params=params).summary["cost"]
    assert cost > 10 * ipo_cost


def test_five_second_horizon_is_near_optimal(params, ipo_cost):
    res = com_episode(MPC(params, 5.0), SINGLE_X0, params=params)
    assert res.summary["solver_failures"] == 0
    assert ipo_cost <= res.summary["cost"] <= 1.003 * ipo_cost


def test_newton_and_ipopt_mpc_give_the_same_episode(params):
    a = com_episode(MPC(params, 2.0), [2.5, -2.5, 0], params=params).summary["cost"]
    b = com_episode(MPC(params, 2.0, solver="ipopt"), [2.5, -2.5, 0], params=params).summary["cost"]
    assert a == pytest.approx(b, rel=1e-6)


def test_ipopt_iteration_limit_falls_back_to_the_shifted_plan(params):
    mpc = MPC(params, 1.0, solver="ipopt", ipopt_max_iter=1)
    x = np.array([5.0, 5.0, 0.0])
    us = [mpc.act(Observation.exact(x)) for _ in range(3)]
    d = mpc.diagnostics()
    assert d["solver_failures"] == 3
    assert d["last_status"] == "Maximum_Iterations_Exceeded"
    assert us == [0.0, 0.0, 0.0]  # no plan yet: zero


def test_fallback_applies_the_previous_plan(params):
    good = MPC(params, 1.0, solver="ipopt")
    x = np.array([5.0, 5.0, 0.0])
    good.act(Observation.exact(x))
    plan = good.last.u.copy()
    bad = MPC(params, 1.0, solver="ipopt", ipopt_max_iter=1)
    bad._warm = good._warm  # the state a successful solve would leave behind
    us = [bad.act(Observation.exact(x)) for _ in range(3)]
    np.testing.assert_allclose(us, plan[1:4])
    assert bad.diagnostics()["solver_failures"] == 3


def test_reset_clears_warm_start_and_counters(params):
    mpc = MPC(params, 1.0)
    mpc.act(Observation.exact(np.array([5.0, 5.0, 0.0])))
    mpc.reset()
    assert mpc.diagnostics()["solves"] == 0 and mpc._warm is None


@pytest.mark.parametrize("kind", ["mpc", "ipo"])
def test_registered_controllers_follow_the_protocol(params, kind):
    assert kind in CONTROLLERS
    ctrl = make_controller(ControllerSpec(kind, horizon=1.0), params)
    assert isinstance(ctrl, Controller)


@pytest.mark.parametrize("horizon", [0.0, -1.0, 2.55])
def test_bad_horizon(params, horizon):
    with pytest.raises(UserInputError, match="horizon"):
        MPC(params, horizon)


def test_unknown_controller_and_solver(params):
    with pytest.raises(UserInputError, match="unknown controller 'pid'"):
        make_controller(ControllerSpec("pid"), params)
    with pytest.raises(UserInputError, match="solver"):
        MPC(params, 1.0, solver="qp")
