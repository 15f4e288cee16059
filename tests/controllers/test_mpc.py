"""Receding-horizon MPC: the horizon collapse of section 4.1, warm starts and failure handling."""

import numpy as np
import pytest

from sumo_acc.controllers import (
    CONTROLLERS,
    IPO,
    MPC,
    Controller,
    controller_config,
    make_controller,
)
from sumo_acc.controllers.ipo_config import IPOConfig
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation
from sumo_acc.params import SINGLE_X0
from sumo_acc.plants.com import COMConfig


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


@pytest.mark.parametrize("kind, fields", [("mpc", {"horizon": 1.0}), ("ipo", {})])
def test_registered_controllers_follow_the_protocol(params, kind, fields):
    assert kind in CONTROLLERS
    ctrl = make_controller(controller_config(kind, **fields), params)
    assert isinstance(ctrl, Controller)


@pytest.mark.parametrize("horizon", [0.0, -1.0, 2.55])
def test_bad_horizon(params, horizon):
    with pytest.raises(UserInputError, match="horizon"):
        MPC(params, horizon)


def test_unknown_controller_and_solver(params):
    with pytest.raises(UserInputError, match="unknown controller 'pid'"):
        make_controller(controller_config("pid"), params)
    with pytest.raises(UserInputError, match="solver"):
        MPC(params, 1.0, solver="qp")


# --- The delay-aware MPC (docs/mpc.md section "Actuation delay") -----------------------------


def _loop(params, delay):
    from sumo_acc.loop import ControlLoop
    from sumo_acc.plants.com import COMPlant
    from sumo_acc.scene import PointLeadScene

    return ControlLoop(PointLeadScene(), COMPlant(params, delay), params)


@pytest.mark.parametrize("mpc_kwargs", [{"delay": 0.0}, {"delay": None, "tau": None}])
def test_delay_zero_is_the_paper_mpc_bitwise(params, mpc_kwargs):

    plant = COMConfig(delay=0.4)
    a = com_episode(MPC(params), SINGLE_X0, plant, params=params)
    b = com_episode(MPC(params, **mpc_kwargs), SINGLE_X0, plant, params=params)
    assert a.rows == b.rows


@pytest.mark.parametrize("delay", [0.2, 0.25])
def test_prediction_of_the_buffered_state_is_the_delayed_plant(params, delay):
    """Mid-episode (commands in flight), the plan replayed on the plant follows the prediction."""
    import copy

    mpc = MPC(params, horizon=3.0, delay=delay)
    loop = _loop(params, delay)
    state = loop.reset(SINGLE_X0, 20.0)
    mpc.reset()
    sent = []
    for _ in range(7):
        sent.append(mpc.act(Observation.exact(state)))
        state = loop.step(sent[-1]).state
    mpc.act(Observation.exact(state))
    pred, plan = mpc.predicted_states(), mpc.last.u
    np.testing.assert_array_equal(pred[0, 3:], sent[::-1][: pred.shape[1] - 3])
    twin = copy.deepcopy(loop)
    for k in range(mpc.n):
        np.testing.assert_allclose(twin.state, pred[k, :3], rtol=0, atol=1e-10)
        twin.step(plan[k])


def test_mismatched_mpc_predicts_with_its_assumed_delay_and_tau(params):
    import dataclasses

    mpc = MPC(params, horizon=2.0, delay=0.2, tau=0.15)
    x0 = np.array([3.0, 1.0, 1.0])  # a_0 != 0: the initial buffer shows in the prediction
    assumed = _loop(dataclasses.replace(params, tau=0.15), 0.2)
    true = _loop(params, 0.4)
    assumed.reset(x0, 20.0)
    true.reset(x0, 20.0)
    mpc.reset()
    mpc.act(Observation.exact(x0))
    pred, plan = mpc.predicted_states(), mpc.last.u
    err_true = 0.0
    for k in range(mpc.n):
        np.testing.assert_allclose(assumed.state, pred[k, :3], rtol=0, atol=1e-10)
        err_true = max(err_true, float(np.abs(true.state - pred[k, :3]).max()))
        assumed.step(plan[k])
        true.step(plan[k])
    assert err_true > 1e-3  # the true plant does not follow it: the test can tell them apart
    assert mpc.diagnostics()["assumed_tau"] == 0.15


def test_delay_aware_mpc_is_near_the_delayed_optimum(params):

    plant = COMConfig(delay=0.4)
    best = com_episode(IPO(params, delay=0.4), SINGLE_X0, plant, params=params).summary["cost"]
    paper = com_episode(MPC(params), SINGLE_X0, plant, params=params).summary["cost"]
    aware = com_episode(MPC(params, delay=0.4), SINGLE_X0, plant, params=params).summary["cost"]
    assert best <= aware < paper
    assert aware < 1.02 * best


@pytest.mark.parametrize("method", ["riccati", "dense"])
def test_delay_aware_newton_and_ipopt_give_the_same_episode(params, method):

    plant = COMConfig(delay=0.25)
    costs = [
        com_episode(
            MPC(params, horizon=2.0, delay=0.25, solver=s, newton_method=method),
            SINGLE_X0,
            plant,
            params=params,
        ).summary["cost"]
        for s in ("newton", "ipopt")
    ]
    assert costs[0] == pytest.approx(costs[1], rel=1e-6)


def test_bad_mpc_delay_and_tau(params):
    with pytest.raises(UserInputError, match="MPC delay"):
        MPC(params, delay=-1.0)
    with pytest.raises(UserInputError, match="MPC tau"):
        MPC(params, tau=0.0)
    with pytest.raises(UserInputError, match="model_delay"):
        controller_config("drl", model_delay=0.2)


def test_auto_delay_is_the_plants(params):
    from sumo_acc.controllers import with_plant_delay

    spec = IPOConfig(model_delay="auto")
    assert with_plant_delay(spec, 0.4).model_delay == 0.4
    assert with_plant_delay(spec, None).model_delay is None
    assert with_plant_delay(IPOConfig(model_delay=0.1), 0.4).model_delay == 0.1
