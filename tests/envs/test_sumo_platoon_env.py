"""The SUMO PettingZoo platoon: PettingZoo's API test, equality with the SUMO platoon loop."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.envs.platoon_env import V2V_NONE_AGE
from sumo_acc.envs.sumo_platoon_env import SumoPlatoonParallelEnv
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.paths import project_root
from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode

ROUTE = project_root() / "routes" / "platoon5.rou.xml"


@pytest.mark.parametrize("v2v", [False, True])
def test_parallel_api(v2v):
    env = SumoPlatoonParallelEnv(ROUTE, v2v=v2v)
    try:
        parallel_api_test(env, num_cycles=30)
    finally:
        env.close()


def _u_to_action(u, p):
    return np.array([(2 * u - p.u_max - p.u_min) / (p.u_max - p.u_min)])


def test_linear_actions_reproduce_the_sumo_platoon():
    """Agents acting as the linear ACC give sumo_platoon_episode's commands and costs."""
    p = ACCParams()
    env = SumoPlatoonParallelEnv(ROUTE, params=p, v2v=True)
    assert env.possible_agents == list(load_platoon(ROUTE).vehicles)
    law = LinearACC(p)
    obs, _ = env.reset(seed=3)
    us, costs = [], []
    while env.agents:
        act = {
            a: _u_to_action(law.act(Observation.exact(o[:3].astype(np.float64))), p)
            for a, o in obs.items()
        }
        obs, rew, term, trunc, info = env.step(act)
        us.append([info[a]["u"] for a in env.possible_agents])
        costs.append([info[a]["cost"] for a in env.possible_agents])
    env.close()
    ref = sumo_platoon_episode(ROUTE, [LinearACC(p) for _ in range(5)], seed=3)
    np.testing.assert_allclose(np.array(us).T, ref.columns["u"], atol=1e-5)
    np.testing.assert_allclose(np.array(costs).T, ref.columns["cost"], atol=1e-5)
    assert trunc["ego"] and not term["ego"]


def test_a_human_leader_sends_no_v2v(tmp_path):
    """In mixed traffic a human changing in front of a car is its leader and sends nothing."""
    text = (project_root() / "routes" / "mixed5.rou.xml").read_text()
    net = project_root() / "networks" / "highway.net.xml"
    text = text.replace('value="../networks/highway.net.xml"', f'value="{net}"')
    text = text.replace('<param key="duration" value="600"/>', '<param key="duration" value="90"/>')
    route = tmp_path / "mixed.rou.xml"
    route.write_text(text)
    p = ACCParams()
    env = SumoPlatoonParallelEnv(route, params=p, v2v=True)
    law = LinearACC(p)
    obs, _ = env.reset(seed=0)
    seen = False
    while env.agents:
        act = {
            a: _u_to_action(law.act(Observation.exact(o[:3].astype(np.float64))), p)
            for a, o in obs.items()
        }
        obs, *_ = env.step(act)
        assert env.scene is not None
        ids = env.scene.leaders[-1]
        for i, a in enumerate(env.possible_agents):
            if ids[i].startswith(("h", "hf")):
                seen = True
                assert obs[a][4] == V2V_NONE_AGE
    env.close()
    assert seen


def test_shared_policy_wrapper_steps_the_sumo_platoon():
    from sumo_acc.envs.platoon_env import SharedPolicyVecEnv

    vec = SharedPolicyVecEnv(SumoPlatoonParallelEnv(ROUTE))
    obs = vec.reset()
    assert obs.shape == (5, 3)
    for _ in range(3):
        obs, rew, done, info = vec.step(np.zeros((5, 1), dtype=np.float32))
    assert obs.shape == (5, 3) and rew.shape == (5,) and not done.any()
    vec.close()
