"""Domain randomisation of the COM training env (docs/rl.md, "The robust agent").

Each training episode draws its own plant and disturbances from the ranges of
:class:`sumo_acc.rl.config.TrainConfig`'s ``rand_*`` fields: an actuation delay (uniform in
``rand_delay`` [s]), a powertrain lag (uniform in ``rand_tau`` [s]), an Ornstein-Uhlenbeck lead
acceleration (stationary std uniform in [0, ``rand_lead_std``] m/s^2, correlation time
``rand_lead_tau`` [s], the process of :mod:`sumo_acc.disturbance`) and Gaussian observation
noise on e and e_v (std uniform in [0, ``rand_noise``]); initial gap errors come from
``init_e`` [m]. The reward always uses the true state.

One text serves numpy and JAX (the array module is an argument): :func:`delayed_step` is the
delayed COM of :class:`sumo_acc.plants.com.COMPlant` (a command buffer; a delay that is not a
multiple of ``dt`` splits the step where the command switches; commands before t = 0 equal the
initial acceleration), integrated by :func:`sumo_acc.model.com_step`. Without the standstill
rule, like the JAX env (:mod:`sumo_acc.rl.jax_env`). :class:`Domain` is the JAX env's episode
sampler and step; :func:`robust_validation_cost` the numpy validation that selects the model.

This module imports no jax: the JAX functions receive ``jax`` and ``jax.numpy`` from the caller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.model import com_step, cost_terms, delay_split
from sumo_acc.params import TRAINING_RANGE, ACCParams, StateRange

# Delays [s] the robust validation scores every state at (those up to rand_delay's top).
VALIDATION_DELAYS = (0.0, 0.2, 0.4)


class LeadValidation(NamedTuple):
    """The moving-lead validation: a drive cycle's situation on the COM (docs/rl.md).

    Episodes start at the equilibrium behind OU leads (correlation time ``rand_lead_tau``,
    starting at zero acceleration) with the HFM's default delay: on a drive cycle the COM at
    that delay costs what the HFM does (docs/rl.md, "The robust agent"). Each level is a lead
    std as a fraction of ``rand_lead_std`` (the drive cycles' accelerations spread over 0.3 to
    1 m/s^2, docs/rl.md).
    """

    episodes: int  # per level [-]
    steps: int  # control steps per episode [-]
    delay: float  # actuation delay [s] (capped at rand_delay's top)
    seed: int  # of the lead paths [-]
    levels: tuple[float, ...]  # lead stds as fractions of rand_lead_std [-]


LEAD_VALIDATION = LeadValidation(8, 600, 0.2, 0x1EAD, (1.0 / 3.0, 2.0 / 3.0, 1.0))


class Lag(NamedTuple):
    """What :func:`sumo_acc.model.com_rhs` reads of the params, with a per-episode ``tau``."""

    t_g: Any  # time gap [s]
    tau: Any  # powertrain lag [s] (a traced value in JAX)


def buffer_length(max_delay: float, dt: float) -> int:
    """Commands kept for delays up to ``max_delay`` [s]: the newest, m late and m + 1 late."""
    m, _ = delay_split(max_delay, dt)
    return m + 2


def split_delay(delay: Any, dt: float, xp: Any) -> tuple[Any, Any]:
    """:func:`sumo_acc.model.delay_split` on arrays: (whole steps m, remainder r [s])."""
    m = xp.floor(delay / dt + 1e-9)
    rest = delay - m * dt
    return m.astype(xp.int32), xp.where(rest < 1e-9, 0.0, rest)


def delayed_step(
    x: Any, u: Any, hist: Any, m: Any, r: Any, lag: Any, a_lead: Any, dt: float, xp: Any
) -> tuple[Any, Any]:
    """One step of the delayed COM error state: (next x, new command buffer).

    ``x`` [e, e_v, a] (leading axis 3), ``u`` the command [m/s^2] sent now, ``hist`` the last
    commands (leading axis: newest first), ``m``/``r`` the delay split, ``lag`` the params (or a
    :class:`Lag`), ``a_lead`` held over the step. The command m steps old acts over the step,
    preceded for the first ``r`` seconds by the one m + 1 steps old (``COMPlant.step``).
    """
    hist = xp.concatenate([xp.asarray(u)[None], hist[:-1]], axis=0)
    applied, early = _take(hist, m, xp), _take(hist, m + 1, xp)
    x = com_step(x, early, lag, a_lead, h=r)
    return com_step(x, applied, lag, a_lead, h=dt - r), hist


def _take(hist: Any, m: Any, xp: Any) -> Any:
    """``hist[m]`` per column (m a scalar or one index per column)."""
    if xp is np and np.ndim(m) == 0:
        return hist[int(m)]
    if np.ndim(m) == 0:
        return hist[m]
    return xp.take_along_axis(hist, m[None], axis=0)[0]


@dataclass(frozen=True)
class Domain:
    """The ranges one training run draws its episodes from (static in the compiled program)."""

    delay: tuple[float, float]  # [s]
    tau: tuple[float, float]  # [s]
    lead_std: float  # largest stationary std of the OU lead [m/s^2]
    lead_phi: float  # OU one-step autocorrelation exp(-dt / T) [-]
    noise: tuple[float, float]  # largest observation noise std on e [m], e_v [m/s]
    init: StateRange  # initial states
    n_buf: int  # command buffer length
    dt: float  # control step [s]
    n_commands: int = 0  # last commands sent in the observation [-]
    ramp: int = 0  # transitions over which the delay range widens to ``delay`` (0: none)

    @classmethod
    def of(cls, config: Any, params: ACCParams) -> Domain | None:
        """The domain of a :class:`~sumo_acc.rl.config.TrainConfig`, or None when nothing varies."""
        if not config.randomised:
            return None
        tau = config.rand_tau if max(config.rand_tau) > 0 else (params.tau, params.tau)
        init = StateRange(tuple(config.init_e), TRAINING_RANGE.e_v, TRAINING_RANGE.a)
        return cls(
            tuple(config.rand_delay),
            tuple(tau),
            float(config.rand_lead_std),
            math.exp(-params.dt / config.rand_lead_tau),
            tuple(config.rand_noise),
            init,
            max(buffer_length(config.rand_delay[1], params.dt), config.obs_commands),
            params.dt,
            config.obs_commands,
            round(config.delay_curriculum * config.total_steps),
        )

    def delay_top(self, t: Any, jnp: Any) -> Any:
        """Top of the delay range after ``t`` transitions [s]: the curriculum's linear widening."""
        low, high = self.delay
        return low + (high - low) * jnp.minimum(1.0, t.astype(jnp.float32) / self.ramp)


class Episode(NamedTuple):
    """One episode's draw and the env's memory beyond [e, e_v, a] (JAX arrays)."""

    m: Any  # delay: whole steps [-] (int32)
    r: Any  # delay: remainder [s]
    tau: Any  # powertrain lag [s]
    lead_std: Any  # OU lead std [m/s^2]
    noise: Any  # (2,) observation noise std [m, m/s]
    hist: Any  # (n_buf,) commands sent, newest first [m/s^2]
    a_lead: Any  # lead acceleration now [m/s^2]
    obs: Any  # (3 + n_commands,) what the policy sees now


def jax_reset(dom: Domain, key: Any, jax: Any, jnp: Any, t: Any = None) -> tuple[Any, Episode]:
    """A fresh episode: the true initial state (3,) and its :class:`Episode` (float32).

    With a curriculum (``dom.ramp``) the delay is drawn up to :meth:`Domain.delay_top` after
    ``t`` transitions.
    """
    ks = jax.random.split(key, 8)
    f32 = jnp.float32
    low, high = jnp.asarray(dom.init.low, f32), jnp.asarray(dom.init.high, f32)
    x = jax.random.uniform(ks[0], (3,), f32, low, high)
    if dom.ramp > 0:
        top = dom.delay_top(jnp.zeros((), jnp.int32) if t is None else t, jnp)
        delay = jax.random.uniform(ks[1], (), f32, dom.delay[0], top)
    else:
        delay = jax.random.uniform(ks[1], (), f32, *dom.delay)
    m, r = split_delay(delay, dom.dt, jnp)
    tau = jax.random.uniform(ks[2], (), f32, *dom.tau)
    lead_std = jax.random.uniform(ks[3], (), f32, 0.0, dom.lead_std)
    noise = jax.random.uniform(ks[4], (2,), f32) * jnp.asarray(dom.noise, f32)
    a_lead = lead_std * jax.random.normal(ks[5], (), f32)
    hist = jnp.full((dom.n_buf,), x[2], f32)
    ep = Episode(m, r.astype(f32), tau, lead_std, noise, hist, a_lead, x)
    return x, ep._replace(obs=observe(x, ep, ks[6], jax, jnp, dom.n_commands))


def observe(x: Any, ep: Episode, key: Any, jax: Any, jnp: Any, n_commands: int = 0) -> Any:
    """The observation: the true state with this episode's noise on e and e_v, then commands.

    The last ``n_commands`` commands sent follow, oldest first (exact; the layout of the gym
    env's and the loop's ``Observation.commands``, docs/observation.md section 1).
    """
    kick = jax.random.normal(key, (2,), jnp.float32) * ep.noise
    obs = x + jnp.concatenate([kick, jnp.zeros((1,), jnp.float32)])
    if n_commands == 0:
        return obs
    return jnp.concatenate([obs, ep.hist[:n_commands][::-1].astype(jnp.float32)])


def jax_step(
    dom: Domain, x: Any, ep: Episode, u: Any, key: Any, p: ACCParams, jax: Any, jnp: Any
) -> tuple[Any, Episode]:
    """One step of the randomised env from true state ``x`` with command ``u`` [m/s^2].

    Returns (next true state, next :class:`Episode`); the reward is the caller's (the true
    state's, :func:`sumo_acc.rl.jax_env.reward`).
    """
    obs_key, lead_key = jax.random.split(key)
    lag = Lag(p.t_g, ep.tau)
    x_next, hist = delayed_step(x, u, ep.hist, ep.m, ep.r, lag, ep.a_lead, p.dt, jnp)
    kick = ep.lead_std * math.sqrt(1.0 - dom.lead_phi**2) * jax.random.normal(lead_key, ())
    ep = ep._replace(hist=hist, a_lead=dom.lead_phi * ep.a_lead + kick)
    x_next = x_next.astype(jnp.float32)
    return x_next, ep._replace(obs=observe(x_next, ep, obs_key, jax, jnp, dom.n_commands))


def warm_start(policy: Any, agent: str, predict: np.ndarray | None = None) -> None:
    """Start ``policy`` (an :class:`~sumo_acc.rl.jax_policy.ACCJaxPolicy`) from an agent zip.

    The actor, the critic and their targets take the agent's weights (the same architecture:
    hidden layers, pinning, reward critic); the optimisers start afresh. The curriculum of the
    robust agent: the nominal agent first, then the randomised domain (docs/rl.md). An agent
    without the commands in its observation starts a policy with them: their first-layer
    weights are zero, so the warm-started networks compute the agent's own functions; with
    ``predict`` (:func:`predictor`) they compute them on the predicted state instead.
    """
    a, q = policy.actor_state, policy.qf_state
    trees = _agent_trees(policy, agent, "init_agent", predict)
    policy.actor_state = a.replace(params=trees["actor"], target_params=trees["actor_target"])
    policy.qf_state = q.replace(params=trees["qf"], target_params=trees["qf_target"])


def anchor_actor(policy: Any, agent: str, predict: np.ndarray | None = None) -> Any:
    """The actor parameters of ``agent`` in ``policy``'s architecture (the anchor's network).

    As for :func:`warm_start`: an agent without commands gets zero weights on them, so the
    anchor computes the agent's action on [e, e_v, a] (docs/rl.md, "A robust agent anchored to
    the nominal one"); with ``predict`` (:func:`predictor`) on the predicted state.
    """
    return _agent_trees(policy, agent, "anchor_agent", predict)["actor"]


def _agent_trees(
    policy: Any, agent: str, field: str, predict: np.ndarray | None = None
) -> dict[str, Any]:
    """The four JAX trees of an agent zip, shaped as ``policy``'s (its inputs widened).

    With ``predict`` (the (3, 3 + K) map of :func:`predictor`) every network reads the
    predicted state: its first layer's state rows become ``predict.T @ rows``.
    """
    from sumo_acc.controllers.drl import load_policy
    from sumo_acc.rl.jax_policy import from_sb3

    a, q = policy.actor_state, policy.qf_state
    template = {"actor": a.params, "actor_target": a.target_params}
    template |= {"qf": q.params, "qf_target": q.target_params}
    trees = from_sb3(load_policy(Path(agent)), template)
    wide = {k: _widen_inputs(trees[k], template[k], agent, field) for k in trees}
    if predict is None:
        return wide
    for k in trees:
        _check_narrow(trees[k], agent, field)
    return {k: _predicted_inputs(wide[k], predict) for k in wide}


def _check_narrow(tree: Any, agent: str, field: str) -> None:
    """Only an agent on [e, e_v, a] composes with the predictor (its commands would be lost)."""
    kernel = tree["params"]["mu" if "mu" in tree["params"] else "qf0"]["l0"]["kernel"]
    if kernel.shape[0] != (3 if "mu" in tree["params"] else 4):
        raise UserInputError(
            f"TrainConfig.{field}: predict_delay composes an agent on [e, e_v, a] only; "
            f"{agent} reads {kernel.shape[0]} inputs"
        )


def _predicted_inputs(tree: Any, predict: np.ndarray) -> Any:
    """``tree`` whose first layers read the predicted state: rows ``predict.T @ rows[:3]``.

    The rows after the observation's (the critic's action input) are kept.
    """
    import jax.numpy as jnp

    n = predict.shape[1]
    m = jnp.asarray(predict.T, jnp.float32)
    out = {"params": dict(tree["params"])}
    for name, layers in tree["params"].items():
        kernel = layers["l0"]["kernel"]
        rows = jnp.concatenate([m @ kernel[:3], kernel[n:]], axis=0)
        out["params"][name] = {**layers, "l0": {**layers["l0"], "kernel": rows}}
    return out


def predicted_state(obs: np.ndarray, delay: float, params: ACCParams) -> np.ndarray:
    """The COM state [e, e_v, a] (3, n) when a command sent now starts to act [m, m/s, m/s^2].

    ``obs`` (3 + K, n) is [e, e_v, a] and the last K commands sent, oldest first; the delayed
    COM of :func:`delayed_step` (the command m steps old over a step, the one m + 1 old over
    its first r s) runs ``delay`` = m dt + r s ahead on those commands, lead at constant speed:
    a Smith predictor (docs/rl.md, "The HWFET target (ninth stop)").
    """
    x = np.array(obs[:3], dtype=float)
    sent = np.asarray(obs[3:], dtype=float)[::-1]  # newest first
    m, r = delay_split(delay, params.dt)
    for j in range(m):
        if r > 0:
            x = com_step(x, sent[m - j], params, 0.0, h=r)
        x = com_step(x, sent[m - 1 - j], params, 0.0, h=params.dt - r)
    return com_step(x, sent[0], params, 0.0, h=r) if r > 0 else x


def predictor(delay: float, scale: tuple[float, ...], params: ACCParams) -> np.ndarray:
    """:func:`predicted_state` as a map (3, 3 + K) of scaled observations to the scaled state.

    The COM is linear, so the prediction is ``P obs``; on the networks' inputs (observations
    divided by ``scale``, ``TrainConfig.full_obs_scale``) it is ``diag(1 / scale[:3]) P
    diag(scale)``.
    """
    s = np.asarray(scale, dtype=float)
    p = predicted_state(np.eye(s.size), delay, params)
    return p * s[None, :] / s[:3, None]


def prediction(config: Any, params: ACCParams) -> np.ndarray | None:
    """The run's :func:`predictor` (``config.predict_delay`` > 0), else None (no composition)."""
    if config.predict_delay <= 0:
        return None
    return predictor(config.predict_delay, config.full_obs_scale, params)


def _widen_inputs(tree: Any, template: Any, agent: str, field: str = "init_agent") -> Any:
    """``tree`` with zero first-layer rows for the inputs it lacks against ``template``.

    The rows go after the state's three (the commands come after [e, e_v, a], before the
    critic's action input).
    """
    import jax.numpy as jnp

    out = {"params": dict(tree["params"])}
    for name, layers in tree["params"].items():
        kernel = layers["l0"]["kernel"]
        want = template["params"][name]["l0"]["kernel"].shape[0]
        if kernel.shape[0] == want:
            continue
        extra = want - kernel.shape[0]
        if extra < 0 or kernel.shape[0] != (3 if name == "mu" else 4):  # the actor's, a critic's
            raise UserInputError(
                f"TrainConfig.{field}: {agent} has {kernel.shape[0]} inputs in {name}, "
                f"this run {want}; only an agent without commands can be widened"
            )
        zeros = jnp.zeros((extra, kernel.shape[1]), kernel.dtype)
        wide = jnp.concatenate([kernel[:3], zeros, kernel[3:]], axis=0)
        out["params"][name] = {**layers, "l0": {**layers["l0"], "kernel": wide}}
    return out


def delayed_costs(
    policy: Any,
    states: np.ndarray,
    params: ACCParams,
    delay: float = 0.0,
    n_commands: int = 0,
    a_lead: np.ndarray | None = None,
) -> np.ndarray:
    """Episode costs (n,) of a batch policy behind a lead with ``delay`` [s].

    As :func:`sumo_acc.rl.evaluation.com_episode_costs` (float32 observations, actions clipped
    to [-1, 1], cost of docs/formulation.md section 2 summed over ``n_steps``), on the delayed
    COM of :func:`delayed_step`; with ``delay = 0`` the same episodes. The policy sees the
    last ``n_commands`` commands after the state, oldest first, as in the training env.
    The lead keeps its speed, or, with ``a_lead`` (steps, n) [m/s^2], accelerates by step k's
    row over step k (the episodes then last its ``steps``; no standstill rule).
    """
    from sumo_acc.rl.evaluation import policy_commands

    p = params
    x = np.atleast_2d(np.asarray(states, dtype=float)).T.copy()  # (3, n)
    m, r = delay_split(delay, p.dt)
    hist = np.repeat(x[2][None], max(m + 2, n_commands), axis=0)
    costs = np.zeros(x.shape[1])
    lead = np.zeros((p.n_steps, x.shape[1])) if a_lead is None else np.asarray(a_lead, float)
    for a_k in lead:
        obs = np.vstack([x, hist[:n_commands][::-1]]) if n_commands else x
        u = policy_commands(policy, obs, p)
        c_e, c_u, c_j = cost_terms(x[0], u, x[2], p)
        costs += c_e + c_u + c_j
        x, hist = delayed_step(x, u, hist, m, r, p, a_k, p.dt, np)
    return costs


def lead_paths(config: Any, dt: float, level: float, spec: LeadValidation) -> np.ndarray:
    """Lead accelerations (steps, episodes) [m/s^2] of one level of the moving-lead validation.

    OU paths (:mod:`sumo_acc.disturbance`) of std ``level * rand_lead_std`` and correlation
    time ``rand_lead_tau``, each from 0 (the episode's start is an equilibrium), fixed seed.
    """
    from sumo_acc.disturbance import OUConfig, ou_paths

    ou = OUConfig(level * float(config.rand_lead_std), float(config.rand_lead_tau))
    rng = np.random.default_rng(spec.seed)
    return ou_paths(ou, spec.steps, dt, rng, np.zeros(spec.episodes)).T


def lead_validation_cost(
    policy: Any, config: Any, params: ACCParams, spec: LeadValidation = LEAD_VALIDATION
) -> float:
    """The moving-lead validation (:class:`LeadValidation`) [-].

    Each level's mean episode cost divided by its level, averaged: from the equilibrium a
    linear policy's episode scales with the lead's path, and the cost's terms are absolute
    values (docs/formulation.md section 2), so every level weighs alike.
    """
    delay = min(spec.delay, float(config.rand_delay[1]))
    states = np.zeros((spec.episodes, 3))
    k = config.obs_commands
    out = []
    for level in spec.levels:
        lead = lead_paths(config, params.dt, level, spec)
        out.append(float(np.mean(delayed_costs(policy, states, params, delay, k, lead))) / level)
    return float(np.mean(out))


def validation_sets(config: Any) -> list[tuple[np.ndarray, float]]:
    """(states, delay [s]) pairs of the robust validation of a randomised run.

    The fixed validation states of the training ranges and as many from the run's ``init_e``
    range, each at every delay of :data:`VALIDATION_DELAYS` up to the top of ``rand_delay``.
    """
    from sumo_acc.rl.evaluation import validation_states

    wide = StateRange(tuple(config.init_e), TRAINING_RANGE.e_v, TRAINING_RANGE.a)
    states = np.vstack([validation_states(config.n_val), validation_states(config.n_val, box=wide)])
    delays = [d for d in VALIDATION_DELAYS if d <= config.rand_delay[1] + 1e-9]
    return [(states, d) for d in delays]


def robust_validation_cost(policy: Any, config: Any, params: ACCParams) -> float:
    """The randomised run's model selection (docs/rl.md, "The robust agent").

    The mean episode cost over :func:`validation_sets`, blended with weight
    ``val_nominal_weight`` (w) with the mean over the fixed validation states of the training
    ranges at no delay and with weight ``val_lead_weight`` (v) with
    :func:`lead_validation_cost`: ``(1 - w - v) robust + w nominal + v lead``.
    """
    from sumo_acc.rl.evaluation import validation_states

    k = config.obs_commands
    costs = [delayed_costs(policy, s, params, d, k) for s, d in validation_sets(config)]
    robust = float(np.mean(np.concatenate(costs)))
    w, v = config.val_nominal_weight, config.val_lead_weight
    if w == 0 and v == 0:
        return robust
    nominal = 0.0
    if w > 0:
        states = validation_states(config.n_val)
        nominal = float(np.mean(delayed_costs(policy, states, params, 0.0, k)))
    lead = lead_validation_cost(policy, config, params) if v > 0 else 0.0
    return (1.0 - w - v) * robust + w * nominal + v * lead
