"""Domain randomisation of the training env (docs/rl.md, "The robust agent")."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from sumo_acc.controllers.drl import default_agent_path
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
    robust_validation_cost,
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
        ({"obs_commands": -1}, "obs_commands"),
        ({"obs_commands": 51}, "obs_commands"),
        ({"obs_commands": 1.5}, "obs_commands"),
        ({"delay_curriculum": 1.5, "rand_delay": (0.0, 0.4)}, "delay_curriculum"),
        ({"delay_curriculum": 0.5}, "delay_curriculum"),
        ({"val_nominal_weight": -0.5}, "val_nominal_weight"),
        ({"val_nominal_weight": float("nan")}, "val_nominal_weight"),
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
        (["--obs-commands", "3"], "need --backend jax"),
        (["--backend", "jax", "--no-batch-norm", "--delay-curriculum", "0.5"], "delay_curriculum"),
        (["--backend", "jax", "--no-batch-norm", "--init-e", "3", "-3"], "init_e"),
    ],
)
def test_cli_refuses_bad_randomisation_before_any_work(tmp_path, capsys, extra, message) -> None:
    from sumo_acc.cli import main

    assert main(["train", "--out", str(tmp_path / "run"), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and not (tmp_path / "run").exists()


K = 3  # commands in the observation of the tests below


def _commands_policy(obs: np.ndarray) -> np.ndarray:
    """The linear feedback of :func:`_policy` plus a term in the oldest and newest command."""
    x = np.atleast_2d(obs)
    return np.clip(_policy(x) - 0.05 * x[:, 3:4] + 0.1 * x[:, -1:], -1.0, 1.0)


def _gym_commands_costs(states: np.ndarray, delay: float) -> np.ndarray:
    out = []
    for x0 in states:
        env = CarFollowingEnv(P, config={"delay": delay, "obs_commands": K})
        obs, _ = env.reset(options={"x0": x0})
        total = 0.0
        for _ in range(P.n_steps):
            obs, _, _, _, info = env.step(_commands_policy(obs)[0].astype(np.float32))
            total += info["cost"]
        out.append(total)
        env.close()
    return np.array(out)


@pytest.mark.parametrize("delay", [0.0, 0.25])
def test_the_commands_are_the_gym_envs_oldest_first(delay: float) -> None:
    """The validation's commands in the observation are the gym env's (the loop's) layout."""
    states = validation_states(3)
    np.testing.assert_allclose(
        delayed_costs(_commands_policy, states, P, delay, K),
        _gym_commands_costs(states, delay),
        rtol=1e-6,
    )


def test_the_training_env_observes_the_commands_sent() -> None:
    dom = Domain.of(TrainConfig(obs_commands=K, rand_delay=(0.1, 0.1)), P)
    assert dom is not None and dom.n_commands == K
    x, ep = jax_reset(dom, jax.random.PRNGKey(0), jax, jnp)
    assert np.asarray(ep.obs[3:]).tolist() == [float(x[2])] * K  # the initial acceleration
    sent = [float(x[2])] * K
    for k in range(6):
        u = jnp.float32(0.3 * k - 1.0)
        x, ep = jax_step(dom, x, ep, u, jax.random.PRNGKey(k), P, jax, jnp)
        sent.append(float(u))
        assert np.asarray(ep.obs[3:]).tolist() == sent[-K:]


def test_the_curriculum_widens_the_delay_range() -> None:
    config = TrainConfig(rand_delay=(0.0, 0.4), delay_curriculum=0.5, total_steps=1000)
    dom = Domain.of(config, P)
    assert dom is not None and dom.ramp == 500
    keys = jax.random.split(jax.random.PRNGKey(5), 400)

    def delays(t: int) -> np.ndarray:
        reset = jax.vmap(lambda k: jax_reset(dom, k, jax, jnp, jnp.int32(t))[1])
        ep = reset(keys)
        return np.asarray(ep.m) * P.dt + np.asarray(ep.r)

    assert delays(0).max() == 0.0
    assert 0.17 < delays(250).max() <= 0.2 + 1e-6
    assert 0.37 < delays(500).max() <= 0.4 + 1e-6 and delays(900).max() <= 0.4 + 1e-6


def _warm(k: int):
    config = TrainConfig(
        init_agent=str(default_agent_path()), obs_commands=k, batch_norm=False,
        pin_equilibrium=True, reward_critic=True,
    )  # fmt: skip
    return build_policy(config, P)[0]


def test_a_warm_start_with_commands_is_the_nominal_agent() -> None:
    """Zero first-layer weights for the commands: step 0 computes the nominal agent's functions."""
    wide, plain = _warm(K), _warm(0)
    state = jnp.asarray(validation_states(8), jnp.float32)
    cmds = jax.random.uniform(jax.random.PRNGKey(1), (8, K), jnp.float32, -3.0, 2.0)
    obs = jnp.concatenate([state, cmds], axis=1)
    zeroed = jnp.concatenate([state, jnp.zeros_like(cmds)], axis=1)
    act = jnp.asarray(jax.random.uniform(jax.random.PRNGKey(2), (8, 1), jnp.float32, -1, 1))
    a_wide = wide.actor.apply(wide.actor_state.params, obs)
    assert np.array_equal(a_wide, wide.actor.apply(wide.actor_state.params, zeroed))
    np.testing.assert_allclose(a_wide, plain.actor.apply(plain.actor_state.params, state), 1e-6)
    q_wide = wide.qf.apply(wide.qf_state.target_params, obs, act)
    assert np.array_equal(q_wide, wide.qf.apply(wide.qf_state.target_params, zeroed, act))
    q_plain = plain.qf.apply(plain.qf_state.target_params, state, act)
    np.testing.assert_allclose(q_wide, q_plain, rtol=1e-5, atol=1e-6)


def test_full_nominal_weight_selects_by_the_nominal_validation() -> None:
    config = TrainConfig(rand_delay=(0.0, 0.4), init_e=(-15.0, 15.0), val_nominal_weight=1.0)
    nominal = com_episode_costs(_policy, validation_states(config.n_val), P)
    assert robust_validation_cost(_policy, config, P) == pytest.approx(float(np.mean(nominal)))
