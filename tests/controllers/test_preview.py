"""Lead-acceleration preview of the MPC (docs/mpc.md section "Lead-acceleration preview")."""

import numpy as np
import pytest

from sumo_acc.controllers import MPC
from sumo_acc.controllers.mpc_config import MPCConfig, build
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop
from sumo_acc.observation import Observation, V2VMessage
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig
from sumo_acc.scene import PointLeadScene

X0 = np.array([3.0, -1.0, 0.2])


def _run(ctrl, params, lead, steps, delay=0.0):
    """Closed loop behind a point lead; returns the true states and the first plan's prediction."""
    scene = PointLeadScene(lead)
    states, predicted = [], None
    with ControlLoop(scene, make_plant(COMConfig(delay=delay), params), params) as loop:
        ctrl.reset()
        loop.reset(X0, 20.0)
        for _ in range(steps):
            obs = loop.observe()
            states.append(obs.true_state.copy())
            u = ctrl.act(obs)
            if predicted is None:
                predicted = ctrl.predicted_states()
                plan = ctrl.planned_inputs()
            loop.step(u)
    return np.array(states), predicted, plan


def test_preview_off_is_bit_identical(params):
    lead = [0.5 * np.sin(0.3 * k) for k in range(60)]
    a = _run(MPC(params, 2.0), params, lead, 60)[0]
    b = _run(build(params, MPCConfig(horizon=2.0)), params, lead, 60)[0]
    c = _run(MPC(params, 2.0, preview="none", preview_decay=3.0), params, lead, 60)[0]
    assert np.array_equal(a, b) and np.array_equal(a, c)
    # behind a constant-speed lead the preview's offset is zero: the same iterates, bitwise
    d = _run(MPC(params, 2.0), params, None, 60)[0]
    e = _run(MPC(params, 2.0, preview="measured"), params, None, 60)[0]
    assert np.array_equal(d, e)


@pytest.mark.parametrize("delay", [0.0, 0.3, 0.25])
def test_preview_prediction_matches_the_plant_for_a_known_constant_lead(params, delay):
    """Open loop: the plant driven by the first plan follows the preview's prediction."""
    n = 20
    ctrl = MPC(params, n * params.dt, preview="measured", delay=delay or None)
    scene = PointLeadScene(lambda t: -0.8)
    with ControlLoop(scene, make_plant(COMConfig(delay=delay), params), params) as loop:
        ctrl.reset()
        loop.reset(X0, 20.0)
        ctrl.act(loop.observe())
        predicted, plan = ctrl.predicted_states()[:, :3], ctrl.planned_inputs()
        true = [loop.state.copy()]
        for u in plan[:-1]:
            true.append(loop.step(float(u)).state.copy())
    np.testing.assert_allclose(np.array(true), predicted, rtol=0, atol=1e-9)
    nominal = MPC(params, n * params.dt, delay=delay or None)
    nominal.act(Observation.exact(X0))
    assert np.abs(nominal.predicted_states()[:, 1] - predicted[:, 1]).max() > 0.5


def test_preview_improves_the_cost_behind_a_braking_lead(params):
    lead = lambda t: -1.0 if 2.0 <= t < 6.0 else 0.0  # noqa: E731
    cost = {}
    for preview in ("none", "measured"):
        scene = PointLeadScene(lead)
        with ControlLoop(scene, make_plant(COMConfig(), params), params) as loop:
            from sumo_acc.loop import run_episode

            res = run_episode(MPC(params, 5.0, preview=preview), loop, X0, 20.0)
        cost[preview] = res.summary["cost"]
    assert cost["measured"] < cost["none"]


def test_v2v_preview_reads_the_message_and_decay_shapes_the_horizon(params):
    ctrl = MPC(params, 1.0, preview="v2v", preview_decay=0.5)
    obs = Observation.exact(X0)._replace(a_lead=2.0, v2v=V2VMessage(0.0, -1.0, 0.0))
    ctrl.act(obs)
    k = np.arange(ctrl.n)
    np.testing.assert_allclose(ctrl._lead, -np.exp(-k * params.dt / 0.5))
    ctrl.act(obs._replace(v2v=None))
    assert not ctrl._lead.any()


@pytest.mark.parametrize(
    "kwargs",
    [
        {"preview": "lidar"},
        {"preview": "measured", "preview_decay": 0.0},
        {"preview": "measured", "solver": "ipopt"},
    ],
)
def test_bad_preview_settings_are_refused(kwargs):
    with pytest.raises(UserInputError, match="preview"):
        MPCConfig(**kwargs)


def test_preview_refuses_the_riccati_method(params):
    with pytest.raises(UserInputError, match="dense"):
        MPC(params, 1.0, preview="measured", newton_method="riccati")
