"""The Smith-predictor composition of the warm start and anchor (docs/rl.md, "The HWFET target")."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sumo_acc.controllers.drl import default_agent_path, load_actor
from sumo_acc.errors import UserInputError
from sumo_acc.model import com_step, delay_split
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig, commands_needed
from sumo_acc.rl.randomisation import delayed_step, predicted_state, predictor

jax = pytest.importorskip("jax")
jnp = jax.numpy

P = ACCParams()
K = 5
NOMINAL = str(default_agent_path())
# ddpg_com's architecture with the robust agent's observation (the shipped robust recipe's)
ROBUST = dict(
    batch_norm=False, pin_equilibrium=True, reward_critic=True, init_agent=NOMINAL,
    obs_commands=K, rand_delay=(0.0, 0.4), init_e=(-15.0, 15.0),
)  # fmt: skip


def _batch(n: int = 64) -> np.ndarray:
    """Observations [e, e_v, a, K commands] (n, 3 + K) over the wide states' ranges."""
    rng = np.random.default_rng(11)
    lo = np.array([-15.0, -5.0, -3.0] + [-3.0] * K)
    hi = np.array([15.0, 5.0, 2.0] + [2.0] * K)
    return rng.uniform(lo, hi, (n, 3 + K))


@pytest.mark.parametrize("delay", [0.0, 0.05, 0.1, 0.2, 0.25, 0.4])
def test_the_prediction_is_the_delayed_plants_state_when_the_command_acts(delay: float) -> None:
    """A delayed COM run on random commands; at step k, the predicted state from [x_k, the
    last K commands] is the plant's state at t_k + delay, whatever is sent from k on (NaN)."""
    rng = np.random.default_rng(3)
    m, r = delay_split(delay, P.dt)
    x = np.array([2.0, -1.0, 0.5])
    hist = np.full(max(m + 2, K), x[2])  # newest first
    for u in rng.uniform(-3.0, 2.0, 8):
        x, hist = delayed_step(x, u, hist, m, r, P, 0.0, P.dt, np)
    obs = np.concatenate([x, hist[:K][::-1]])
    want = x
    for _ in range(m):
        want, hist = delayed_step(want, np.nan, hist, m, r, P, 0.0, P.dt, np)
    if r > 0:  # the first r s of step k + m: the command m + 1 steps old then, u_{k-1}
        want = com_step(want, hist[m], P, 0.0, h=r)
    assert np.all(np.isfinite(want))
    np.testing.assert_allclose(predicted_state(obs[:, None], delay, P)[:, 0], want, rtol=1e-12)
    assert commands_needed(delay, P.dt) <= K


def test_the_predictor_on_scaled_inputs_is_the_prediction() -> None:
    scale = TrainConfig(**ROBUST).full_obs_scale  # type: ignore[arg-type]
    obs = _batch(16)
    s = np.asarray(scale)
    got = (predictor(0.15, scale, P) @ (obs / s).T) * s[:3, None]
    np.testing.assert_allclose(got, predicted_state(obs.T, 0.15, P), rtol=1e-10, atol=1e-12)


def _policy(**kw: Any) -> Any:
    from sumo_acc.rl.jax_backend import build_policy

    return build_policy(TrainConfig(**{**ROBUST, **kw}), P)[0]  # type: ignore[arg-type]


@pytest.mark.parametrize("delay", [0.05, 0.2])
def test_the_composed_warm_start_is_the_nominal_agent_on_the_predicted_state(delay: float) -> None:
    """Actor: the run-time controller's numpy actor of ddpg_com on the predicted [e, e_v, a].
    Critic: the warm start's learned part on the predicted state (the reward part on the
    observed one); the anchor is the composed actor."""
    from sumo_acc.rl.jax_env import reward
    from sumo_acc.rl.randomisation import anchor_actor

    composed, plain = _policy(predict_delay=delay), _policy()
    obs = _batch()
    pred = predicted_state(obs.T, delay, P).T
    act = np.asarray(composed.actor.apply(composed.actor_state.params, jnp.asarray(obs, "f4")))
    want = load_actor(default_agent_path())(pred)
    np.testing.assert_allclose(act, want, atol=2e-5)
    assert np.max(np.abs(want - load_actor(default_agent_path())(obs[:, :3]))) > 0.05
    a = jnp.asarray(np.random.default_rng(5).uniform(-1, 1, (len(obs), 1)), "f4")
    o, o_pred = jnp.asarray(obs, "f4"), jnp.asarray(np.hstack([pred, obs[:, 3:]]), "f4")
    q = composed.qf_state.apply_fn(composed.qf_state.params, o, a) - reward(o, a, P)[None, :, None]
    q_ref = plain.qf_state.apply_fn(plain.qf_state.params, o_pred, a)
    q_ref = q_ref - reward(o_pred, a, P)[None, :, None]
    np.testing.assert_allclose(np.asarray(q), np.asarray(q_ref), rtol=1e-4, atol=1e-4)
    scale = TrainConfig(**ROBUST).full_obs_scale  # type: ignore[arg-type]
    anchor = anchor_actor(composed, NOMINAL, predictor(delay, scale, P))
    leaves = zip(jax.tree.leaves(anchor), jax.tree.leaves(composed.actor_state.params), strict=True)
    assert all(np.array_equal(x, y) for x, y in leaves)


def test_without_a_delay_the_composition_is_the_plain_widening() -> None:
    """predict_delay 0 composes nothing (no map); the zero-delay map leaves the trees exact."""
    from sumo_acc.rl.randomisation import _predicted_inputs, prediction

    config = TrainConfig(**ROBUST)  # type: ignore[arg-type]
    assert prediction(config, P) is None
    plain = _policy()
    identity = predictor(0.0, config.full_obs_scale, P)
    np.testing.assert_array_equal(identity, np.eye(3, 3 + K))
    for state in (plain.actor_state, plain.qf_state):
        same = _predicted_inputs(state.params, identity)
        pairs = zip(jax.tree.leaves(same), jax.tree.leaves(state.params), strict=True)
        assert all(np.array_equal(x, y) for x, y in pairs)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"predict_delay": -0.1}, "predict_delay must be in"),
        ({"predict_delay": float("nan")}, "predict_delay must be in"),
        ({"predict_delay": 0.5}, "predict_delay must be in"),
        ({"predict_delay": 0.05, "init_agent": ""}, "needs an agent to compose"),
        ({"predict_delay": 0.25, "obs_commands": 2}, "obs_commands >= 3"),
        ({"predict_delay": 0.05, "obs_commands": 0}, "obs_commands >= 1"),
    ],
)
def test_bad_predict_settings_are_user_input_errors(kw: dict[str, Any], match: str) -> None:
    with pytest.raises(UserInputError, match=match):
        TrainConfig(**{**ROBUST, **kw})


def test_an_agent_with_commands_does_not_compose() -> None:
    from sumo_acc.paths import data_dir

    robust = str(data_dir("agents") / "ddpg_robust.zip")
    with pytest.raises(UserInputError, match="init_agent: predict_delay composes"):
        _policy(init_agent=robust, predict_delay=0.1)


def test_cli_refuses_a_bad_predict_delay_before_any_work(tmp_path, capsys) -> None:
    from sumo_acc.cli import main

    run = tmp_path / "run"
    extra = ["--backend", "jax", "--no-batch-norm", "--init-agent", NOMINAL, "--obs-commands"]
    assert main(["train", "--out", str(run), *extra, "1", "--predict-delay", "0.3"]) == 2
    err = capsys.readouterr().err.strip()
    assert "obs_commands >= 3" in err and "\n" not in err and not run.exists()
