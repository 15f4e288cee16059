import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG
from torch import nn

from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.rl.policies import ScaledAdam, ScaledObs
from sumo_acc.rl.train import build_model, make_env


def _model(tiny_config, **kw):
    cfg = tiny_config(**kw)
    return build_model(cfg, make_env(ACCParams(), 1, None, cfg.seed)), cfg


def _count(module, kind):
    return sum(isinstance(m, kind) for m in module.modules())


@pytest.mark.parametrize("algo", ["ddpg", "td3"])
def test_batch_norm_between_hidden_layers(tiny_config, algo):
    model, _ = _model(tiny_config, algo=algo)
    mu = model.policy.actor.mu
    assert [type(m) for m in mu] == [
        nn.Linear,
        nn.BatchNorm1d,
        nn.ReLU,
        nn.Linear,
        nn.BatchNorm1d,
        nn.ReLU,
        nn.Linear,
        nn.Tanh,
    ]
    n_critics = 1 if algo == "ddpg" else 2
    assert _count(model.policy.critic, nn.BatchNorm1d) == 2 * n_critics
    assert _count(model.policy.critic_target, nn.BatchNorm1d) == 2 * n_critics
    # the replaced networks are the ones the optimizer trains
    opt_params = {id(p) for g in model.policy.critic.optimizer.param_groups for p in g["params"]}
    assert {id(p) for p in model.policy.critic.q_networks[0].parameters()} <= opt_params


def test_batch_norm_off(tiny_config):
    model, _ = _model(tiny_config, batch_norm=False)
    assert _count(model.policy, nn.BatchNorm1d) == 0
    assert [m.out_features for m in model.policy.actor.mu if isinstance(m, nn.Linear)] == [
        64,
        64,
        1,
    ]


def test_save_load_keeps_batch_norm_statistics(tiny_config, tmp_path):
    model, _ = _model(tiny_config)
    model.learn(600)
    bn = model.policy.actor.mu[1]
    assert int(bn.num_batches_tracked) > 0
    assert not np.allclose(bn.running_mean.numpy(), 0.0)
    model.save(tmp_path / "m.zip")
    loaded = DDPG.load(tmp_path / "m.zip", device="cpu")
    for name in ("actor", "critic", "actor_target", "critic_target"):
        a = dict(getattr(model.policy, name).named_buffers())
        b = dict(getattr(loaded.policy, name).named_buffers())
        assert a.keys() == b.keys() and any("running_var" in k for k in a)
        for k in a:
            assert th.equal(a[k], b[k]), (name, k)
    obs = np.random.default_rng(1).uniform([-5, -5, -3], [5, 5, 2], (64, 3)).astype(np.float32)
    np.testing.assert_array_equal(
        model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0]
    )


def test_target_networks_get_running_statistics(tiny_config):
    model, _ = _model(tiny_config)
    model.learn(600)
    a = model.policy.actor.mu[1].running_mean
    t = model.policy.actor_target.mu[1].running_mean
    assert th.equal(a, t)  # SB3 copies BN statistics to the targets every update


def test_separate_actor_learning_rate(tiny_config):
    model, cfg = _model(tiny_config, critic_lr=1e-3, actor_lr=1e-4)
    model.learn(400)  # SB3 rewrites every optimizer's lr before each update
    actor_opt, critic_opt = model.policy.actor.optimizer, model.policy.critic.optimizer
    assert isinstance(actor_opt, ScaledAdam)
    assert critic_opt.param_groups[0]["lr"] == pytest.approx(1e-3)
    assert actor_opt.lr_scale * actor_opt.param_groups[0]["lr"] == pytest.approx(1e-4)


def test_scaled_adam_is_adam_with_scaled_lr():
    th.manual_seed(0)
    a = nn.Linear(3, 2)
    b = nn.Linear(3, 2)
    b.load_state_dict(a.state_dict())
    opt_a = ScaledAdam(a.parameters(), lr=1e-3, lr_scale=0.1)
    opt_b = th.optim.Adam(b.parameters(), lr=1e-4)
    x = th.randn(16, 3)
    for _ in range(5):
        for net, opt in ((a, opt_a), (b, opt_b)):
            opt.zero_grad()
            net(x).pow(2).sum().backward()
            opt.step()
    for pa, pb in zip(a.parameters(), b.parameters(), strict=True):
        th.testing.assert_close(pa, pb)
    assert opt_a.param_groups[0]["lr"] == 1e-3  # the stored lr is left as SB3 wrote it


def test_scaled_obs_divides_by_scales():
    from gymnasium import spaces

    fe = ScaledObs(spaces.Box(-1, 1, (3,)), scale=(15.0, 5.0, 3.0))
    out = fe(th.tensor([[15.0, -5.0, 3.0]]))
    th.testing.assert_close(out, th.tensor([[1.0, -1.0, 1.0]]))
    with pytest.raises(ValueError, match="positive"):
        ScaledObs(spaces.Box(-1, 1, (3,)), scale=(1.0, 0.0, 1.0))


def test_exploration_noise_in_action_units(tiny_config):
    model, cfg = _model(tiny_config, noise_std=0.02)
    # 0.02 m/s^2 on u in [-3, 2] is 0.008 on the normalised action in [-1, 1]
    np.testing.assert_allclose(model.action_noise._sigma, [0.02 * 2 / 5])


def test_lr_decay_follows_sb3_schedule(tiny_config):
    model, cfg = _model(tiny_config, lr_decay=True, total_steps=600)
    model.learn(600)  # progress remaining -> 0: both rates decayed to (near) 0
    critic_lr = model.policy.critic.optimizer.param_groups[0]["lr"]
    assert 0.0 <= critic_lr < 1e-5
    assert model.policy.actor.optimizer.lr_scale == pytest.approx(cfg.actor_lr / cfg.critic_lr)


def test_ou_noise_has_the_configured_stationary_std_and_correlation(tiny_config):
    from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise

    model, cfg = _model(tiny_config, noise_type="ou", noise_std=0.25, noise_corr_s=0.5)
    noise = model.action_noise
    assert isinstance(noise, OrnsteinUhlenbeckActionNoise)
    np.random.seed(0)  # SB3's OU draws from numpy's global generator
    x = np.array([noise()[0] for _ in range(100_000)])
    sigma = 0.25 * 2 / 5  # [action units]
    rho = 1 - 0.1 / 0.5  # AR(1) coefficient 1 - theta dt
    assert x[1000:].std() == pytest.approx(sigma, rel=0.05)
    assert np.corrcoef(x[1000:-1], x[1001:])[0, 1] == pytest.approx(rho, abs=0.02)


def test_n_step_returns_use_sb3_n_step_buffer(tiny_config):
    from stable_baselines3.common.buffers import NStepReplayBuffer

    model, _ = _model(tiny_config, n_step=3)
    assert isinstance(model.replay_buffer, NStepReplayBuffer) and model.replay_buffer.n_steps == 3
    model.learn(300)
    assert model.num_timesteps == 300


@pytest.mark.parametrize("dead_zone", [0.0, 0.3])
def test_pinned_actor_gives_u_zero_at_equilibrium_before_and_after_training(
    tiny_config, tmp_path, dead_zone
):
    from sumo_acc.controllers import make_controller
    from sumo_acc.rl.policies import PinnedMLP

    params = ACCParams()
    model, _ = _model(
        tiny_config, pin_equilibrium=True, batch_norm=False, total_steps=400, dead_zone=dead_zone
    )
    assert isinstance(model.policy.actor.mu, PinnedMLP)
    for _ in range(2):
        action, _ = model.predict(np.zeros(3, dtype=np.float32), deterministic=True)
        assert params.action_to_u(float(action[0])) == pytest.approx(0.0, abs=1e-6)
        model.learn(400)
    model.save(tmp_path / "pinned.zip")
    ctrl = make_controller(DRLConfig(agent=tmp_path / "pinned.zip"))
    assert ctrl.act(Observation.exact(np.zeros(3))) == pytest.approx(0.0, abs=1e-6)
    # the numpy actor (offset folded into the last bias) is the torch actor
    obs = np.random.default_rng(0).uniform(-5, 5, (50, 3)).astype(np.float32)
    torch_a, _ = DDPG.load(tmp_path / "pinned.zip", device="cpu").predict(obs, deterministic=True)
    np.testing.assert_allclose(ctrl.actor(obs)[:, 0], torch_a[:, 0], atol=1e-5)


def test_reward_critic_adds_the_env_reward_exactly(tiny_config):
    from sumo_acc.envs.com_env import CarFollowingEnv
    from sumo_acc.rl.policies import RewardCritic

    model, _ = _model(tiny_config, reward_critic=True, batch_norm=False)
    critic = model.policy.critic
    assert isinstance(critic, RewardCritic) and isinstance(model.policy.critic_target, RewardCritic)
    env = CarFollowingEnv()
    rng = np.random.default_rng(1)
    obs_l, act_l, rew_l = [], [], []
    obs, _ = env.reset(seed=1)
    for _ in range(300):
        action = rng.uniform(-1.2, 1.2, size=1).astype(np.float32)  # also outside [-1, 1]
        nxt, reward, _, truncated, _ = env.step(action)
        obs_l.append(obs), act_l.append(action), rew_l.append(reward)
        obs = env.reset()[0] if truncated else nxt
    with th.no_grad():
        r = critic.reward(th.as_tensor(np.array(obs_l)), th.as_tensor(np.array(act_l)))
    np.testing.assert_allclose(r.numpy()[:, 0], rew_l, rtol=1e-5, atol=1e-6)
    # Q = r + the learned head, for both the full forward and the actor's q1_forward
    o, a = th.as_tensor(np.array(obs_l[:5])), th.as_tensor(np.array(act_l[:5]))
    with th.no_grad():
        head = super(RewardCritic, critic).q1_forward(o, a)
        np.testing.assert_allclose(critic.q1_forward(o, a), head + critic.reward(o, a), rtol=1e-6)
        np.testing.assert_allclose(critic(o, a)[0], head + critic.reward(o, a), rtol=1e-6)
    model.learn(400)  # trains through SB3's own update


def test_cost_terms_agree_between_numpy_and_torch():
    from sumo_acc.model import cost_terms

    p = ACCParams()
    e, u, a = np.array([3.0, -1.0]), np.array([0.5, -2.5]), np.array([-0.3, 1.0])
    ref = cost_terms(e, u, a, p)
    got = cost_terms(th.tensor(e), th.tensor(u), th.tensor(a), p)
    for x, y in zip(ref, got, strict=True):
        np.testing.assert_allclose(y.numpy(), x, rtol=1e-12)


def test_dead_zone_is_a_continuous_leaky_soft_threshold():
    from sumo_acc.rl.policies import PinnedMLP

    inner = nn.Sequential(nn.Linear(1, 1, bias=False))
    with th.no_grad():
        inner[0].weight.fill_(1.0)  # h(x) = x, h(0) = 0
    mu = PinnedMLP(inner, a_eq=0.2, dead_zone=0.5, leak=0.1)
    x = th.tensor([[-2.0], [-0.5], [0.25], [0.5], [1.5]])
    z = th.tensor([[-1.55], [-0.05], [0.025], [0.05], [1.05]])  # slope 0.1 inside, 1 outside
    th.testing.assert_close(mu(x), th.tanh(z + np.arctanh(0.2)))
