"""Batch norm in the JAX backend against the SB3 backend's (docs/rl.md, "Batch norm in JAX")."""

import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.logger import configure

from sumo_acc.cli import main
from sumo_acc.controllers.drl import numpy_actor
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.jax_backend import (
    JAX_STATE,
    Batch,
    Schedule,
    build_policy,
    initial_carry,
    load_carry,
)
from sumo_acc.rl.jax_bn import TORCH_BN_EPS, TORCH_BN_MOMENTUM, TorchBatchNorm, bn_update
from sumo_acc.rl.jax_policy import from_sb3, to_sb3
from sumo_acc.rl.train import EVAL_CSV, build_model, make_env

P = ACCParams()
VARIANTS = {
    "paper": dict(batch_size=64, learning_starts=0),
    "reward-critic": dict(batch_size=32, learning_starts=0, reward_critic=True, tau=0.05),
}


def test_batch_norm_layer_is_torchs_in_train_and_eval_mode():
    rng = np.random.default_rng(0)
    x = rng.normal(2.0, 3.0, size=(16, 5)).astype(np.float32)
    torch_bn = th.nn.BatchNorm1d(5)
    assert (torch_bn.momentum, torch_bn.eps) == (TORCH_BN_MOMENTUM, TORCH_BN_EPS)
    with th.no_grad():
        torch_bn.weight.copy_(th.as_tensor(rng.uniform(0.5, 2, 5).astype(np.float32)))
        torch_bn.bias.copy_(th.as_tensor(rng.normal(size=5).astype(np.float32)))
    layer = TorchBatchNorm()
    variables = layer.init(jax.random.PRNGKey(0), jnp.asarray(x))
    variables = {
        "params": {
            "scale": jnp.asarray(torch_bn.weight.detach().numpy()),
            "bias": jnp.asarray(torch_bn.bias.detach().numpy()),
        },
        "batch_stats": variables["batch_stats"],
    }
    for _ in range(3):  # the running statistics move from their initial 0 and 1
        y, new = layer.apply(variables, jnp.asarray(x), train=True, mutable="batch_stats")
        variables = {**variables, "batch_stats": new["batch_stats"]}
        y_torch = torch_bn.train()(th.as_tensor(x)).detach().numpy()
        np.testing.assert_allclose(np.asarray(y), y_torch, rtol=1e-5, atol=1e-5)
        x = x * 1.5 + 1.0
    stats = variables["batch_stats"]
    np.testing.assert_allclose(stats["mean"], torch_bn.running_mean.numpy(), rtol=1e-6)
    np.testing.assert_allclose(stats["var"], torch_bn.running_var.numpy(), rtol=1e-6)
    y_eval = layer.apply(variables, jnp.asarray(x))  # eval mode by default, as SB3's predict
    expected = torch_bn.eval()(th.as_tensor(x)).detach().numpy()
    np.testing.assert_allclose(np.asarray(y_eval), expected, rtol=1e-5, atol=1e-5)


def _fill_replay(model, env, n=300):
    """SB3's replay filled with real env transitions under random actions."""
    rng = np.random.default_rng(1)
    obs = env.reset()
    for _ in range(n):
        action = rng.uniform(-1, 1, size=(1, 1)).astype(np.float32)
        nxt, reward, done, infos = env.step(action)
        real_next = infos[0]["terminal_observation"][None] if done[0] else nxt
        model.replay_buffer.add(obs, real_next, action, reward, done, infos)
        obs = nxt
    return model.replay_buffer


def _pair(config):
    """An SB3 model and JAX train states holding the same weights and statistics."""
    env = make_env(P, 1, None, 0)
    model = build_model(config, env, P)
    model.set_logger(configure(None, [""]))
    policy, _ = build_policy(config, P)
    template = {
        "actor": policy.actor_state.params,
        "actor_target": policy.actor_state.target_params,
        "qf": policy.qf_state.params,
        "qf_target": policy.qf_state.target_params,
    }
    trees = from_sb3(model.policy, template)
    actor = policy.actor_state.replace(params=trees["actor"], target_params=trees["actor_target"])
    critic = policy.qf_state.replace(params=trees["qf"], target_params=trees["qf_target"])
    return env, model, template, actor, critic


def _ours(actor, critic):
    return {
        "actor": actor.params,
        "actor_target": actor.target_params,
        "qf": critic.params,
        "qf_target": critic.target_params,
    }


def _function(name, actor, critic, batch):
    """Network ``name`` (its variables as argument) on the batch in eval mode, as numpy."""
    if name.startswith("actor"):
        return lambda v: np.asarray(actor.apply_fn(v, batch.obs))
    return lambda v: np.asarray(critic.apply_fn(v, batch.obs, batch.act))


def _check_step(ours, after, before, actor, critic, batch):
    """Running statistics equal to float tolerance; weights compared as functions (Adam)."""
    for name in ours:
        for a, b in zip(
            jax.tree.leaves(ours[name]["batch_stats"]),
            jax.tree.leaves(after[name]["batch_stats"]),
            strict=True,
        ):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-5, atol=1e-6)
        f = _function(name, actor, critic, batch)
        moved = np.max(np.abs(f(after[name]) - f(before[name])))
        assert moved > 0, name
        np.testing.assert_allclose(
            f(ours[name]), f(after[name]), rtol=0, atol=2e-2 * moved + 1e-7, err_msg=name
        )


@pytest.mark.parametrize("variant", VARIANTS, ids=list(VARIANTS))
def test_bn_update_equals_sb3_on_the_same_batch(tiny_config, variant):
    """Same weights and statistics, same batch: SB3's DDPG.train and bn_update give one step."""
    config = tiny_config(batch_norm=True, **VARIANTS[variant])
    env, model, template, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    before = from_sb3(model.policy, template)
    for k in range(3):
        np.random.seed(100 + k)
        idx = np.random.randint(0, buf.pos, size=config.batch_size)
        batch = Batch(
            jnp.asarray(buf.observations[idx, 0]),
            jnp.asarray(buf.actions[idx, 0]),
            jnp.asarray(buf.rewards[idx, 0]),
            jnp.asarray(buf.next_observations[idx, 0]),
        )
        np.random.seed(100 + k)  # SB3 samples the same indices
        model.train(gradient_steps=1, batch_size=config.batch_size)
        actor, critic, losses = bn_update(actor, critic, batch, config.gamma, config.tau)
        logged = model.logger.name_to_value
        # SBX's critic loss is 0.5 * MSE, SB3's the MSE
        assert 2 * float(losses[0]) == pytest.approx(logged["train/critic_loss"], rel=1e-5)
        assert float(losses[1]) == pytest.approx(logged["train/actor_loss"], rel=1e-5, abs=1e-7)
        after = from_sb3(model.policy, template)
        _check_step(_ours(actor, critic), after, before, actor, critic, batch)
        before = after
    env.close()


def test_targets_copy_the_statistics_or_soft_update_them(tiny_config):
    config = tiny_config(batch_norm=True, learning_starts=0, tau=0.01)
    env, model, _, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    batch = Batch(
        *(jnp.asarray(a[:64, 0]) for a in (buf.observations, buf.actions, buf.rewards))
        + (jnp.asarray(buf.next_observations[:64, 0]),)
    )
    hard = bn_update(actor, critic, batch, config.gamma, config.tau)
    soft = bn_update(actor, critic, batch, config.gamma, config.tau, soft_stats=True)
    for old, h, s in zip((actor, critic), hard[:2], soft[:2], strict=True):
        old_t = jax.tree.leaves(old.target_params["batch_stats"])
        for online, target, soft_target, o in zip(
            jax.tree.leaves(h.params["batch_stats"]),
            jax.tree.leaves(h.target_params["batch_stats"]),
            jax.tree.leaves(s.target_params["batch_stats"]),
            old_t,
            strict=True,
        ):
            assert np.array_equal(online, target)  # SB3's polyak_update(..., 1.0)
            np.testing.assert_allclose(soft_target, o + config.tau * (online - o), rtol=1e-6)
            assert not np.array_equal(online, o)
    env.close()


def test_exported_actor_is_the_jax_actor_in_eval_mode(tiny_config):
    """After updates (statistics away from 0 and 1) the numpy actor equals the JAX forward."""
    config = tiny_config(batch_norm=True, learning_starts=0)
    env, model, _, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    rng = np.random.default_rng(3)
    for _ in range(5):
        idx = rng.integers(0, buf.pos, size=config.batch_size)
        batch = Batch(
            *(
                jnp.asarray(a[idx, 0])
                for a in (buf.observations, buf.actions, buf.rewards, buf.next_observations)
            )
        )
        actor, critic, _ = bn_update(actor, critic, batch, config.gamma, config.tau)
    stats = np.concatenate([np.ravel(a) for a in jax.tree.leaves(actor.params["batch_stats"])])
    assert not np.allclose(stats, np.round(stats))  # no longer the initial zeros and ones
    to_sb3(model.policy, actor.params, critic.params)
    obs = rng.uniform(-5, 5, size=(50, 3)).astype(np.float32)
    ours = np.asarray(actor.apply_fn(actor.params, jnp.asarray(obs)))
    np.testing.assert_allclose(numpy_actor(model.policy)(obs), ours, rtol=1e-5, atol=1e-6)
    sb3_action, _ = model.predict(obs, deterministic=True)  # SB3's eval-mode rollout action
    np.testing.assert_allclose(sb3_action, ours, rtol=1e-5, atol=1e-6)
    env.close()


def _train(out, seed):
    args = ["train", "--backend", "jax", "--batch-norm", "--out", str(out), "--seed", str(seed)]
    args += ["--steps", "800", "--learning-starts", "200", "--eval-every", "400", "--n-val", "2"]
    args += ["--buffer-size", "2000", "--train-freq", "4", "--no-progress", "--no-tensorboard"]
    assert main(args) == 0
    config = TrainConfig.from_dict(json.loads((out / "config.json").read_text()))
    policy, key = build_policy(config, P)
    carry = load_carry(out / JAX_STATE, initial_carry(policy, key, Schedule.of(config, P)))
    return jax.tree.leaves(carry), (out / EVAL_CSV).read_text()


def test_batch_norm_run_same_seed_is_bit_identical(tmp_path):
    a, csv_a = _train(tmp_path / "a", 3)
    b, csv_b = _train(tmp_path / "b", 3)
    c, _ = _train(tmp_path / "c", 4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert [r.split(",")[2] for r in csv_a.splitlines()] == [
        r.split(",")[2] for r in csv_b.splitlines()
    ]
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))
