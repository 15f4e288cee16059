"""The moving-lead validation of the robust agent (docs/rl.md, "The robust agent")."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from sumo_acc.batch.com_kind import point_lead_episode
from sumo_acc.controllers.drl import DRLController
from sumo_acc.disturbance import OUConfig, ou_lead_profile
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir
from sumo_acc.plants.com import COMConfig
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.evaluation import validation_states
from sumo_acc.rl.randomisation import (
    LEAD_VALIDATION,
    delayed_costs,
    lead_paths,
    lead_validation_cost,
    robust_validation_cost,
)

P = ACCParams()
ROBUST = dict(rand_delay=(0.0, 0.4), init_e=(-15.0, 15.0), rand_lead_std=1.0, rand_lead_tau=6.0)


@pytest.mark.parametrize(
    ("agent", "delay"), [("ddpg_com.zip", 0.0), ("ddpg_robust.zip", 0.2), ("ddpg_com.zip", 0.35)]
)
def test_a_moving_lead_equals_the_loops_point_lead_episode(agent: str, delay: float) -> None:
    """delayed_costs behind an OU lead scores the batch engine's COM episode behind it."""
    ctrl = DRLController(data_dir("agents") / agent, P)
    lead = ou_lead_profile(OUConfig(0.8, 4.0), P.n_steps, P.dt, seed=3, v0=25.0)
    for x0 in validation_states(2):
        loop = point_lead_episode(ctrl, x0, COMConfig(delay=delay), 25.0 - x0[1], P, lead)
        k = ctrl.actor.weights[0].shape[1] - 3
        mine = delayed_costs(ctrl.actor, x0[None], P, delay, k, lead[:, None])
        np.testing.assert_allclose(mine, [loop.summary["cost"]], rtol=1e-5)


def test_a_still_lead_is_the_constant_speed_validation() -> None:
    ctrl = DRLController(data_dir("agents") / "ddpg_com.zip", P)
    states = validation_states(3)
    still = np.zeros((P.n_steps, 3))
    moving = delayed_costs(ctrl.actor, states, P, 0.2, 0, still)
    np.testing.assert_array_equal(moving, delayed_costs(ctrl.actor, states, P, 0.2))


def test_the_lead_paths_have_the_levels_std_and_start_at_rest() -> None:
    config = SimpleNamespace(rand_lead_std=1.0, rand_lead_tau=6.0)
    spec = LEAD_VALIDATION._replace(episodes=400)
    for level in spec.levels:
        paths = lead_paths(config, P.dt, level, spec)
        assert paths.shape == (spec.steps, spec.episodes) and not paths[0].any()
        # from rest the OU variance at step k is std^2 (1 - phi^(2k)) (the process's closed form)
        phi = np.exp(-P.dt / config.rand_lead_tau)
        k = spec.steps - 1
        want = level * np.sqrt(1.0 - phi ** (2 * k))
        assert np.std(paths[-1]) == pytest.approx(want, rel=0.1)


def test_each_level_weighs_alike() -> None:
    """A linear loop from the equilibrium scales with the lead: cost / level is level-free."""

    def coast(obs: np.ndarray) -> np.ndarray:  # u = 0: a linear policy, never clipped
        return np.full((np.atleast_2d(obs).shape[0], 1), P.u_to_action(0.0))

    config = SimpleNamespace(rand_lead_std=1.0, rand_lead_tau=6.0, rand_delay=(0, 0.4))
    config.obs_commands = 0
    per_level = []
    for level in LEAD_VALIDATION.levels:
        spec = LEAD_VALIDATION._replace(levels=(level,))
        per_level.append(lead_validation_cost(coast, config, P, spec))
    assert lead_validation_cost(coast, config, P) == pytest.approx(np.mean(per_level))
    # equal up to the cost's smoothing eps of |x| (docs/formulation.md section 2)
    np.testing.assert_allclose(per_level, per_level[0], rtol=1e-4)


def test_the_lead_weight_blends_the_moving_lead_validation() -> None:
    ctrl = DRLController(data_dir("agents") / "ddpg_com.zip", P)
    full = TrainConfig(**ROBUST, val_lead_weight=1.0)  # type: ignore[arg-type]
    assert full.randomised
    assert robust_validation_cost(ctrl.actor, full, P) == pytest.approx(
        lead_validation_cost(ctrl.actor, full, P)
    )
    half = TrainConfig(**ROBUST, val_lead_weight=0.5)  # type: ignore[arg-type]
    plain = TrainConfig(**ROBUST)  # type: ignore[arg-type]
    want = 0.5 * robust_validation_cost(ctrl.actor, plain, P) + 0.5 * lead_validation_cost(
        ctrl.actor, full, P
    )
    assert robust_validation_cost(ctrl.actor, half, P) == pytest.approx(want)


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"val_lead_weight": -0.1}, "val_lead_weight"),
        ({"val_lead_weight": 1.5}, "val_lead_weight"),
        ({"val_lead_weight": float("nan")}, "val_lead_weight"),
        ({"val_lead_weight": 0.6, "val_nominal_weight": 0.6}, "at most 1"),
        ({"val_lead_weight": 0.5, "rand_lead_std": 0.0}, "rand-lead-std"),
    ],
)
def test_bad_lead_weights_are_user_input_errors(kw: dict[str, object], field: str) -> None:
    base = {**ROBUST, **kw}
    with pytest.raises(UserInputError, match=field):
        TrainConfig(**base)  # type: ignore[arg-type]


def test_the_actor_is_held_while_the_critic_warms_up(tiny_config) -> None:
    """hold_actor: the actor's parameters stay the warm start's until learning_starts + it."""
    import jax

    from sumo_acc.rl.jax_backend import Schedule, build_policy, initial_carry, run_chunk

    config = tiny_config(
        batch_norm=False, learning_starts=16, hold_actor=16, train_freq=4, **ROBUST
    )
    sched = Schedule.of(config, P)
    assert sched.actor_from == 32
    policy, key = build_policy(config, P)
    carry = initial_carry(policy, key, sched)
    leaves = jax.tree_util.tree_leaves

    def same(before: list, after: Any) -> bool:
        return all(np.array_equal(a, b) for a, b in zip(before, leaves(after), strict=True))

    actor0, critic0 = leaves(carry.actor.params), leaves(carry.critic.params)
    chunk = jax.jit(lambda c: run_chunk(c, sched, P, 8)[0])
    for _ in range(4):  # the bursts up to actor_from run with the actor's rate 0
        carry = chunk(carry)
    assert same(actor0, carry.actor.params) and not same(critic0, carry.critic.params)
    carry = chunk(carry)
    assert not same(actor0, carry.actor.params)


def test_a_negative_warmup_is_a_user_input_error() -> None:
    with pytest.raises(UserInputError, match="hold_actor"):
        TrainConfig(**ROBUST, hold_actor=-5)  # type: ignore[arg-type]
