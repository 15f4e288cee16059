"""The batch-norm fix (docs/rl.md, "Batch normalisation"): the actor's objective through BN."""

import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG
from torch import nn

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.policies import LateActionQ, ObjectiveCritic, RewardCritic, batch_norm_eval
from sumo_acc.rl.train import build_model, make_env


def _model(tiny_config, overrides=None, **kw):
    cfg = tiny_config(**kw)
    env = make_env(ACCParams(), 1, None, cfg.seed)
    return build_model(cfg, env, policy_overrides=overrides), cfg


def _batch(n=64, seed=0):
    g = th.Generator().manual_seed(seed)
    obs = th.randn(n, 3, generator=g) * th.tensor([15.0, 5.0, 3.0])
    return obs, th.tanh(th.randn(n, 1, generator=g))


def _bn_buffers(module):
    return {k: v.clone() for k, v in module.state_dict().items() if "running_" in k}


def _shift_gradient(critic, obs, act):
    """d/d delta of the actor objective mean Q1(s, a + delta): the action level's gradient."""
    delta = th.zeros(1, requires_grad=True)
    critic.q1_forward(obs, act + delta).mean().backward()
    return float(delta.grad)


@pytest.mark.parametrize("reward_critic", [False, True])
@pytest.mark.parametrize("algo", ["ddpg", "td3"])
def test_objective_sees_the_action_level(tiny_config, algo, reward_critic):
    """Train mode (as in SB3's update) gives the eval-mode gradient of Q; SB3's own gives 0."""
    fixed, _ = _model(tiny_config, algo=algo, reward_critic=reward_critic)
    old, _ = _model(tiny_config, {"objective_bn_eval": False}, algo=algo)
    old.policy.load_state_dict(fixed.policy.state_dict(), strict=False)
    obs, act = _batch()
    fixed.policy.set_training_mode(False)
    reference = _shift_gradient(fixed.critic, obs, act)
    fixed.policy.set_training_mode(True)
    assert _shift_gradient(fixed.critic, obs, act) == pytest.approx(reference, rel=1e-5)
    assert abs(reference) > 1e-4  # a Q that depends on the action level at all
    if not reward_critic:  # the failure: BN removes the batch mean of W_a a, and its gradient
        old.policy.set_training_mode(True)
        assert abs(_shift_gradient(old.critic, obs, act)) < 1e-4 * abs(reference)


def test_objective_leaves_modes_and_statistics(tiny_config):
    model, _ = _model(tiny_config)
    critic = model.critic
    model.policy.set_training_mode(True)
    before = _bn_buffers(critic)
    obs, act = _batch()
    critic.q1_forward(obs, act)
    after = _bn_buffers(critic)
    assert all(th.equal(before[k], after[k]) for k in before)
    assert all(m.training for m in critic.modules())
    critic(obs, act)  # the TD loss's forward still normalises by the batch and tracks it
    assert not th.equal(before["qf0.1.running_mean"], critic.state_dict()["qf0.1.running_mean"])


def test_batch_norm_eval_restores_each_layer():
    net = nn.Sequential(nn.BatchNorm1d(2), nn.BatchNorm1d(2))
    net[1].eval()
    with batch_norm_eval(net):
        assert not any(m.training for m in net)
    assert [m.training for m in net] == [True, False]


@pytest.mark.parametrize("reward_critic", [False, True])
def test_target_networks_follow_online_statistics(tiny_config, reward_critic):
    """After SB3's updates the target nets are in eval mode with the online BN statistics."""
    model, _ = _model(tiny_config, reward_critic=reward_critic)
    model.learn(400)
    assert isinstance(model.critic, RewardCritic if reward_critic else ObjectiveCritic)
    for online, target in ((model.actor, model.actor_target), (model.critic, model.critic_target)):
        assert not any(m.training for m in target.modules())
        live, copy = _bn_buffers(online), _bn_buffers(target)
        assert live.keys() == copy.keys() and live
        assert all(th.equal(live[k], copy[k]) for k in live)
        assert int(online.state_dict()[next(k for k in live if "mean" in k)].abs().sum() > 0)


def test_save_load_keeps_the_objective_option(tiny_config, tmp_path):
    model, _ = _model(tiny_config, {"objective_bn_eval": False})
    model.save(tmp_path / "m.zip")
    loaded = DDPG.load(tmp_path / "m.zip", device="cpu")
    assert loaded.critic.objective_bn_eval is False
    assert loaded.critic_target.objective_bn_eval is False


def test_paper_recipe_tiny_budget_has_no_divergence_markers(tiny_config):
    """The paper's defaults (BN on) for a few thousand transitions: Q inside its bounds.

    Rewards are in [-1, 0], so every Q lies in [-1 / (1 - gamma), 0]; the actor is not pinned
    at a tanh bound; the deterministic validation cost is finite.
    """
    from sumo_acc.rl.evaluation import episode_costs, sb3_batch_policy, validation_states

    model, cfg = _model(tiny_config, total_steps=2000, learning_starts=500)
    model.learn(cfg.total_steps)
    data = model.replay_buffer.sample(512)
    model.policy.set_training_mode(False)
    with th.no_grad():
        act = model.actor(data.observations)
        q = model.critic.q1_forward(data.observations, act)
    bound = 1.0 / (1.0 - cfg.gamma)
    assert float(q.min()) >= -1.05 * bound and float(q.max()) <= 0.05 * bound
    assert float((act.abs() > 0.99).float().mean()) < 0.5
    cost = episode_costs(sb3_batch_policy(model), validation_states(2))
    assert np.all(np.isfinite(cost))


def test_bn_layout_is_checked_recorded_and_defaults_to_all_for_old_files():
    with pytest.raises(UserInputError, match="bn_layout.*all, ddpg.*'late'"):
        TrainConfig(bn_layout="late")  # type: ignore[arg-type]
    data = TrainConfig(bn_layout="ddpg").to_dict()
    assert data["bn_layout"] == "ddpg" and TrainConfig.from_dict(data).bn_layout == "ddpg"
    del data["bn_layout"]  # a config.json written before the field: BN after every layer
    assert TrainConfig.from_dict(data).bn_layout == "all"


def test_ddpg_layout_never_normalises_the_action(tiny_config):
    """Lillicrap's critic: its BN statistics and its action gradient do not see the batch's actions.

    With BN on the state path only, a train-mode forward moves the running statistics the same
    whatever the actions, and SB3's own train-mode objective (``objective_bn_eval=False``) keeps
    a non-zero gradient of the action level (the "all" layout's is 0, see above).
    """
    model, _ = _model(tiny_config, {"objective_bn_eval": False}, bn_layout="ddpg")
    critic = model.critic
    assert isinstance(critic.q_networks[0], LateActionQ)
    assert len([m for m in critic.modules() if isinstance(m, nn.BatchNorm1d)]) == 1
    model.policy.set_training_mode(True)
    obs, act = _batch()
    start = {k: v.clone() for k, v in critic.state_dict().items()}  # not views of the live ones
    stats = []
    for actions in (act, -act.flip(0)):
        critic.load_state_dict(start)
        critic(obs, actions)
        stats.append(_bn_buffers(critic))
    assert stats[0].keys() and all(th.equal(stats[0][k], stats[1][k]) for k in stats[0])
    assert not th.equal(stats[0]["qf0.state.1.running_mean"], start["qf0.state.1.running_mean"])
    assert abs(_shift_gradient(critic, obs, act)) > 1e-4


def test_save_load_keeps_the_bn_layout(tiny_config, tmp_path):
    model, _ = _model(tiny_config, bn_layout="ddpg")
    obs, act = _batch()
    model.policy.set_training_mode(False)
    model.save(tmp_path / "m.zip")
    loaded = DDPG.load(tmp_path / "m.zip", device="cpu")
    loaded.policy.set_training_mode(False)
    for critic in (loaded.critic, loaded.critic_target):
        assert isinstance(critic.q_networks[0], LateActionQ)
    with th.no_grad():
        assert th.equal(loaded.critic.q1_forward(obs, act), model.critic.q1_forward(obs, act))
