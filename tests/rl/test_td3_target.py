"""TD3's target policy smoothing on the JAX backend (docs/rl.md, "Ninth stop")."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sumo_acc.cli import main
from sumo_acc.controllers.drl import default_agent_path
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig

jax = pytest.importorskip("jax")
jnp = jax.numpy
torch = pytest.importorskip("torch")

P = ACCParams()
# the fine-tune recipe's network: ddpg_com's actor and critic (pinned, reward critic)
NOMINAL = str(default_agent_path())
FT = dict(batch_norm=False, pin_equilibrium=True, reward_critic=True, init_agent=NOMINAL)


def _batch(n: int) -> Any:
    """Transitions over the grids' box: obs, actions in [-1, 1], rewards, next observations."""
    from sumo_acc.rl.jax_backend import Batch

    rng = np.random.default_rng(11)
    lo, hi = np.array([-20.0, -5.0, -3.0]), np.array([5.0, 5.0, 2.0])
    obs, nxt = rng.uniform(lo, hi, (n, 3)), rng.uniform(lo, hi, (n, 3))
    act, rew = rng.uniform(-1, 1, (n, 1)), -rng.uniform(0, 2, n)
    return Batch(*(jnp.asarray(a, jnp.float32) for a in (obs, act, rew, nxt)))


def _sb3_twin(config: TrainConfig, policy: Any) -> Any:
    """The SB3 (torch) policy holding the JAX policy's four networks: the reference's nets."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from sumo_acc.rl.jax_backend import training_env
    from sumo_acc.rl.jax_policy import to_sb3
    from sumo_acc.rl.train import build_model

    sb3 = build_model(config, DummyVecEnv([lambda: training_env(config, P)]), P)
    a, q = policy.actor_state, policy.qf_state
    to_sb3(sb3.policy, a.params, q.params, a.target_params, q.target_params)
    return sb3.policy


def _reference_loss(sb3: Any, batch: Any, gamma: float, noise: np.ndarray, clip: float) -> float:
    """0.5 mean (r + gamma Q'(s', clip(mu'(s') + clip(noise, -c, c), -1, 1)) - Q(s, a))^2."""

    def th(a: Any) -> Any:
        return torch.as_tensor(np.array(a, np.float32))

    with torch.no_grad():
        mu = sb3.actor_target(th(batch.nxt)).numpy().astype(np.float64)
        nxt_act = np.clip(mu + np.clip(noise, -clip, clip), -1.0, 1.0)
        q_next = sb3.critic_target(th(batch.nxt), th(nxt_act))[0].numpy()[:, 0]
        q = sb3.critic(th(batch.obs), th(batch.act))[0].numpy()[:, 0]
    target = np.asarray(batch.rew, np.float64) + gamma * q_next
    return float(0.5 * np.mean((target - q) ** 2))


@pytest.mark.parametrize("target_noise", [0.5, 2.0])  # [m/s^2]
def test_the_smoothed_target_equals_a_numpy_reference(target_noise: float) -> None:
    """The critic loss of one update with TD3's target: the reference's noise is SBX's draw
    (its key split), scaled and clipped at 2.5 stds in numpy, the networks SB3's torch ones."""
    from sumo_acc.rl.jax_backend import Schedule, build_policy, ddpg_update

    config = TrainConfig(**FT, target_noise=target_noise)  # type: ignore[arg-type]
    policy, _ = build_policy(config, P)
    sigma = Schedule.of(config, P).target_noise
    assert sigma == pytest.approx(target_noise * 2.0 / (P.u_max - P.u_min))
    batch, gamma, key = _batch(512), 0.99, jax.random.PRNGKey(3)
    a, q = policy.actor_state, policy.qf_state
    _, _, losses, _ = ddpg_update(a, q, batch, gamma, 0.005, key, target_noise=sigma)
    noise = np.asarray(jax.random.normal(jax.random.split(key, 4)[1], (512, 1)), np.float64)
    noise *= sigma
    assert np.any(np.abs(noise) > 2.5 * sigma)  # the clip at 2.5 stds binds on some samples
    sb3 = _sb3_twin(config, policy)
    want = _reference_loss(sb3, batch, gamma, noise, 2.5 * sigma)
    rel = 1e-5
    assert float(losses[0]) == pytest.approx(want, rel=rel)
    plain = _reference_loss(sb3, batch, gamma, np.zeros_like(noise), 0.0)
    assert abs(want - plain) > 10 * rel * want  # the smoothing moves the loss past the tolerance


def test_without_target_noise_the_update_is_sbxs_ddpg() -> None:
    """target_noise 0 is SBX's DDPG update (no smoothing): the same arrays, bit for bit."""
    from sbx import DDPG as SBXDDPG

    from sumo_acc.rl.jax_backend import Schedule, build_policy, ddpg_update

    config = TrainConfig(**FT)  # type: ignore[arg-type]
    assert Schedule.of(config, P).target_noise == 0.0
    policy, _ = build_policy(config, P)
    a, q = policy.actor_state, policy.qf_state
    batch, key = _batch(256), jax.random.PRNGKey(5)
    ours = ddpg_update(a, q, batch, 0.99, 0.005, key, target_noise=0.0)
    zeros, gammas = jnp.zeros((256,), jnp.float32), jnp.full((256,), 0.99, jnp.float32)
    args = (batch.obs, batch.act, batch.nxt, batch.rew, zeros, gammas)
    q1, q_loss, k1 = SBXDDPG.update_critic(a, q, *args, 0.1, 0.0, key)
    a1, q1, a_loss, _ = SBXDDPG.update_actor(a, q1, batch.obs, k1)
    q1, a1 = SBXDDPG.soft_update(0.005, q1, a1)
    sbx = (a1, q1, jnp.stack([q_loss, a_loss]))
    for mine, theirs in zip(ours[:3], sbx, strict=True):
        leaves = zip(jax.tree.leaves(mine), jax.tree.leaves(theirs), strict=True)
        assert all(np.array_equal(x, y) for x, y in leaves)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"target_noise": -0.1}, "target_noise must be in"),
        ({"target_noise": float("nan")}, "target_noise must be in"),
        ({"target_noise": 50.0}, "target_noise must be in"),
        ({"target_noise": 0.5, "batch_norm": True, "pin_equilibrium": False}, "batch norm"),
        ({"target_noise": 0.5, "algo": "sac", "reward_critic": False}, "needs ddpg"),
    ],
)
def test_bad_target_noise_is_a_user_input_error(kw: dict[str, Any], match: str) -> None:
    with pytest.raises(UserInputError, match=match):
        TrainConfig(**{**FT, **kw})  # type: ignore[arg-type]


def test_the_sb3_backend_refuses_target_noise_before_any_work(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    args = ["train", "--out", str(out), "--no-batch-norm", "--target-noise", "0.5"]
    assert main(args) == 2 and not out.exists()
    err = capsys.readouterr().err.strip()
    assert "--target-noise needs --backend jax" in err and "\n" not in err
