"""The anchor term of the robust agent's actor loss (docs/rl.md, "A robust agent anchored ...")."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sumo_acc.controllers.drl import default_agent_path, load_actor, numpy_actor
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import TrainConfig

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


def _batch(n: int = 64) -> jax.Array:
    """Observations [e, e_v, a, K commands] spread over the wide states' ranges."""
    rng = np.random.default_rng(4)
    lo = np.array([-15.0, -5.0, -3.0] + [-3.0] * K)
    hi = np.array([15.0, 5.0, 2.0] + [2.0] * K)
    return jnp.asarray(rng.uniform(lo, hi, (n, 3 + K)), jnp.float32)


def _perturbed(policy: Any, scale: float = 0.05) -> Any:
    """The policy's actor state with its parameters moved off the warm start."""
    leaves, treedef = jax.tree.flatten(policy.actor_state.params)
    keys = jax.random.split(jax.random.PRNGKey(7), len(leaves))
    moved = [
        a + scale * jax.random.normal(k, a.shape, a.dtype)
        for a, k in zip(leaves, keys, strict=True)
    ]
    return policy.actor_state.replace(params=jax.tree.unflatten(treedef, moved))


@pytest.mark.parametrize(("weight", "width"), [(3.0, 0.0), (10.0, 1.5)])
def test_the_anchored_loss_equals_a_numpy_reference(weight: float, width: float) -> None:
    """SBX's actor loss plus mean w(e) |pi(s) - pi_nominal(s[:3])|^2, the nominal agent's
    action computed by the run-time controller's numpy actor on [e, e_v, a]."""
    from sbx import DDPG as SBXDDPG
    from stable_baselines3.common.vec_env import DummyVecEnv

    from sumo_acc.rl.jax_backend import Anchor, anchored_actor_loss, build_policy, training_env
    from sumo_acc.rl.jax_policy import to_sb3
    from sumo_acc.rl.randomisation import anchor_actor
    from sumo_acc.rl.train import build_model

    config = TrainConfig(**ROBUST)  # type: ignore[arg-type]
    policy, _ = build_policy(config, P)
    actor = _perturbed(policy)
    obs = _batch()
    anchor = Anchor(anchor_actor(policy, NOMINAL), weight, width)
    loss = anchored_actor_loss(actor.params, actor, policy.qf_state, obs, anchor)
    _, _, sbx_loss, _ = SBXDDPG.update_actor(actor, policy.qf_state, obs, jax.random.PRNGKey(0))
    sb3 = build_model(config, DummyVecEnv([lambda: training_env(config, P)]), P)
    to_sb3(sb3.policy, actor.params, policy.qf_state.params)
    x = np.asarray(obs, np.float64)
    live = numpy_actor(sb3.policy)(x)[:, 0]
    nominal = load_actor(default_agent_path())(x[:, :3])[:, 0]
    w = np.full(len(x), weight) if width == 0 else weight * np.exp(-0.5 * (x[:, 0] / width) ** 2)
    want = float(sbx_loss) + float(np.mean(w * (live - nominal) ** 2))
    assert float(loss) == pytest.approx(want, rel=1e-5, abs=1e-7)
    assert abs(want - float(sbx_loss)) > 1e-4  # the perturbation is large enough to count
    zero = anchored_actor_loss(actor.params, actor, policy.qf_state, obs, anchor._replace(weight=0))
    assert float(zero) == pytest.approx(float(sbx_loss), rel=1e-6)


def test_the_anchor_pulls_the_actor_to_the_nominal_agent() -> None:
    """Steps on the anchored loss bring a perturbed actor nearer the anchor than SBX's steps."""
    from sbx import DDPG as SBXDDPG

    from sumo_acc.rl.jax_backend import Anchor, anchored_update_actor, build_policy
    from sumo_acc.rl.randomisation import anchor_actor

    policy, _ = build_policy(TrainConfig(**ROBUST), P)  # type: ignore[arg-type]
    obs = _batch(256)
    params = anchor_actor(policy, NOMINAL)
    target = policy.actor.apply(params, obs)
    anchored = plain = _perturbed(policy)
    step = jax.jit(lambda a: anchored_update_actor(a, policy.qf_state, obs, Anchor(params, 100, 0)))
    for _ in range(60):
        anchored, _ = step(anchored)
        plain, _, _, _ = SBXDDPG.update_actor(plain, policy.qf_state, obs, jax.random.PRNGKey(0))

    def dist(state: Any) -> float:
        return float(jnp.mean(jnp.square(policy.actor.apply(state.params, obs) - target)))

    start = dist(_perturbed(policy))
    assert dist(anchored) < 0.5 * start and dist(anchored) < dist(plain)


def test_a_zero_anchor_weight_trains_bit_identically(tiny_config) -> None:
    """anchor_agent with weight 0 is today's training: the same schedule (so the same compiled
    program, static arguments compared by value) and the same carry after updates."""
    from sumo_acc.rl.jax_backend import Schedule, build_policy, initial_carry, run_chunk

    base = dict(ROBUST, learning_starts=16, train_freq=4)
    chunk = jax.jit(run_chunk, static_argnames=("sched", "params", "n"))
    carries, scheds = [], []
    for extra in ({}, {"anchor_agent": NOMINAL}):
        config = tiny_config(**base, **extra)
        sched = Schedule.of(config, P)
        policy, key = build_policy(config, P)
        carry = initial_carry(policy, key, sched)
        for _ in range(2):
            carry = chunk(carry, sched=sched, params=P, n=16)[0]
        carries.append(jax.tree.leaves(carry))
        scheds.append(sched)
    assert scheds[0] == scheds[1] and scheds[0].anchor_weight == 0.0
    assert int(carry.n_updates) > 0
    assert all(np.array_equal(a, b) for a, b in zip(*carries, strict=True))


def test_an_anchored_run_moves_and_records_its_anchor(tiny_config, tmp_path) -> None:
    """The anchor's parameters ride in the carry unchanged; the actor still learns."""
    from sumo_acc.rl.jax_backend import Schedule, build_policy, initial_carry, run_chunk
    from sumo_acc.rl.randomisation import anchor_actor

    config = tiny_config(
        **ROBUST, learning_starts=16, train_freq=4, anchor_agent=NOMINAL, anchor_weight=5.0,
        anchor_width=2.0,
    )  # fmt: skip
    sched = Schedule.of(config, P)
    assert (sched.anchor_weight, sched.anchor_width) == (5.0, 2.0)
    policy, key = build_policy(config, P)
    anchor = anchor_actor(policy, NOMINAL)
    carry = initial_carry(policy, key, sched, anchor)
    actor0 = jax.tree.leaves(carry.actor.params)
    chunk = jax.jit(lambda c: run_chunk(c, sched, P, 16)[0])
    for _ in range(2):
        carry = chunk(carry)
    assert all(
        np.array_equal(a, b) for a, b in zip(jax.tree.leaves(carry.anchor), actor0, strict=True)
    )
    moved = jax.tree.leaves(carry.actor.params)
    assert not all(np.array_equal(a, b) for a, b in zip(moved, actor0, strict=True))
    assert config.randomised and config.to_dict()["anchor_weight"] == 5.0


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"anchor_weight": -1.0, "anchor_agent": NOMINAL}, "anchor_weight must be in"),
        ({"anchor_weight": float("nan"), "anchor_agent": NOMINAL}, "anchor_weight must be in"),
        ({"anchor_weight": 2e6, "anchor_agent": NOMINAL}, "anchor_weight must be in"),
        ({"anchor_width": -0.5, "anchor_agent": NOMINAL}, "anchor_width must be in"),
        ({"anchor_width": float("inf"), "anchor_agent": NOMINAL}, "anchor_width must be in"),
        ({"anchor_weight": 1.0}, "need an anchor agent"),
        ({"anchor_width": 1.0}, "need an anchor agent"),
        ({"anchor_agent": "no/such/agent.zip"}, "no/such/agent.zip not found"),
        ({"anchor_agent": NOMINAL, "batch_norm": True, "pin_equilibrium": False}, "batch norm"),
    ],
)
def test_bad_anchor_settings_are_user_input_errors(kw: dict[str, Any], match: str) -> None:
    base = {**ROBUST, **kw}
    with pytest.raises(UserInputError, match=match):
        TrainConfig(**base)


def test_an_anchor_of_another_width_is_a_one_line_error() -> None:
    """An anchor with commands cannot be widened to a run of another number of them."""
    from sumo_acc.paths import data_dir
    from sumo_acc.rl.jax_backend import build_policy
    from sumo_acc.rl.randomisation import anchor_actor

    policy, _ = build_policy(TrainConfig(**{**ROBUST, "obs_commands": 3}), P)  # type: ignore[arg-type]
    with pytest.raises(UserInputError, match="anchor_agent"):
        anchor_actor(policy, str(data_dir("agents") / "ddpg_robust.zip"))


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--no-batch-norm", "--anchor-agent", NOMINAL], "need --backend jax"),
        (["--backend", "jax", "--no-batch-norm", "--anchor-weight", "2"], "anchor agent"),
        (["--backend", "jax", "--no-batch-norm", "--anchor-agent", "x.zip"], "x.zip not found"),
    ],
)
def test_cli_refuses_bad_anchors_before_any_work(tmp_path, capsys, extra, message) -> None:
    from sumo_acc.cli import main

    assert main(["train", "--out", str(tmp_path / "run"), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and not (tmp_path / "run").exists()
