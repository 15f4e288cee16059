"""Batch renormalisation and a critic of its own width in the JAX backend (docs/rl.md, "Batch
renormalisation and wider critics (ninth stop)")."""

import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG

from sumo_acc.cli import main
from sumo_acc.controllers.drl import load_actor
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.jax_backend import JAX_STATE, Schedule, build_policy, initial_carry, load_carry
from sumo_acc.rl.jax_bn import TORCH_BN_EPS, BNOptions, TorchBatchNorm
from sumo_acc.rl.train import CHECKPOINT

P = ACCParams()
N, F = 24, 4  # batch rows, features


def _batch(seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(rng.uniform(-3, 3, F), rng.uniform(0.5, 4, F), (N, F)).astype(np.float32)


def _variables(options, mean, var, steps=None):
    """A layer's variables with the given running statistics (and renorm call count)."""
    layer = TorchBatchNorm(options)
    rng = np.random.default_rng(9)
    stats = {"mean": jnp.asarray(mean, jnp.float32), "var": jnp.asarray(var, jnp.float32)}
    if options.renorm:
        stats["steps"] = jnp.float32(0 if steps is None else steps)
    params = {
        "scale": jnp.asarray(rng.uniform(0.5, 2, F), jnp.float32),
        "bias": jnp.asarray(rng.normal(size=F), jnp.float32),
    }
    assert jax.tree.structure(layer.init(jax.random.PRNGKey(0), jnp.zeros((2, F)))) == (
        jax.tree.structure({"params": params, "batch_stats": stats})
    )
    return layer, {"params": params, "batch_stats": stats}


def _reference(x, mean, var, options, warm):
    """Ioffe (2017) in numpy (float64): the output before scale/bias, r, d, new statistics."""
    x = x.astype(np.float64)
    mu_b, var_b = x.mean(axis=0), x.var(axis=0)
    sigma_b, sigma = np.sqrt(var_b + TORCH_BN_EPS), np.sqrt(var + TORCH_BN_EPS)
    r = np.clip(sigma_b / sigma, 1 / options.r_max, options.r_max) if warm else np.ones(F)
    d = np.clip((mu_b - mean) / sigma, -options.d_max, options.d_max) if warm else np.zeros(F)
    m, k = len(x), options.momentum
    new_mean = (1 - k) * mean + k * mu_b
    new_var = (1 - k) * var + k * var_b * m / (m - 1)  # torch's unbiased running variance
    return (x - mu_b) / sigma_b * r + d, r, d, new_mean, new_var


# Running statistics near the batch's (r, d inside the clips) and far from it (both clipped).
CASES = {
    "inside-clips": (BNOptions(0.1, True, 3.0, 5.0), "near"),
    "clipped": (BNOptions(0.1, True, 1.5, 0.5), "far"),
    "crossq-momentum": (BNOptions(0.01, True, 3.0, 5.0), "far"),
    "unit-clips": (BNOptions(0.1, True, 1.0, 0.0), "far"),
}


@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_batch_renorm_is_the_numpy_reference(case):
    options, where = CASES[case]
    x = _batch()
    shift = 0.2 if where == "near" else 40.0  # d = shift / sqrt(var ratio): 9 when far
    mean = x.mean(axis=0) + shift * x.std(axis=0)
    var = x.var(axis=0) * (1.3 if where == "near" else 20.0)
    layer, variables = _variables(options, mean, var, steps=7)
    y, new = layer.apply(variables, jnp.asarray(x), train=True, mutable="batch_stats")
    x_hat, r, d, new_mean, new_var = _reference(x, mean, var, options, warm=True)
    p = variables["params"]
    expect = x_hat * np.asarray(p["scale"]) + np.asarray(p["bias"])
    np.testing.assert_allclose(np.asarray(y), expect, rtol=1e-5, atol=1e-5)
    stats = new["batch_stats"]
    np.testing.assert_allclose(stats["mean"], new_mean, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(stats["var"], new_var, rtol=1e-5)
    assert float(stats["steps"]) == 8
    clipped = np.isclose(r, options.r_max) | np.isclose(r, 1 / options.r_max)
    assert clipped.all() == (where == "far")  # the case tests what it names
    assert (np.abs(d) == options.d_max).all() == (where == "far")


@pytest.mark.parametrize("momentum", [0.1, 0.01])
def test_unit_clips_and_the_warm_up_are_plain_batch_norm(momentum):
    """r_max 1, d_max 0 (and any clips during the warm-up) give plain BN's output and stats."""
    x = _batch(1)
    mean, var = x.mean(axis=0) + 3.0, x.var(axis=0) * 9.0  # far: renorm would move the output
    plain, variables = _variables(BNOptions(momentum), mean, var)
    y_plain, new_plain = plain.apply(variables, jnp.asarray(x), train=True, mutable="batch_stats")
    for options, steps in (
        (BNOptions(momentum, True, 1.0, 0.0), 0),
        (BNOptions(momentum, True, 3.0, 5.0, 5), 4),
    ):
        layer, v = _variables(options, mean, var, steps)
        y, new = layer.apply(v, jnp.asarray(x), train=True, mutable="batch_stats")
        np.testing.assert_allclose(np.asarray(y), np.asarray(y_plain), rtol=1e-6, atol=1e-6)
        for key in ("mean", "var"):
            np.testing.assert_array_equal(new["batch_stats"][key], new_plain["batch_stats"][key])
    layer, v = _variables(BNOptions(momentum, True, 3.0, 5.0, 5), mean, var, 5)  # warmed up
    y, _ = layer.apply(v, jnp.asarray(x), train=True, mutable="batch_stats")
    assert not np.allclose(np.asarray(y), np.asarray(y_plain), atol=1e-3)


def test_unclipped_renorm_is_the_eval_mode_output_with_batch_gradients():
    """Inside the clips, train mode computes eval mode's function of x (Ioffe's point), and the
    gradient is plain BN's times r (r and d carry none)."""
    options = BNOptions(0.1, True, 10.0, 10.0)
    x = _batch(2)
    mean, var = x.mean(axis=0) - 0.5, x.var(axis=0) * 2.0
    layer, variables = _variables(options, mean, var, steps=1)
    y_train, _ = layer.apply(variables, jnp.asarray(x), train=True, mutable="batch_stats")
    y_eval = layer.apply(variables, jnp.asarray(x))
    np.testing.assert_allclose(np.asarray(y_train), np.asarray(y_eval), rtol=1e-5, atol=1e-5)
    w = jnp.asarray(np.random.default_rng(4).normal(size=(N, F)), jnp.float32)
    plain, _ = _variables(BNOptions(), mean, var)

    def objective(module, xx):
        return jnp.sum(w * module.apply(variables_of(module), xx, True, mutable="batch_stats")[0])

    def variables_of(module):
        if module.options.renorm:
            return variables
        stats = {k: variables["batch_stats"][k] for k in ("mean", "var")}
        return {"params": variables["params"], "batch_stats": stats}

    g = jax.grad(lambda xx: objective(layer, xx))(jnp.asarray(x))
    g_plain = jax.grad(lambda xx: objective(plain, xx))(jnp.asarray(x))
    _, r, _, _, _ = _reference(x, mean, var, options, warm=True)
    np.testing.assert_allclose(np.asarray(g), np.asarray(g_plain) * r, rtol=1e-4, atol=1e-5)


def _train(out, *flags):
    args = ["train", "--backend", "jax", "--out", str(out), "--seed", "3", "--steps", "400"]
    args += ["--learning-starts", "200", "--eval-every", "200", "--n-val", "2", "--buffer-size"]
    args += ["2000", "--train-freq", "4", "--no-progress", "--no-tensorboard", *flags]
    assert main(args) == 0


def test_renorm_and_a_wider_critic_train_into_the_agent_file(tmp_path):
    """Config, run.json, the call count of every BN layer (one per update), the critic's
    widths in the JAX state and in the agent file, whose numpy actor is the JAX actor."""
    flags = ["--bn-td", "crossq", "--bn-renorm", "3", "5", "--bn-renorm-warmup", "20"]
    _train(tmp_path, *flags, "--bn-momentum", "0.01", "--critic-hidden", "48", "32")
    config = TrainConfig.from_dict(json.loads((tmp_path / "config.json").read_text()))
    assert (config.bn_renorm, config.critic_hidden, config.bn_momentum) == ((3, 5), (48, 32), 0.01)
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["config"]["bn_renorm"] == [3, 5] and run["config"]["bn_renorm_warmup"] == 20
    policy, key = build_policy(config, P)
    carry = load_carry(tmp_path / JAX_STATE, initial_carry(policy, key, Schedule.of(config, P)))
    updates = int(carry.n_updates)
    assert updates > 20
    for state in (carry.actor, carry.critic):
        counts = [s["steps"] for s in jax.tree.leaves(state.params["batch_stats"], is_leaf=_is_bn)]
        assert counts and all(float(c) == updates for c in counts)
    qf = carry.critic.params["params"]["qf0"]
    assert [qf[f"l{i}"]["kernel"].shape[1] for i in range(3)] == [48, 32, 1]
    model = DDPG.load(tmp_path / CHECKPOINT)  # the final live weights, as the JAX state's
    widths = [m.out_features for m in model.critic.q_networks[0] if hasattr(m, "out_features")]
    assert widths == [48, 32, 1]
    obs = np.random.default_rng(0).uniform(-5, 5, (20, 3)).astype(np.float32)
    act = np.random.default_rng(1).uniform(-1, 1, (20, 1)).astype(np.float32)
    ours = np.asarray(carry.actor.apply_fn(carry.actor.params, jnp.asarray(obs)))
    np.testing.assert_allclose(load_actor(tmp_path / CHECKPOINT)(obs), ours, rtol=1e-5, atol=1e-6)
    q = carry.critic.apply_fn(carry.critic.params, jnp.asarray(obs), jnp.asarray(act))[0]
    with th.no_grad():
        q_sb3 = model.critic.q1_forward(th.as_tensor(obs), th.as_tensor(act)).numpy()
    np.testing.assert_allclose(q_sb3, np.asarray(q), rtol=1e-5, atol=1e-5)


def _is_bn(node):
    return isinstance(node, dict) and "steps" in node


@pytest.mark.parametrize(
    "flags",
    [
        ["--bn-renorm", "3", "5"],
        ["--critic-hidden", "256", "256"],
        ["--bn-momentum", "0.01"],
        ["--backend", "jax", "--no-batch-norm", "--bn-renorm", "3", "5"],
        ["--backend", "jax", "--bn-renorm", "0.5", "5"],
        ["--backend", "jax", "--bn-renorm-warmup", "-1"],
        ["--backend", "jax", "--bn-momentum", "0"],
        ["--backend", "jax", "--critic-hidden", "0"],
    ],
)
def test_renorm_options_are_one_line_errors(flags, tmp_path, capsys):
    assert main(["train", "--out", str(tmp_path / "x"), "--steps", "100", *flags]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    names = ("renorm", "critic-hidden", "critic_hidden", "momentum")
    assert len(err) == 1 and any(n in err[0] for n in names), err
    assert not (tmp_path / "x").exists()
