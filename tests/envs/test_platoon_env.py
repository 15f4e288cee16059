"""The PettingZoo platoon: PettingZoo's API test, the loop's dynamics, SB3 through the wrapper."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.envs.platoon_env import PlatoonParallelEnv, SharedPolicyVecEnv
from sumo_acc.observation import Observation
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.sensor import SensorConfig


@pytest.mark.parametrize("v2v", [False, True])
def test_parallel_api(v2v):
    parallel_api_test(PlatoonParallelEnv(n=3, v2v=v2v), num_cycles=50)


def test_linear_actions_reproduce_the_platoon_loop(params):
    """Agents acting as the linear ACC give run_platoon's commands and costs."""
    dist = LeadDisturbance("dip", depth=2.0, start=1.0, length=4.0)
    env = PlatoonParallelEnv(n=3, disturbance=dist, params=params)
    obs, _ = env.reset(seed=0)
    law = LinearACC(params)
    costs, us = [], []
    while env.agents:
        u = {a: law.act(Observation.exact(o.astype(np.float64))) for a, o in obs.items()}
        act = {
            a: np.array([(2 * v - params.u_max - params.u_min) / (params.u_max - params.u_min)])
            for a, v in u.items()
        }
        obs, rew, term, trunc, info = env.step(act)
        costs.append([info[a]["cost"] for a in sorted(info)])
        us.append([info[a]["u"] for a in sorted(info)])
    lead = dist.accelerations(20.0, params.dt, params.n_steps)
    ctrls = [LinearACC(params) for _ in range(3)]
    with PlatoonLoop(
        ComPlatoonScene(3, lead), ctrls, [COMPlant(params) for _ in range(3)], params
    ) as lp:
        ref = run_platoon(lp, (0.0, 0.0, 0.0), 20.0)
    # float32 observations: the commands agree to float32 rounding
    np.testing.assert_allclose(np.array(us).T, ref.columns["u"], atol=1e-5)
    np.testing.assert_allclose(np.array(costs).T, ref.columns["cost"], atol=1e-5)
    assert trunc["car1"] and not term["car1"]


def test_v2v_observation_carries_the_predecessor_acceleration(params):
    env = PlatoonParallelEnv(n=2, v2v=True, sensor=SensorConfig(v2v_delay=0.2))
    obs, _ = env.reset(seed=1)
    assert obs["car2"][4] == 10.0  # nothing received yet
    own = []
    for _ in range(3):
        obs, *_ = env.step({a: np.array([0.6]) for a in env.agents})  # u = 1 m/s^2
        own.append(obs["car1"][2])
    # car 2 holds car 1's message sent at t = 0.1 s, 0.2 s old: car 1's acceleration then
    assert obs["car2"][4] == pytest.approx(0.2, abs=1e-6)
    assert obs["car2"][3] == own[0] > 0.0


def test_shared_policy_training_with_sb3(params):
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_checker import check_env  # noqa: F401 (SB3 present)

    vec = SharedPolicyVecEnv(PlatoonParallelEnv(n=3))
    model = PPO("MlpPolicy", vec, n_steps=32, batch_size=48, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=96 * 3)
    obs = vec.reset()
    assert obs.shape == (3, 3)
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (3, 1)
    for _ in range(params.n_steps):  # runs through SB3's auto-reset
        obs, rew, done, info = vec.step(action)
    assert done.all() and "terminal_observation" in info[0]
