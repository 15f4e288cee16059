"""Batch norm in the JAX backend against the SB3 backend's (docs/rl.md, "Batch norm in JAX")."""

import copy
import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.logger import configure

from sumo_acc.cli import main
from sumo_acc.controllers.drl import load_actor, numpy_actor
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
from sumo_acc.rl.jax_bn import (
    TORCH_BN_EPS,
    TORCH_BN_MOMENTUM,
    TorchBatchNorm,
    actor_update,
    bn_names,
    bn_update,
    critic_update,
    soft_update,
)
from sumo_acc.rl.jax_policy import from_sb3, to_sb3
from sumo_acc.rl.train import EVAL_CSV, build_model, make_env

P = ACCParams()
# compiled: op by op, eager JAX dispatches each primitive on its own (slow on a loaded machine)
CRITIC_UPDATE = jax.jit(critic_update, static_argnums=3)
ACTOR_UPDATE = jax.jit(actor_update)
SOFT_UPDATE = jax.jit(soft_update, static_argnums=(1, 2))
BN_UPDATE = jax.jit(bn_update, static_argnums=(3, 4, 5))
VARIANTS = {
    "paper": dict(batch_size=64, learning_starts=0),
    "reward-critic": dict(batch_size=32, learning_starts=0, reward_critic=True, tau=0.05),
    # Lillicrap's layout (docs/rl.md, "The batch-norm layout"): no BN at or after the action
    "ddpg-layout": dict(batch_size=64, learning_starts=0, bn_layout="ddpg"),
    "ddpg-layout-reward-critic": dict(
        batch_size=32, learning_starts=0, reward_critic=True, tau=0.05, bn_layout="ddpg"
    ),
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


def _batch(buf, idx):
    """The replay rows ``idx`` of an SB3 buffer as a JAX batch."""
    rows = (buf.observations, buf.actions, buf.rewards, buf.next_observations)
    return Batch(*(jnp.asarray(a[idx, 0]) for a in rows))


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


def _assert_same(ours, sb3, lr, bn_layers):
    """Leaf by leaf to float tolerance, but for the biases of the Linears before batch norm.

    In train mode BN subtracts the batch mean, so those biases have zero gradient, exactly in
    the mathematics and to rounding in float32; Adam normalises that rounding noise into a step
    of up to about ``lr`` in either framework, differently in each. They are checked to lie
    within that bound (and are then taken from SB3, see the test).
    """
    flat = jax.tree_util.tree_leaves_with_path(ours)
    for (path, a), b in zip(flat, jax.tree.leaves(sb3), strict=True):
        keys = [str(getattr(k, "key", "")) for k in path]
        a, b = np.asarray(a), np.asarray(b)
        if keys[-1] == "bias" and keys[-2].replace("l", "bn", 1) in bn_layers:
            assert np.max(np.abs(a - b)) <= 3 * lr, keys
        else:
            np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6, err_msg="/".join(keys))


@pytest.mark.parametrize("variant", VARIANTS, ids=list(VARIANTS))
def test_bn_update_equals_sb3_on_the_same_batch(tiny_config, variant):
    """From the same weights and statistics, SB3's DDPG.train and the JAX update take one step.

    Each of three steps starts the JAX nets from SB3's weights and statistics and compares the
    TD step (loss, weights, the critic's running statistics), the actor step against SB3's
    updated critic (loss, weights, the actor's running statistics) and the targets (weights
    moved by tau, statistics copied). :func:`bn_update` is those three in that order.
    """
    config = tiny_config(batch_norm=True, **VARIANTS[variant])
    env, model, template, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    actor_bn, critic_bn = set(bn_names(actor.params, "mu")), set(bn_names(critic.params, "qf0"))
    assert len(actor_bn) == 2 and len(critic_bn) == (1 if config.bn_layout == "ddpg" else 2)
    for k in range(3):
        np.random.seed(100 + k)
        idx = np.random.randint(0, buf.pos, size=config.batch_size)
        batch = _batch(buf, idx)
        before = from_sb3(model.policy, template)
        actor = actor.replace(params=before["actor"], target_params=before["actor_target"])
        critic = critic.replace(params=before["qf"], target_params=before["qf_target"])
        np.random.seed(100 + k)  # SB3 samples the same indices
        model.train(gradient_steps=1, batch_size=config.batch_size)
        logged = model.logger.name_to_value
        after = from_sb3(model.policy, template)
        critic, critic_loss = CRITIC_UPDATE(actor, critic, batch, config.gamma)
        # SBX's critic loss is 0.5 * MSE, SB3's the MSE
        assert 2 * float(critic_loss) == pytest.approx(logged["train/critic_loss"], rel=1e-5)
        _assert_same(critic.params, after["qf"], config.critic_lr, critic_bn)
        critic = critic.replace(params=after["qf"])
        actor, actor_loss = ACTOR_UPDATE(actor, critic, batch)
        assert float(actor_loss) == pytest.approx(logged["train/actor_loss"], rel=1e-5)
        _assert_same(actor.params, after["actor"], config.actor_lr, actor_bn)
        actor = actor.replace(params=after["actor"])
        for state, name in ((critic, "qf_target"), (actor, "actor_target")):
            target = SOFT_UPDATE(state, config.tau, False).target_params
            _assert_same(target, after[name], 0.0, set())  # no Adam here: all to rounding
    env.close()


def test_targets_copy_the_statistics_or_soft_update_them(tiny_config):
    config = tiny_config(batch_norm=True, learning_starts=0, tau=0.01)
    env, model, _, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    batch = _batch(buf, np.arange(64))
    hard = BN_UPDATE(actor, critic, batch, config.gamma, config.tau, False)
    soft = BN_UPDATE(actor, critic, batch, config.gamma, config.tau, True)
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


@pytest.mark.parametrize("layout", ["all", "ddpg"])
def test_exported_actor_is_the_jax_actor_in_eval_mode(tiny_config, layout, tmp_path):
    """After updates (statistics away from 0 and 1) the numpy actor equals the JAX forward."""
    config = tiny_config(batch_norm=True, learning_starts=0, bn_layout=layout)
    env, model, _, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    rng = np.random.default_rng(3)
    for _ in range(5):
        idx = rng.integers(0, buf.pos, size=config.batch_size)
        batch = _batch(buf, idx)
        actor, critic, _ = BN_UPDATE(actor, critic, batch, config.gamma, config.tau, False)
    stats = np.concatenate([np.ravel(a) for a in jax.tree.leaves(actor.params["batch_stats"])])
    assert not np.allclose(stats, np.round(stats))  # no longer the initial zeros and ones
    to_sb3(model.policy, actor.params, critic.params)
    obs = rng.uniform(-5, 5, size=(50, 3)).astype(np.float32)
    ours = np.asarray(actor.apply_fn(actor.params, jnp.asarray(obs)))
    np.testing.assert_allclose(numpy_actor(model.policy)(obs), ours, rtol=1e-5, atol=1e-6)
    sb3_action, _ = model.predict(obs, deterministic=True)  # SB3's eval-mode rollout action
    np.testing.assert_allclose(sb3_action, ours, rtol=1e-5, atol=1e-6)
    act = rng.uniform(-1, 1, size=(50, 1)).astype(np.float32)
    q_jax = np.asarray(critic.apply_fn(critic.params, jnp.asarray(obs), jnp.asarray(act))[0])
    with th.no_grad():
        q_sb3 = model.critic.q1_forward(th.as_tensor(obs), th.as_tensor(act)).numpy()
    np.testing.assert_allclose(q_sb3, q_jax, rtol=1e-5, atol=1e-5)
    model.save(tmp_path / "agent.zip")  # the agent file: it loads and folds into the numpy actor
    np.testing.assert_allclose(load_actor(tmp_path / "agent.zip")(obs), ours, rtol=1e-5, atol=1e-6)
    env.close()


def _train(out, seed):
    args = ["train", "--backend", "jax", "--batch-norm", "--out", str(out), "--seed", str(seed)]
    args += ["--steps", "400", "--learning-starts", "200", "--eval-every", "200", "--n-val", "2"]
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


def _torch_td_step(model, batch, gamma, td):
    """The ``bn_td`` TD step in torch on the SB3 critic: the reference of ``critic_update``.

    ``joint`` / ``crossq``: the joint batch [(s, a); (s', mu'(s'))] goes through the online
    critic in train mode in one call (so torch's BatchNorm1d normalises it by the concatenated
    batch's statistics); Q(s', a') is the second half of the target critic's train-mode call on
    it (``joint``) or of the online critic's own (``crossq``). ``online`` / ``separate``: the
    loss's call is on (s, a) alone, Q(s', a') the online critic's in eval mode / in train mode
    on (s', a') alone. SB3's loss (the MSE), one Adam step; returns it and the loss's rows.
    """
    obs, act, rew, nxt = (th.as_tensor(np.array(a)) for a in batch)
    n = len(rew)
    with th.no_grad():
        model.actor_target.eval()
        nxt_act = model.actor_target(nxt).clamp(-1, 1)
        if td in ("online", "separate"):  # a copy: torch's train mode moves running statistics
            q_next = copy.deepcopy(model.critic).train(td == "separate")(nxt, nxt_act)[0]
        elif td == "joint":
            q_next = model.critic_target.train()(th.cat([obs, nxt]), th.cat([act, nxt_act]))[0][n:]
    rows = (
        (obs, act) if td in ("online", "separate") else (th.cat([obs, nxt]), th.cat([act, nxt_act]))
    )
    model.critic.train()
    q = model.critic(*rows)[0]
    if td == "crossq":
        q_next = q[n:].detach()
    y = rew[:, None] + gamma * q_next
    loss = th.nn.functional.mse_loss(q[:n], y)
    model.critic.optimizer.zero_grad()
    loss.backward()
    model.critic.optimizer.step()
    return float(loss.detach()), *rows


@pytest.mark.parametrize("td", ["joint", "crossq", "online", "separate"])
def test_joint_td_step_equals_torch_on_the_concatenated_batch(tiny_config, td):
    """``critic_update(td=...)``: loss, weights and running statistics as the torch reference.

    The new running statistics are also checked against the first-layer statistics of the rows
    the loss's forward pass normalised (momentum 0.1 from the initial 0 and 1): for ``joint`` and
    ``crossq`` [(s, a); (s', mu'(s'))] as one batch of 2n rows, else (s, a).
    """
    config = tiny_config(batch_norm=True, learning_starts=0, batch_size=32)
    env, model, template, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    batch = _batch(buf, np.random.default_rng(5).integers(0, buf.pos, config.batch_size))
    new, loss = critic_update(actor, critic, batch, config.gamma, td)
    torch_loss, obs_j, act_j = _torch_td_step(model, batch, config.gamma, td)
    assert 2 * float(loss) == pytest.approx(torch_loss, rel=1e-5)
    after = from_sb3(model.policy, template)
    _assert_same(new.params, after["qf"], config.critic_lr, set(bn_names(critic.params, "qf0")))
    q0 = critic.params["params"]["qf0"]["l0"]
    scaled = np.asarray(obs_j) / np.asarray(config.obs_scale, np.float32)
    inp = np.concatenate([scaled, np.asarray(act_j)], axis=1)
    pre = inp @ np.asarray(q0["kernel"]) + np.asarray(q0["bias"])
    stats = new.params["batch_stats"]["qf0"]["bn0"]
    m = len(pre)
    np.testing.assert_allclose(stats["mean"], 0.1 * pre.mean(axis=0), rtol=1e-4, atol=1e-6)
    unbiased = pre.var(axis=0) * m / (m - 1)
    np.testing.assert_allclose(stats["var"], 0.9 + 0.1 * unbiased, rtol=1e-4)
    env.close()


@pytest.mark.parametrize("layout", ["actor", "critic"])
def test_bn_in_one_net_only_freezes_the_others_statistics(tiny_config, layout):
    """Layout ``actor`` / ``critic``: the other net's BN statistics stay at 0 and 1 (an affine
    layer), this net's move; the SB3 model of layout ``all`` is the same function."""
    config = tiny_config(batch_norm=True, learning_starts=0, bn_layout=layout)
    env, model, _, actor, critic = _pair(config)
    buf = _fill_replay(model, env)
    rng = np.random.default_rng(3)
    for _ in range(3):
        batch = _batch(buf, rng.integers(0, buf.pos, size=config.batch_size))
        actor, critic, _ = BN_UPDATE(actor, critic, batch, config.gamma, config.tau, False)
    for state, frozen in ((actor, layout == "critic"), (critic, layout == "actor")):
        for tree in (state.params, state.target_params):
            stats = jax.tree.leaves(tree["batch_stats"])
            initial = all(np.array_equal(s, np.round(s)) and np.all(s <= 1) for s in stats)
            assert initial == frozen
    to_sb3(model.policy, actor.params, critic.params)
    obs = rng.uniform(-5, 5, size=(50, 3)).astype(np.float32)
    act = rng.uniform(-1, 1, size=(50, 1)).astype(np.float32)
    ours = np.asarray(actor.apply_fn(actor.params, jnp.asarray(obs)))
    np.testing.assert_allclose(numpy_actor(model.policy)(obs), ours, rtol=1e-5, atol=1e-6)
    q_jax = np.asarray(critic.apply_fn(critic.params, jnp.asarray(obs), jnp.asarray(act))[0])
    with th.no_grad():
        q_sb3 = model.critic.q1_forward(th.as_tensor(obs), th.as_tensor(act)).numpy()
    np.testing.assert_allclose(q_sb3, q_jax, rtol=1e-5, atol=1e-5)
    env.close()


@pytest.mark.parametrize(
    "flags",
    [
        ["--bn-layout", "actor"],
        ["--bn-td", "joint"],
        ["--backend", "jax", "--no-batch-norm", "--bn-td", "crossq"],
    ],
)
def test_jax_only_bn_options_are_one_line_errors(flags, tmp_path, capsys):
    assert main(["train", "--out", str(tmp_path / "x"), "--steps", "100", *flags]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ("bn-td" in err[0] or "bn_td" in err[0]), err
    assert not (tmp_path / "x").exists()
