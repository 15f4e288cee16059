"""The linear CACC: the law, its ACC fallback, and the platoon against its transfer function."""

import numpy as np
import pytest

from sumo_acc.controllers.cacc_linear import LinearCACC, LinearCACCConfig
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation, V2VMessage
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
from sumo_acc.sensor import SensorConfig
from sumo_acc.string_stability import discrete_acc_transfer, sinusoid_amplitude


def _obs(x, t=1.0, msg=None):
    x = np.asarray(x, dtype=float)
    return Observation(x, x, t, v2v=msg)


def test_law_and_fallback(params):
    cfg = LinearCACCConfig(k_p=0.3, k_d=0.6, k_ff=0.8, max_age=0.3)
    ctrl = LinearCACC(params, cfg)
    x = [0.4, -0.2, 0.1]
    fb = LinearACC(params, cfg.feedback(params.t_g))
    # fresh message: the feedback law plus the fed-forward acceleration
    u = ctrl.act(_obs(x, 1.0, V2VMessage(0.8, -0.5, -0.4)))
    assert u == pytest.approx(fb.act(_obs(x)) + 0.8 * -0.5, abs=1e-15)
    acc = LinearACC(params)
    assert ctrl.act(_obs(x, 1.0, None)) == acc.act(_obs(x))  # no message: the linear ACC
    assert ctrl.act(_obs(x, 1.0, V2VMessage(0.6, -0.5, -0.4))) == acc.act(_obs(x))  # stale
    assert ctrl.diagnostics()["fallback_steps"] == 2 and ctrl.diagnostics()["steps"] == 3
    with pytest.raises(UserInputError, match="LinearCACCConfig.k_d must be"):
        LinearCACCConfig(k_d=-1.0)


def _platoon(params, ctrls, lead, sensor=None):
    n = len(ctrls)
    kw = {} if sensor is None else {"sensor": sensor}
    scene = ComPlatoonScene(n, lead)
    with PlatoonLoop(scene, ctrls, [COMPlant(params) for _ in ctrls], params, **kw) as loop:
        return run_platoon(loop, (0.0, 0.0, 0.0), 20.0, n_steps=len(lead))


@pytest.mark.parametrize("w", [0.3, 1.0])
def test_platoon_gain_is_the_sampled_transfer_function(params, w):
    """Cars 2..5 scale a sinusoid by |G_d| with the feed-forward one V2V step late."""
    steps = 1500
    t = np.arange(steps) * params.dt
    lead = 0.5 * w * np.cos(w * (t + 0.5 * params.dt))  # a small speed sinusoid, unsaturated
    ctrls = [LinearCACC(params) for _ in range(5)]
    res = _platoon(params, ctrls, lead)
    assert sum(c.saturated for c in ctrls) == 0
    tail = t > 60.0
    amp = sinusoid_amplitude(t[tail], res.columns["v_ego"][:, tail], w)
    g = discrete_acc_transfer(
        np.array([w]), LinearCACCConfig().feedback(params.t_g), params, 0, 1.0, 1
    )
    np.testing.assert_allclose(amp[1:] / amp[:-1], abs(g[0]), rtol=1e-4)


def test_all_messages_lost_is_the_linear_acc(params):
    lead = np.concatenate([np.zeros(10), np.full(20, -1.0), np.zeros(70)])
    lossy = _platoon(
        params, [LinearCACC(params) for _ in range(3)], lead, SensorConfig(v2v_loss=1.0)
    )
    acc = _platoon(params, [LinearACC(params) for _ in range(3)], lead)
    np.testing.assert_array_equal(lossy.columns["u"], acc.columns["u"])
    # every message due (all but the first step's, before the 1-step latency) was lost
    assert all(s["v2v_lost"] == 100 - 1 for s in lossy.summaries.values())
