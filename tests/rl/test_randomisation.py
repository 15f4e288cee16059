"""Domain randomisation of the training env (docs/rl.md, "The robust agent")."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from sumo_acc.envs.com_env import CarFollowingEnv
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.rl import jax_env
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.evaluation import com_episode_costs, validation_states
from sumo_acc.rl.jax_backend import Schedule, build_policy, env_step, initial_carry
from sumo_acc.rl.randomisation import (
    Domain,
    Lag,
    delayed_costs,
    delayed_step,
    jax_reset,
    jax_step,
)

P = ACCParams()
ROBUST = dict(
    rand_delay=(0.0, 0.4),
    rand_tau=(0.08, 0.4),
    rand_lead_std=0.5,
    rand_noise=(0.3, 0.1),
    init_e=(-15.0, 15.0),
)


def _policy(obs: np.ndarray) -> np.ndarray:
    """A fixed linear feedback in action units (what is tested is the env, not the policy)."""
    x = np.atleast_2d(obs)
    return np.clip(0.08 * x[:, :1] + 0.3 * x[:, 1:2] - 0.2 * x[:, 2:3], -1.0, 1.0)


def _gym_costs(states: np.ndarray, delay: float) -> np.ndarray:
    """The same episodes on the gym env, whose delayed COM plant is the loop's."""
    out = []
    for x0 in states:
        env = CarFollowingEnv(P, config={"delay": delay})
        obs, _ = env.reset(options={"x0": x0})
        total = 0.0
        for _ in range(P.n_steps):
            obs, _, _, _, info = env.step(_policy(obs)[0].astype(np.float32))
            total += info["cost"]
        out.append(total)
        env.close()
    return np.array(out)


@pytest.mark.parametrize("delay", [0.0, 0.15, 0.3, 0.4])
def test_delayed_costs_equal_the_gym_envs_delayed_plant(delay: float) -> None:
    states = validation_states(3)
    np.testing.assert_allclose(
        delayed_costs(_policy, states, P, delay), _gym_costs(states, delay), rtol=1e-6
    )


def test_no_delay_is_the_nominal_validation() -> None:
    states = validation_states(4)
    np.testing.assert_array_equal(
        delayed_costs(_policy, states, P, 0.0), com_episode_costs(_policy, states, P)
    )


def test_jax_step_is_the_numpy_delayed_step_with_the_episodes_lag_and_lead() -> None:
    dom = Domain.of(TrainConfig(**ROBUST), P)
    assert dom is not None
    step = jax.jit(lambda x, ep, u, k: jax_step(dom, x, ep, u, k, P, jax, jnp))
    for seed in range(5):
        x, ep = jax_reset(dom, jax.random.PRNGKey(seed), jax, jnp)
        for k in range(15):
            u = jnp.float32(np.sin(k + seed) * 2.0)
            x_next, ep_next = step(x, ep, u, jax.random.PRNGKey(100 + k))
            lag = Lag(P.t_g, float(ep.tau))
            ref, hist = delayed_step(
                np.asarray(x, float), float(u), np.asarray(ep.hist, float), int(ep.m),
                float(ep.r), lag, float(ep.a_lead), P.dt, np,
            )  # fmt: skip
            np.testing.assert_allclose(np.asarray(x_next), ref, rtol=2e-5, atol=2e-5)
            np.testing.assert_allclose(np.asarray(ep_next.hist), hist, rtol=1e-6)
            assert float(ep_next.obs[2]) == float(x_next[2])  # noise on e and e_v only
            x, ep = x_next, ep_next


def test_episode_draws_lie_in_the_configured_ranges() -> None:
    dom = Domain.of(TrainConfig(**ROBUST), P)
    assert dom is not None
    keys = jax.random.split(jax.random.PRNGKey(3), 500)
    x, ep = jax.vmap(lambda k: jax_reset(dom, k, jax, jnp))(keys)
    delay = np.asarray(ep.m) * P.dt + np.asarray(ep.r)
    assert delay.min() >= 0.0 and delay.max() <= 0.4 + 1e-6 and delay.max() > 0.35
    assert np.asarray(ep.tau).min() >= 0.08 and np.asarray(ep.tau).max() <= 0.4
    assert np.asarray(x)[:, 0].min() < -12.0 and np.asarray(x)[:, 0].max() > 12.0
    assert (np.asarray(ep.noise) <= np.array([0.3, 0.1]) + 1e-7).all()
    assert (np.asarray(ep.hist) == np.asarray(x)[:, 2:3]).all()  # steady state before t = 0


def test_defaults_randomise_nothing_and_train_on_the_nominal_env(tiny_config) -> None:
    """The default configuration has no domain; its replay holds the nominal env's transitions."""
    config = tiny_config(batch_norm=False)
    assert not config.randomised and Domain.of(config, P) is None
    sched = Schedule.of(config, P)
    policy, key = build_policy(config, P)
    carry = initial_carry(policy, key, sched)
    assert carry.dr is None
    carry, _ = jax.jit(
        lambda c: jax.lax.scan(lambda cc, _: env_step(cc, sched, P), c, None, length=300)
    )(carry)
    r = carry.replay
    nxt, rew = jax.vmap(lambda o, a: jax_env.step(o, a, P))(r.obs[:300], r.act[:300])
    # vmapped float32 arithmetic fuses differently from the scanned step: equal to rounding
    np.testing.assert_allclose(np.asarray(nxt), np.asarray(r.nxt[:300]), rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(np.asarray(rew), np.asarray(r.rew[:300]), rtol=1e-5, atol=1e-6)


def test_randomised_run_stores_noisy_observations_and_true_rewards(tiny_config) -> None:
    config = tiny_config(batch_norm=False, **ROBUST)
    sched = Schedule.of(config, P)
    policy, key = build_policy(config, P)
    carry = initial_carry(policy, key, sched)
    obs0 = np.asarray(carry.dr.obs)
    x0 = np.asarray(carry.x)
    carry, _ = jax.jit(lambda c: env_step(c, sched, P))(carry)
    assert np.asarray(carry.replay.obs[0]).tolist() == obs0.tolist()
    expected = jax_env.reward(jnp.asarray(x0), carry.replay.act[0], P)
    assert float(carry.replay.rew[0]) == pytest.approx(float(expected), rel=1e-6)  # jit fusion


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"rand_delay": (0.3, 0.1)}, "rand_delay"),
        ({"rand_delay": (0.0, 2.0)}, "rand_delay"),
        ({"rand_tau": (0.0, 0.3)}, "rand_tau"),
        ({"rand_lead_std": -1.0}, "rand_lead_std"),
        ({"rand_lead_tau": 0.0}, "rand_lead_tau"),
        ({"rand_noise": (-0.1, 0.0)}, "rand_noise"),
        ({"init_e": (5.0, -5.0)}, "init_e"),
    ],
)
def test_bad_ranges_are_user_input_errors(kw: dict[str, object], field: str) -> None:
    with pytest.raises(UserInputError, match=field):
        TrainConfig(**kw)  # type: ignore[arg-type]


def test_round_trip_keeps_the_ranges() -> None:
    config = TrainConfig(**ROBUST)  # type: ignore[arg-type]
    again = TrainConfig.from_dict(config.to_dict())
    assert again.rand_delay == config.rand_delay and again.init_e == config.init_e
    assert again.randomised


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--rand-delay", "0", "0.2"], "need --backend jax"),
        (["--backend", "jax", "--no-batch-norm", "--init-e", "3", "-3"], "init_e"),
    ],
)
def test_cli_refuses_bad_randomisation_before_any_work(tmp_path, capsys, extra, message) -> None:
    from sumo_acc.cli import main

    assert main(["train", "--out", str(tmp_path / "run"), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and not (tmp_path / "run").exists()
