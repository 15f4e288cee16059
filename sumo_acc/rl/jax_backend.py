"""``sumo-acc train --backend jax``: the SB3 backend's DDPG compiled whole with JAX (sbx-rl).

The update rule is SBX's DDPG (``sbx.DDPG.update_critic``, ``update_actor``, ``soft_update``, on
the train states of :class:`sumo_acc.rl.jax_policy.ACCJaxPolicy`), called in SB3's order
(critic, actor, then both targets). What SBX lacks is added around it, by composition:

* the env runs inside JAX (:mod:`sumo_acc.rl.jax_env`), so collection, replay and updates of
  ``eval_every`` transitions are one compiled ``lax.scan`` (no Python per step);
* SB3's schedule of what happens when: random actions before ``learning_starts``, exploration
  noise (white or OU, reset at episode ends) added and clipped, bursts of ``gradient_steps``
  updates after every ``train_freq`` transitions once past ``learning_starts``, uniform replay
  sampling with replacement, SB3's linear learning-rate decay, and the Polyak-averaged actor
  blended in after each transition;
* validation on the fixed set with the numpy actor the DRL controller uses, best-model and
  checkpoint files, the Monitor / CSV / TensorBoard logs and ``run.json`` of the SB3 backend.

docs/rl.md ("JAX backend") lists the differences from the SB3 backend; there is no Python
object per transition, so ``eval.csv`` rows come at multiples of ``eval_every`` exactly.
"""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from sbx import DDPG as SBXDDPG
from sbx.common.type_aliases import RLTrainState

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.rl import jax_env
from sumo_acc.rl.config import PLAIN_BN_CLIPS, TrainConfig
from sumo_acc.rl.jax_policy import ACCJaxPolicy, set_learning_rate
from sumo_acc.rl.jax_train import check_config
from sumo_acc.rl.randomisation import (
    Domain,
    anchor_actor,
    jax_reset,
    jax_step,
    prediction,
    robust_validation_cost,
    warm_start,
)

# DDPG as SB3 and SBX define it: target-policy noise of 0.1 clipped to 0, i.e. none.
TARGET_NOISE, TARGET_NOISE_CLIP = 0.1, 0.0
# run.json's name for what progress.csv's train/*_loss hold; runs without it logged the run's
# loss sums over the chunk's updates (docs/rl.md, "Batch renormalisation and wider critics")
LOSS_LOG = "chunk mean"
# TD3's clip of its target-policy noise, in stds (Fujimoto et al. 2018: 0.5 at a std of 0.2).
TD3_CLIP_STDS = 2.5


class Replay(NamedTuple):
    """The replay memory (``done`` is always 0: COM episodes end by truncation only)."""

    obs: jax.Array  # (N, d) observations (d = 3 + the commands in the observation)
    act: jax.Array  # (N, 1) actions taken, noise included, in [-1, 1]
    rew: jax.Array  # (N,) rewards
    nxt: jax.Array  # (N, d) next observations


class Carry(NamedTuple):
    """Everything a training run is: nets, optimisers, replay, env, noise, counters, RNG."""

    actor: RLTrainState
    critic: RLTrainState
    avg: Any  # Polyak-averaged actor parameters (a copy of the live ones if off)
    replay: Replay
    pos: jax.Array  # next replay slot
    size: jax.Array  # filled replay slots
    x: jax.Array  # env state [e, e_v, a] (the observation)
    k: jax.Array  # steps into the episode
    noise: jax.Array  # OU noise state (1,) [action units]
    ep_ret: jax.Array  # reward summed over the episode so far
    t: jax.Array  # transitions collected
    trained_at: jax.Array  # t of the last update burst
    key: jax.Array
    losses: jax.Array  # (critic, actor) loss summed over the run's updates (SBX's scale)
    n_updates: jax.Array  # gradient steps
    # the randomised env's episode (sumo_acc.rl.randomisation.Episode); None when not randomised
    dr: Any = None
    # the anchor's actor parameters (sumo_acc.rl.randomisation.anchor_actor); None without one
    anchor: Any = None


@dataclass(frozen=True)
class Schedule:
    """The static numbers of a run (compiled into the training program)."""

    total: int  # transitions [-]
    learning_starts: int
    train_freq: int
    gradient_steps: int  # per burst
    batch_size: int
    buffer_size: int
    gamma: float
    tau: float
    actor_lr: float
    critic_lr: float
    lr_decay: bool
    sigma: float  # exploration noise std [action units]
    ou_theta_dt: float  # OU: theta dt (0: white noise)
    ou_scale: float  # OU: sigma_ou sqrt(dt)
    avg_decay: float
    domain: Domain | None = None  # what the episodes are drawn from (None: the nominal env)
    batch_norm: bool = False  # sumo_acc.rl.jax_bn's nets and update
    soft_stats: bool = False  # batch norm: targets' running statistics soft-updated with tau
    bn_td: str = "replay"  # batch norm: TrainConfig.bn_td (sumo_acc.rl.jax_bn.critic_update)
    actor_from: int = 0  # transitions before which the actor's learning rate is 0 (0: none)
    anchor_weight: float = 0.0  # of the anchor term in the actor loss (0: SBX's loss)
    anchor_width: float = 0.0  # [m] its Gaussian width in e (0: the same weight everywhere)
    target_noise: float = 0.0  # TD3 target smoothing std [action units] (0: DDPG's target)

    @classmethod
    def of(cls, config: TrainConfig, params: ACCParams) -> Schedule:
        """The schedule of ``config`` (SB3's noise conventions, see ``exploration_noise``)."""
        sigma = params.u_spread_to_action(config.noise_std)
        theta_dt = ou_scale = 0.0
        if config.noise_type == "ou" and sigma > 0:
            theta_dt = params.dt / config.noise_corr_s
            if theta_dt >= 1.0:
                raise UserInputError(
                    f"noise_corr_s must exceed the control step {params.dt} s, "
                    f"got {config.noise_corr_s}"
                )
            ou_scale = sigma * float(np.sqrt(1.0 - (1.0 - theta_dt) ** 2))
        steps = config.gradient_steps if config.gradient_steps > 0 else config.train_freq
        return cls(
            config.total_steps,
            config.learning_starts,
            config.train_freq,
            steps,
            config.batch_size,
            config.buffer_size,
            config.gamma,
            config.tau,
            config.actor_lr,
            config.critic_lr,
            config.lr_decay,
            sigma,
            theta_dt,
            ou_scale,
            config.policy_avg,
            Domain.of(config, params),
            config.use_batch_norm,
            actor_from=config.learning_starts + config.hold_actor if config.hold_actor else 0,
            anchor_weight=config.anchor_weight if config.anchor_agent else 0.0,
            anchor_width=config.anchor_width,
            bn_td=config.bn_td,
            target_noise=params.u_spread_to_action(config.target_noise),
        )


def build_policy(config: TrainConfig, params: ACCParams) -> tuple[ACCJaxPolicy, jax.Array]:
    """SBX policy with initialised train states, and the run's PRNG key (from the seed)."""
    env = training_env(config, params)
    policy = ACCJaxPolicy(
        env.observation_space,
        env.action_space,
        lambda _: config.actor_lr,
        net_arch=config.net_arch,
        n_critics=1,
        obs_scale=config.full_obs_scale,
        pin_action=params.u_to_action(0.0) if config.pin_equilibrium else None,
        dead_zone=config.dead_zone,
        reward_params=params if config.reward_critic else None,
        batch_norm=config.use_batch_norm,
        bn_layout=config.bn_layout,
        bn_options=bn_options(config),
    )
    key = policy.build(jax.random.PRNGKey(config.seed), lambda _: config.actor_lr, config.critic_lr)
    if config.init_agent:
        warm_start(policy, config.init_agent, prediction(config, params))
    return policy, key


def bn_options(config: TrainConfig) -> Any:
    """The BN layers' :class:`sumo_acc.rl.jax_bn.BNOptions` of ``config`` (ninth stop)."""
    from sumo_acc.rl.jax_bn import BNOptions

    r_max, d_max = config.bn_renorm
    renorm = config.bn_renorm != PLAIN_BN_CLIPS  # clips 1 0 are plain batch norm
    return BNOptions(config.bn_momentum, renorm, r_max, d_max, config.bn_renorm_warmup)


def training_env(config: TrainConfig, params: ACCParams) -> Any:
    """The gym env of the run's observation (its spaces; with ``obs_commands`` the commands)."""
    from sumo_acc.envs.com_env import CarFollowingEnv

    if config.obs_commands == 0:
        return CarFollowingEnv(params)
    return CarFollowingEnv(params, config={"obs_commands": config.obs_commands})


def initial_carry(
    policy: ACCJaxPolicy, key: jax.Array, sched: Schedule, anchor: Any = None
) -> Carry:
    """A run before its first transition (one compiled call); ``anchor``: the anchor's actor."""
    fresh = jax.jit(partial(_fresh_carry, sched=sched))
    return fresh(policy.actor_state, policy.qf_state, key)._replace(anchor=anchor)


def _fresh_carry(
    actor: RLTrainState, critic: RLTrainState, key: jax.Array, sched: Schedule
) -> Carry:
    n = sched.buffer_size
    key, reset_key = jax.random.split(key)
    zero = jnp.zeros((), jnp.float32)

    def copy(tree: Any) -> Any:  # distinct buffers: the carry is donated to XLA leaf by leaf
        return jax.tree.map(jnp.copy, tree)

    x0, dr = jax_env.sample_state(reset_key), None
    d = 3  # observation width
    if sched.domain is not None:
        x0, dr = jax_reset(sched.domain, reset_key, jax, jnp)
        d += sched.domain.n_commands
    carry = Carry(
        actor=actor.replace(target_params=copy(actor.target_params)),
        critic=critic.replace(target_params=copy(critic.target_params)),
        avg=copy(actor.params),
        replay=Replay(
            jnp.zeros((n, d), jnp.float32),
            jnp.zeros((n, 1), jnp.float32),
            jnp.zeros((n,), jnp.float32),
            jnp.zeros((n, d), jnp.float32),
        ),
        pos=jnp.zeros((), jnp.int32),
        size=jnp.zeros((), jnp.int32),
        x=x0,
        k=jnp.zeros((), jnp.int32),
        noise=jnp.zeros((1,), jnp.float32),
        ep_ret=zero,
        t=jnp.zeros((), jnp.int32),
        trained_at=jnp.zeros((), jnp.int32),
        key=key,
        losses=jnp.zeros((2,), jnp.float32),
        n_updates=jnp.zeros((), jnp.int32),
        dr=dr,
    )
    return jax.tree.map(jnp.asarray, carry)  # the train states' step counters are Python ints


class Batch(NamedTuple):
    """A mini-batch of transitions (``done`` is 0 throughout, see :class:`Replay`)."""

    obs: jax.Array
    act: jax.Array
    rew: jax.Array
    nxt: jax.Array


class Anchor(NamedTuple):
    """The anchor term of the actor loss (docs/rl.md, "A robust agent anchored ...")."""

    params: Any  # the anchor's actor parameters, in the run's architecture
    weight: float  # lambda [-] (actions in [-1, 1])
    width: float  # [m] Gaussian width of lambda in the gap error e; 0: lambda everywhere


def anchor_weights(obs: jax.Array, anchor: Anchor) -> jax.Array:
    """Each sample's weight: lambda, times exp(-(e / width)^2 / 2) if width > 0 (e = obs[:, 0])."""
    if anchor.width <= 0:
        return jnp.full(obs.shape[:1], anchor.weight, jnp.float32)
    return anchor.weight * jnp.exp(-0.5 * jnp.square(obs[:, 0] / anchor.width))


def anchored_actor_loss(
    params: Any, actor: RLTrainState, critic: RLTrainState, obs: jax.Array, anchor: Anchor
) -> jax.Array:
    """SBX's actor loss -mean Q(s, pi(s)) plus mean w(s) (pi(s) - pi_anchor(s))^2 (TD3+BC's).

    The behaviour-cloning term of Fujimoto and Gu (2021), towards the anchor agent's action on
    the same (observed) state instead of the replay's.
    """
    act = actor.apply_fn(params, obs)
    q = jnp.min(critic.apply_fn(critic.params, obs, act), axis=0)
    gap = jnp.sum(jnp.square(act - actor.apply_fn(anchor.params, obs)), axis=-1)
    return -q.mean() + jnp.mean(anchor_weights(obs, anchor) * gap)


def anchored_update_actor(
    actor: RLTrainState, critic: RLTrainState, obs: jax.Array, anchor: Anchor
) -> tuple[RLTrainState, jax.Array]:
    """One Adam step of the actor on :func:`anchored_actor_loss`; the state and the loss."""
    loss, grads = jax.value_and_grad(anchored_actor_loss)(actor.params, actor, critic, obs, anchor)
    return actor.apply_gradients(grads=grads), loss


def target_smoothing(sigma: float) -> tuple[float, float]:
    """(std, clip) of the target-policy noise [action units]: DDPG's none, or TD3's at ``sigma``.

    docs/rl.md, "Ninth stop": TD3's smoothing of the critic's target, Q'(s', clip(mu'(s') +
    clip(sigma N(0, 1), -c, c), -1, 1)) with c = TD3_CLIP_STDS sigma.
    """
    if sigma <= 0:
        return TARGET_NOISE, TARGET_NOISE_CLIP
    return sigma, TD3_CLIP_STDS * sigma


def ddpg_update(
    actor: RLTrainState,
    critic: RLTrainState,
    batch: Batch,
    gamma: float,
    tau: float,
    key: jax.Array,
    anchor: Anchor | None = None,
    target_noise: float = 0.0,
) -> tuple[RLTrainState, RLTrainState, jax.Array, jax.Array]:
    """One DDPG update, SBX's functions in SB3's order: critic, actor, then both targets.

    Returns the new states, (SBX critic loss, actor loss) and the key. SBX's critic loss is
    ``0.5 * MSE``, half SB3's ``MSE``; Adam's step does not depend on that factor (to ``eps``).
    With ``anchor`` the actor's step is :func:`anchored_update_actor`'s instead of SBX's; with
    ``target_noise`` [action units] the critic's target is TD3's (:func:`target_smoothing`).
    """
    n = batch.rew.shape[0]
    noise, clip = target_smoothing(target_noise)
    critic, critic_loss, key = SBXDDPG.update_critic(
        actor,
        critic,
        batch.obs,
        batch.act,
        batch.nxt,
        batch.rew,
        jnp.zeros((n,), jnp.float32),
        jnp.full((n,), gamma, jnp.float32),
        noise,
        clip,
        key,
    )
    if anchor is None:
        actor, critic, actor_loss, key = SBXDDPG.update_actor(actor, critic, batch.obs, key)
    else:
        actor, actor_loss = anchored_update_actor(actor, critic, batch.obs, anchor)
    critic, actor = SBXDDPG.soft_update(tau, critic, actor)
    return actor, critic, jnp.stack([critic_loss, actor_loss]), key


def gradient_step(c: Carry, sched: Schedule, key: jax.Array) -> Carry:
    """:func:`ddpg_update` on a mini-batch drawn uniformly, with replacement, from the replay."""
    key, idx_key = jax.random.split(key)
    idx = jax.random.randint(idx_key, (sched.batch_size,), 0, c.size)
    batch = Batch(*(a[idx] for a in c.replay))
    if sched.batch_norm:
        from sumo_acc.rl.jax_bn import bn_update

        actor, critic, losses = bn_update(
            c.actor, c.critic, batch, sched.gamma, sched.tau, sched.soft_stats, sched.bn_td
        )
    else:
        anchor = None
        if sched.anchor_weight > 0:  # docs/rl.md, "A robust agent anchored to the nominal one"
            anchor = Anchor(c.anchor, sched.anchor_weight, sched.anchor_width)
        actor, critic, losses, _ = ddpg_update(
            c.actor, c.critic, batch, sched.gamma, sched.tau, key, anchor, sched.target_noise
        )
    return c._replace(
        actor=actor, critic=critic, losses=c.losses + losses, n_updates=c.n_updates + 1
    )


def train_burst(c: Carry, sched: Schedule) -> Carry:
    """``gradient_steps`` updates at SB3's learning rates for the current progress."""
    progress = 1.0 - c.t.astype(jnp.float32) / sched.total if sched.lr_decay else jnp.float32(1.0)
    actor_lr = sched.actor_lr * progress
    if sched.actor_from > 0:  # the critic learns first (docs/rl.md, "The robust agent")
        actor_lr = jnp.where(c.t < sched.actor_from, 0.0, actor_lr)
    c = c._replace(
        actor=set_learning_rate(c.actor, actor_lr),
        critic=set_learning_rate(c.critic, sched.critic_lr * progress),
    )
    key, sub = jax.random.split(c.key)
    keys = jax.random.split(sub, sched.gradient_steps)
    c = jax.lax.fori_loop(
        0, sched.gradient_steps, lambda i, cc: gradient_step(cc, sched, keys[i]), c
    )
    return c._replace(key=key, trained_at=c.t)


def _explore(
    c: Carry, obs: jax.Array, sched: Schedule, act_key: jax.Array, noise_key: jax.Array
) -> tuple[jax.Array, jax.Array]:
    """The action at ``obs`` (random before ``learning_starts``, noise added), and the noise."""
    policy_action = c.actor.apply_fn(c.actor.params, obs[None])[0]
    random_action = jax.random.uniform(act_key, (1,), jnp.float32, -1.0, 1.0)
    action = jnp.where(c.t < sched.learning_starts, random_action, jnp.clip(policy_action, -1, 1))
    white = jax.random.normal(noise_key, (1,), jnp.float32)
    if sched.ou_theta_dt > 0:  # SB3's OU process, stationary std sigma
        noise = c.noise * (1.0 - sched.ou_theta_dt) + sched.ou_scale * white
    else:
        noise = sched.sigma * white
    return jnp.clip(action + noise, -1.0, 1.0), noise


def _advance(
    c: Carry, action: jax.Array, sched: Schedule, params: ACCParams, keys: jax.Array
) -> tuple[jax.Array, jax.Array, Any, Any]:
    """(observation, next true state, next observation, next episode) of the env.

    The nominal env observes its state; the randomised one (sumo_acc.rl.randomisation) its
    episode's noisy observation, and draws a fresh episode at the end of one (its ``dr``).
    """
    if sched.domain is None:
        x_next, _ = jax_env.step(c.x, action, params)
        return c.x, x_next, x_next, None
    u = jax_env.action_to_u(action[0], params)
    x_next, dr = jax_step(sched.domain, c.x, c.dr, u, keys, params, jax, jnp)
    return c.dr.obs, x_next, dr.obs, dr


def env_step(
    c: Carry, sched: Schedule, params: ACCParams
) -> tuple[Carry, tuple[jax.Array, jax.Array]]:
    """One transition: act (random before ``learning_starts``), add noise, step, store."""
    if sched.domain is None:
        key, act_key, noise_key, reset_key = jax.random.split(c.key, 4)
        obs, dr_key = c.x, reset_key
    else:
        key, act_key, noise_key, reset_key, dr_key = jax.random.split(c.key, 5)
        obs = c.dr.obs
    action, noise = _explore(c, obs, sched, act_key, noise_key)
    rew = jax_env.reward(c.x, action, params)  # the true state's, whatever was observed
    obs, x_next, obs_next, dr = _advance(c, action, sched, params, dr_key)
    r = c.replay
    replay = Replay(
        r.obs.at[c.pos].set(obs),
        r.act.at[c.pos].set(action),
        r.rew.at[c.pos].set(rew),
        r.nxt.at[c.pos].set(obs_next),
    )
    k = c.k + 1
    done = k >= params.n_steps
    ep_ret = c.ep_ret + rew
    avg = c.avg
    if sched.avg_decay > 0:
        avg = jax.tree.map(lambda a, w: a + (1.0 - sched.avg_decay) * (w - a), avg, c.actor.params)
    if sched.domain is None:
        x_new = jnp.where(done, jax_env.sample_state(reset_key), x_next)
    else:
        fresh_x, fresh = jax_reset(sched.domain, reset_key, jax, jnp, c.t)
        x_new = jnp.where(done, fresh_x, x_next)
        dr = jax.tree.map(lambda a, b: jnp.where(done, a, b), fresh, dr)
    c = c._replace(
        replay=replay,
        pos=(c.pos + 1) % sched.buffer_size,
        size=jnp.minimum(c.size + 1, sched.buffer_size),
        x=x_new,
        k=jnp.where(done, 0, k),
        noise=jnp.where(done, 0.0, noise),
        ep_ret=jnp.where(done, 0.0, ep_ret),
        t=c.t + 1,
        key=key,
        avg=avg,
        dr=dr,
    )
    return c, (done, ep_ret)


def run_chunk(c: Carry, sched: Schedule, params: ACCParams, n: int) -> tuple[Carry, Any]:
    """``n`` transitions (a multiple of ``train_freq``), each burst's pending update first.

    SB3 updates after collecting ``train_freq`` transitions; doing the pending burst at the
    start of the next one keeps that order and leaves a chunk's end where SB3 validates (after
    the transition, before its update). The last burst's update of a run stays pending (it
    would come after the last validation); a resumed run does it first, so resuming continues
    the same computation. Returns per transition (episode ended, its return).
    """

    def burst(cc: Carry, _: None) -> tuple[Carry, Any]:
        due = (cc.t > sched.learning_starts) & (cc.trained_at < cc.t)
        cc = jax.lax.cond(due, partial(train_burst, sched=sched), lambda x: x, cc)
        return jax.lax.scan(
            lambda x, _: env_step(x, sched, params), cc, None, length=sched.train_freq
        )

    c, (done, ret) = jax.lax.scan(burst, c, None, length=n // sched.train_freq)
    return c, (done.reshape(-1), ret.reshape(-1))


class Program:
    """The compiled chunks of one run, one per chunk length used."""

    def __init__(self, sched: Schedule, params: ACCParams) -> None:
        self.sched = sched
        self.params = params
        self._chunks: dict[int, Callable[[Carry], Any]] = {}
        self.compile_s = 0.0  # JIT compilation (or persistent-cache loading) so far [s]

    def chunk(self, n: int, carry: Carry) -> Callable[[Carry], Any]:
        """``run_chunk`` of ``n`` transitions compiled for ``carry`` (which it donates)."""
        if n not in self._chunks:
            t0 = time.perf_counter()
            fn = jax.jit(
                partial(run_chunk, sched=self.sched, params=self.params, n=n), donate_argnums=0
            )
            self._chunks[n] = fn.lower(carry).compile()
            self.compile_s += time.perf_counter() - t0
        return self._chunks[n]


def save_carry(c: Carry, path: Path) -> None:
    """Write the whole run state (replay trimmed to its filled part) as ``.npz``."""
    c = jax.device_get(c)
    size = int(c.size)
    filled = [np.asarray(a)[:size] for a in c.replay]
    trimmed = c._replace(replay=Replay(*filled))  # type: ignore[arg-type]  # numpy, to be saved
    leaves = jax.tree.leaves(trimmed)
    np.savez(path, *[np.asarray(leaf) for leaf in leaves])


def load_carry(path: Path, template: Carry) -> Carry:
    """Inverse of :func:`save_carry` onto ``template`` (same configuration)."""
    with np.load(path) as data:
        leaves = [data[f"arr_{i}"] for i in range(len(data.files))]
    tmpl_leaves, treedef = jax.tree.flatten(template)
    if len(leaves) != len(tmpl_leaves):
        raise UserInputError(f"{path} does not match this configuration")
    full = []
    n_rep = len(template.replay)
    # Replay leaves sit after actor, critic and avg in the flattened order.
    first = len(jax.tree.leaves((template.actor, template.critic, template.avg)))
    for i, (leaf, ref) in enumerate(zip(leaves, tmpl_leaves, strict=True)):
        ref = np.asarray(ref)
        if first <= i < first + n_rep:
            padded = np.zeros(ref.shape, ref.dtype)
            padded[: len(leaf)] = leaf
            leaf = padded
        if leaf.shape != ref.shape:
            raise UserInputError(f"{path} does not match this configuration")
        full.append(jnp.asarray(leaf, dtype=ref.dtype))
    return jax.tree.unflatten(treedef, full)


class _Stop:
    """Ctrl-C sets a flag, checked between chunks, instead of interrupting a compiled call."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: Any = None

    def __enter__(self) -> _Stop:
        def handler(signum: int, frame: Any) -> None:
            self.requested = True

        self._previous = signal.signal(signal.SIGINT, handler)
        return self

    def __exit__(self, *exc: object) -> None:
        signal.signal(signal.SIGINT, self._previous)


@contextmanager
def _progress(enabled: bool, total: int, done: int) -> Iterator[Any]:
    """A tqdm bar over transitions (a no-op one when disabled)."""
    from tqdm import tqdm

    bar = tqdm(total=total, initial=done, unit="step", disable=not enabled, smoothing=0.1)
    try:
        yield bar
    finally:
        bar.close()


def jax_versions() -> dict[str, str]:
    """Versions of the JAX stack (beside :func:`sumo_acc.provenance.versions`)."""
    from importlib import metadata

    return {name: metadata.version(name) for name in ("jax", "jaxlib", "flax", "optax", "sbx-rl")}


class Run:
    """A run's files as the SB3 backend writes them: validation, best model, checkpoints, logs."""

    def __init__(
        self, config: TrainConfig, out_dir: Path, params: ACCParams, prior: dict[str, Any]
    ) -> None:
        from stable_baselines3.common.monitor import ResultsWriter

        from sumo_acc.rl.evaluation import validation_states
        from sumo_acc.rl.train import build_model, make_env

        self.config, self.out_dir, self.params = config, out_dir, params
        self.states = validation_states(config.n_val)
        # The SB3 model of the same architecture that writes the agent files (never trained).
        self.env = make_env(params, 1, None, config.seed)
        if config.obs_commands:  # the agent file's observation space holds the commands
            from stable_baselines3.common.vec_env import DummyVecEnv

            self.env.close()
            self.env = DummyVecEnv([lambda: training_env(config, params)])
        # the critic's own widths (TrainConfig.critic_hidden) as SB3's net_arch dict
        self.sb3 = build_model(
            config, self.env, params, policy_overrides={"net_arch": config.net_arch}
        )
        self.best = float(prior.get("best_val_cost", float("inf")))
        self.best_step = int(prior.get("best_step", -1))
        self.wall_before = float(prior.get("wall_s", 0.0))
        self.t_start = time.perf_counter()
        monitor = out_dir / "train.monitor.csv"
        self.monitor = ResultsWriter(
            str(monitor),
            header={"t_start": time.time(), "env_id": "sumo_acc/CarFollowing-v0"},
            override_existing=not monitor.exists(),
        )
        self.ep_len = params.n_steps
        self._updates_logged, self._losses_logged = 0, np.zeros(2)

    def wall(self) -> float:
        """Training wall time so far, including earlier segments of a resumed run [s]."""
        return self.wall_before + time.perf_counter() - self.t_start

    def load(self, c: Carry, actor: Any) -> None:
        """Put ``actor`` (live or averaged parameters) and the rest of ``c`` into the SB3 model."""
        from sumo_acc.rl.jax_policy import to_sb3

        to_sb3(
            self.sb3.policy, actor, c.critic.params, c.actor.target_params, c.critic.target_params
        )
        self.sb3.num_timesteps = int(c.t)

    def cost(self) -> float:
        """Mean validation cost of the actor now in the SB3 model, run as the DRL controller."""
        from sumo_acc.controllers.drl import numpy_actor
        from sumo_acc.rl.evaluation import com_episode_costs

        actor = numpy_actor(self.sb3.policy)
        if self.config.randomised:  # docs/rl.md, "The robust agent": delays and wide states
            return robust_validation_cost(actor, self.config, self.params)
        return float(np.mean(com_episode_costs(actor, self.states, self.params)))

    def validate(self, c: Carry, logger: Any) -> None:
        """Validate live (and averaged) actor, keep the best, append to ``eval.csv``."""
        from sumo_acc.rl.train import BEST, EVAL_CSV, save_agent, save_snapshot

        step = int(c.t)
        self.load(c, c.actor.params)
        cost = self.cost()
        if self.config.snapshots:
            save_snapshot(self.sb3, self.out_dir, step, "live")
        avg_cost = math.nan
        if self.config.policy_avg > 0:
            self.load(c, c.avg)
            avg_cost = self.cost()
            if self.config.snapshots:
                save_snapshot(self.sb3, self.out_dir, step, "avg")
            if avg_cost < min(cost, self.best):
                self.best, self.best_step = avg_cost, step
                save_agent(self.sb3, self.out_dir / BEST)
            self.load(c, c.actor.params)
        if cost < self.best:
            self.best, self.best_step = cost, step
            save_agent(self.sb3, self.out_dir / BEST)
        path = self.out_dir / EVAL_CSV
        new = not path.exists()
        with path.open("a", newline="") as fh:
            writer = csv.writer(fh)
            if new:
                writer.writerow(["steps", "wall_s", "val_cost", "val_cost_avg", "best_val_cost"])
            avg_text = "" if math.isnan(avg_cost) else f"{avg_cost:.6f}"
            wall = f"{self.wall():.2f}"
            writer.writerow([step, wall, f"{cost:.6f}", avg_text, f"{self.best:.6f}"])
        logger.record("eval/val_cost", cost)
        if not math.isnan(avg_cost):
            logger.record("eval/val_cost_avg", avg_cost)
        logger.record("eval/best_val_cost", self.best)

    def mark_logged(self, c: Carry) -> None:
        """Count the updates and loss sums ``c`` holds as logged (a resumed run: its past)."""
        self._updates_logged = int(c.n_updates)
        self._losses_logged = np.asarray(c.losses, dtype=float)

    def log_chunk(self, c: Carry, done: np.ndarray, ret: np.ndarray, logger: Any) -> None:
        """Monitor rows of the episodes that ended, and the chunk's mean losses."""
        for r in ret[done]:
            self.monitor.write_row({"r": round(float(r), 6), "l": self.ep_len, "t": self.wall()})
        # The carry sums the losses over the whole run: the chunk's are the growth since the
        # last row (before the ninth stop the sum itself was divided, docs/rl.md).
        critic_loss, actor_loss = np.asarray(c.losses, dtype=float) - self._losses_logged
        n = int(c.n_updates) - self._updates_logged
        self.mark_logged(c)
        if n > 0:
            # SBX's critic loss is half SB3's (0.5 * MSE); logged on SB3's scale
            logger.record("train/critic_loss", 2.0 * float(critic_loss) / n)
            logger.record("train/actor_loss", float(actor_loss) / n)
        logger.record("train/n_updates", int(c.n_updates), exclude="tensorboard")
        logger.record("time/total_timesteps", int(c.t))
        logger.dump(int(c.t))

    def checkpoint(self, c: Carry) -> None:
        """The SB3 model of the live weights (checkpoint.zip) and the whole JAX state (.npz)."""
        from sumo_acc.rl.train import CHECKPOINT

        self.load(c, c.actor.params)
        self.sb3.save(self.out_dir / CHECKPOINT)
        save_carry(c, self.out_dir / JAX_STATE)

    def write_run(self, c: Carry, interrupted: bool, compile_s: float, sched: Schedule) -> None:
        """``run.json``: the SB3 backend's record plus the backend and the JAX versions."""
        from sumo_acc.provenance import provenance
        from sumo_acc.rl.train import EVAL_CSV, RUN_JSON, machine, run_command

        path = self.out_dir / EVAL_CSV
        rows = path.read_text().splitlines()[1:] if path.exists() else []
        steps = int(c.t)
        record = {
            "config": self.config.to_dict(),
            "seed": self.config.seed,
            "steps": steps,
            "wall_s": self.wall(),
            "steps_per_s": steps / max(self.wall(), 1e-9),
            "best_val_cost": self.best,
            "best_step": self.best_step,
            "evaluations": len(rows),
            "validation": {"n": len(self.states), "states": self.states.tolist()},
            "interrupted": interrupted,
            "backend": "jax",
            "bn_soft_stats": sched.soft_stats,
            "loss_log": LOSS_LOG,
            "jit_compile_s": compile_s,
            "jax_versions": jax_versions(),
            "xla_flags": os.environ.get("XLA_FLAGS", ""),
            "command": run_command(),
            "machine": machine(),
            **provenance(),
        }
        (self.out_dir / RUN_JSON).write_text(json.dumps(record, indent=2))

    def close(self) -> None:
        """Close the log files and the SB3 model's env."""
        self.monitor.close()
        self.env.close()


JAX_STATE = "checkpoint_jax.npz"


def train(
    config: TrainConfig,
    out_dir: Path,
    resume: bool = False,
    progress_bar: bool = True,
    params: ACCParams | None = None,
    tensorboard: bool = True,
    soft_stats: bool = False,
) -> Any:
    """Train per ``config`` into ``out_dir`` (as :func:`sumo_acc.rl.train.train`, JAX backend).

    ``soft_stats`` (batch norm only; not a :class:`TrainConfig` field, like the SB3 backend's
    ``policy_overrides``) soft-updates the targets' running statistics with ``tau`` instead of
    copying them (docs/rl.md, "Batch norm in JAX"). Ctrl-C stops after the chunk being run, saves
    a checkpoint and returns; ``resume`` continues bit for bit from ``checkpoint_jax.npz`` to
    ``config.total_steps`` transitions.
    """
    from stable_baselines3.common.logger import configure

    from sumo_acc.provenance import provenance
    from sumo_acc.rl.train import TrainResult, prepare_out_dir

    check_config(config)  # also done before jax is imported, by sumo_acc.rl.jax_train
    params = params or ACCParams()
    out_dir = Path(out_dir)
    provenance()  # cached now: the revision the run started from
    prior = prepare_out_dir(config, out_dir, resume, backend="jax")
    if resume and not (out_dir / JAX_STATE).is_file():
        raise UserInputError(f"cannot resume: no {JAX_STATE} in {out_dir}")
    sched = replace(Schedule.of(config, params), soft_stats=soft_stats)
    policy, key = build_policy(config, params)
    anchor = None
    if sched.anchor_weight > 0:
        anchor = anchor_actor(policy, config.anchor_agent, prediction(config, params))
    carry = initial_carry(policy, key, sched, anchor)
    if resume:
        carry = load_carry(out_dir / JAX_STATE, carry)
    run = Run(config, out_dir, params, prior)
    run.mark_logged(carry)
    logger = configure(str(out_dir), ["csv"] + (["tensorboard"] if tensorboard else []))
    program = Program(sched, params)
    with _Stop() as stop, _progress(progress_bar, config.total_steps, int(carry.t)) as bar:
        while int(carry.t) < config.total_steps and not stop.requested:
            n = min(config.eval_every, config.total_steps - int(carry.t))
            carry, (done, ret) = program.chunk(n, carry)(carry)
            run.validate(carry, logger)
            run.log_chunk(carry, np.asarray(done), np.asarray(ret), logger)
            run.checkpoint(carry)
            bar.update(n)
        run.checkpoint(carry)
        run.write_run(carry, stop.requested, program.compile_s, sched)
    run.close()
    return TrainResult(out_dir, run.best, int(carry.t), run.wall(), stop.requested)
