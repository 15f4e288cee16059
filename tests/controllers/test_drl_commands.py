"""The DRL controller of an agent that sees the commands in flight (docs/rl.md, robust agent)."""

import json

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from sumo_acc.controllers.drl import DRLController, default_agent_path
from sumo_acc.envs.com_env import CarFollowingEnv
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation, ObservationBatch
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.rl import TrainConfig
from sumo_acc.rl.evaluation import validation_states
from sumo_acc.rl.randomisation import delayed_costs
from sumo_acc.rl.train import build_model

P = ACCParams()
K = 3


@pytest.fixture(scope="module")
def agent(tmp_path_factory):
    """An (untrained) SB3 agent whose observation is [e, e_v, a] and the last K commands."""
    cfg = TrainConfig(obs_commands=K, batch_norm=False, pin_equilibrium=True, hidden=(16,))
    env = DummyVecEnv([lambda: CarFollowingEnv(P, config={"obs_commands": K})])
    model = build_model(cfg, env, P)
    path = tmp_path_factory.mktemp("drl_commands") / "agent.zip"
    model.save(path)
    return path


class Stripped:
    """Forwards to a DRL controller, hiding the observation's commands (a wrapper's view)."""

    observation_commands = 0

    def __init__(self, inner: DRLController) -> None:
        self.inner, self.name = inner, "stripped"

    def reset(self) -> None:
        self.inner.reset()

    def act(self, obs: Observation) -> float:
        return self.inner.act(obs._replace(commands=np.zeros(0)))

    def diagnostics(self) -> dict:
        return self.inner.diagnostics()


@pytest.mark.parametrize("delay", [0.0, 0.2, 0.35])
def test_the_loop_equals_the_training_validation(agent, delay: float) -> None:
    """The controller in the loop scores the episodes of the robust validation."""
    states = validation_states(3)
    ctrl = DRLController(agent, P)
    loop = [com_episode(ctrl, x0, COMConfig(delay=delay)).summary["cost"] for x0 in states]
    np.testing.assert_allclose(loop, delayed_costs(ctrl.actor, states, P, delay, K), rtol=1e-5)


def test_without_observed_commands_it_uses_the_ones_it_issued(agent) -> None:
    x0 = [-4.0, 1.0, 0.5]
    observed = com_episode(DRLController(agent, P), x0).summary["cost"]
    issued = com_episode(Stripped(DRLController(agent, P)), x0).summary["cost"]
    assert issued == observed


def test_batch_equals_single(agent) -> None:
    ctrl = DRLController(agent, P)
    states = validation_states(4)
    cmds = np.random.default_rng(0).uniform(-2, 1, (4, K))
    batch = ObservationBatch(states, states, 0.0, *([np.full(4, np.nan)] * 3), cmds, (None,) * 4)
    single = [ctrl.act(batch.row(i)) for i in range(4)]
    np.testing.assert_allclose(ctrl.act_batch(batch), single, rtol=1e-12)


def test_metadata_must_declare_the_same_commands(agent) -> None:
    meta = agent.with_suffix(".json")
    meta.write_text(json.dumps({"hyper_parameters": {"obs_commands": K + 1}}))
    try:
        with pytest.raises(UserInputError, match="obs_commands"):
            DRLController(agent, P)
    finally:
        meta.unlink()


def test_the_shipped_agents_see_no_commands() -> None:
    assert DRLController(default_agent_path(), P).observation_commands == 0


def test_the_safety_filter_asks_for_its_agents_commands(agent) -> None:
    """drl-safe forwards the window, so its agent observes the filtered commands actually sent."""
    from sumo_acc.controllers.drl_safe import DRLSafe, DRLSafeConfig

    safe = DRLSafe(DRLController(agent, P), P, DRLSafeConfig(horizon=2.0))
    assert safe.observation_commands == K
    plain = DRLSafe(DRLController(None, P), P, DRLSafeConfig(horizon=2.0))
    assert plain.observation_commands == 0
