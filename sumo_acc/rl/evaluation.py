"""Deterministic evaluation of a policy on fixed initial states (docs/formulation.md section 2).

The validation set used for model selection is drawn once, with a fixed seed, from the training
distribution (``TRAINING_RANGE``); it never contains the test grids of section 4.2. Episodes run
in lockstep on one :class:`~sumo_acc.envs.com_env.CarFollowingEnv` per initial state so the policy
is queried once per step for the whole batch. The cost is the unclipped episode cost of section 2
(the sum of stage costs), i.e. the figure the tables compare with IPO.

A second, larger set selects among a run's saved actors (docs/rl.md, "Selection that predicts
the grids"): :func:`selection_states` draws states uniformly from the box of each test grid of
section 4.2 (normal and cut-in), never the grid states themselves, and :func:`selection_figures`
scores an actor on them against IPO, as the grids are scored.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from sumo_acc.envs.com_env import CarFollowingEnv
from sumo_acc.model import com_step, cost_terms
from sumo_acc.params import GRIDS, TRAINING_RANGE, ACCParams, Grid, StateRange

VALIDATION_SEED = 20_240_613  # fixed: the validation set is part of the method, not a knob
VALIDATION_SIZE = 20

SELECTION_SEED = 20_241_218  # fixed, like VALIDATION_SEED; drawn apart from the validation set
SELECTION_SIZE = 100  # states per grid box

BatchPolicy = Callable[[np.ndarray], np.ndarray]  # (n, 3) observations -> (n, 1) actions in [-1, 1]


def validation_states(
    n: int = VALIDATION_SIZE, seed: int = VALIDATION_SEED, box: StateRange = TRAINING_RANGE
) -> np.ndarray:
    """The fixed validation initial states [e, e_v, a], shape (n, 3), uniform in ``box``."""
    if n < 1:
        raise ValueError(f"need at least one validation state, got n={n}")
    return box.sample(np.random.default_rng(seed), n)


def episode_costs(
    policy: BatchPolicy, states: np.ndarray, params: ACCParams | None = None
) -> np.ndarray:
    """Unclipped episode cost of ``policy`` from each initial state, shape (n,)."""
    params = params or ACCParams()
    states = np.atleast_2d(np.asarray(states, dtype=float))
    envs = [CarFollowingEnv(params) for _ in states]
    try:
        obs = np.stack(
            [env.reset(options={"x0": x0})[0] for env, x0 in zip(envs, states, strict=True)]
        )
        costs = np.zeros(len(envs))
        for _ in range(params.n_steps):
            actions = np.asarray(policy(obs), dtype=np.float64).reshape(len(envs), -1)
            if not np.all(np.isfinite(actions)):
                raise FloatingPointError("policy returned a non-finite action during evaluation")
            for i, env in enumerate(envs):
                obs_i, _, terminated, _, info = env.step(actions[i])
                obs[i] = obs_i
                costs[i] += info["cost"]
                if terminated:
                    raise RuntimeError("the COM evaluation env terminated unexpectedly")
        return costs
    finally:
        for env in envs:
            env.close()


def com_episode_costs(
    policy: BatchPolicy, states: np.ndarray, params: ACCParams | None = None
) -> np.ndarray:
    """:func:`episode_costs` for the COM env with its constant-speed lead, all states at once.

    The same episodes (the policy sees the float32 observation, its action is clipped to
    [-1, 1]; cost c(x_k, u_k) of docs/formulation.md section 2 summed over ``n_steps``), stepped
    as one (3, n) array through :func:`sumo_acc.model.com_step` instead of one env per state, so a
    validation costs milliseconds. Equal to :func:`episode_costs` to rounding while the ego
    moves: the error dynamics have no standstill rule (docs/plants.md), so an episode in which
    a policy brakes the ego to rest differs (the JAX training env shares this).
    """
    p = params or ACCParams()
    x = np.atleast_2d(np.asarray(states, dtype=float)).T.copy()  # (3, n)
    costs = np.zeros(x.shape[1])
    for _ in range(p.n_steps):
        u = policy_commands(policy, x, p)
        c_e, c_u, c_j = cost_terms(x[0], u, x[2], p)
        costs += c_e + c_u + c_j
        x = com_step(x, u, p)
    return costs


def policy_commands(policy: BatchPolicy, x: np.ndarray, p: ACCParams) -> np.ndarray:
    """The commands [m/s^2] of ``policy`` for the states ``x`` (shape (3, n)), as the env maps them.

    Float32 observations, actions clipped to [-1, 1] and mapped onto [u_min, u_max]; a
    non-finite action is an error (the training would otherwise score NaN).
    """
    actions = np.asarray(policy(x.T.astype(np.float32)), dtype=np.float64)
    if not np.all(np.isfinite(actions)):
        raise FloatingPointError("policy returned a non-finite action during evaluation")
    u0, u1 = p.action_to_u(0.0), p.action_to_u(1.0)
    return u0 + np.clip(actions.reshape(-1), -1.0, 1.0) * (u1 - u0)


def sb3_batch_policy(model: object) -> BatchPolicy:
    """Deterministic batch policy of an SB3 model (eval mode, clipped to the action space)."""

    def act(obs: np.ndarray) -> np.ndarray:
        action, _ = model.predict(obs, deterministic=True)  # type: ignore[attr-defined]
        return action

    return act


def grid_box(grid: Grid) -> StateRange:
    """The smallest box [e, e_v, a] that holds every state of ``grid`` [m, m/s, m/s^2]."""
    e, e_v, a = grid.e, grid.e_v, grid.a
    return StateRange(e=(min(e), max(e)), e_v=(min(e_v), max(e_v)), a=(min(a), max(a)))


def selection_states(n: int = SELECTION_SIZE, seed: int = SELECTION_SEED) -> dict[str, np.ndarray]:
    """``n`` states per test grid, uniform in the grid's box (:func:`grid_box`), shape (n, 3).

    One generator per grid, seeded ``seed + i`` in the order of ``GRIDS``, so a grid's states do
    not change when another grid is added.
    """
    if n < 1:
        raise ValueError(f"need at least one selection state per grid, got n={n}")
    return {
        name: grid_box(grid).sample(np.random.default_rng(seed + i), n)
        for i, (name, grid) in enumerate(GRIDS.items())
    }


def selection_figures(
    policy: BatchPolicy,
    states: Mapping[str, np.ndarray],
    ipo_mean: Mapping[str, float],
    params: ACCParams | None = None,
) -> dict[str, float]:
    """Mean cost increase over IPO [%] per grid box, and ``"score"``, their mean.

    ``ipo_mean`` is IPO's mean episode cost on the same states (``sumo_acc.rl.reference``); the
    figure is the grids' ratio of averages (docs/rl.md, "Selection that predicts the grids").
    """
    out = {
        name: 100.0 * (float(np.mean(com_episode_costs(policy, x, params))) / ipo_mean[name] - 1.0)
        for name, x in states.items()
    }
    out["score"] = float(np.mean(list(out.values())))
    return out
