"""Batch norm in the JAX backend, as the SB3 backend's (docs/rl.md, "Batch norm in JAX").

The SB3 backend's batch-norm policy (:class:`sumo_acc.rl.policies.BNTD3Policy`, ``BatchNorm1d``
after each hidden ``Linear`` of actor and critic, Linear -> BN -> ReLU) and its DDPG update
(SB3's ``TD3.train`` with :class:`sumo_acc.rl.policies.ObjectiveCritic`), layer for layer:

* :class:`TorchBatchNorm` is torch's ``BatchNorm1d``: in train mode it normalises by the
  batch's mean and biased variance and moves the running statistics by ``momentum`` 0.1 towards
  the batch's mean and *unbiased* variance; in eval mode it uses the running statistics. Its
  variables are the ``batch_stats`` collection (``mean``, ``var``) beside ``params``
  (``scale``, ``bias``); a train state's ``params`` is then the whole variable dict.
* :func:`bn_update` is one DDPG update in SB3's order: the TD loss with the online critic in
  train mode (batch statistics; its running statistics updated) against targets computed in
  eval mode; the actor objective ``-mean Q1(s, mu(s))`` with the actor in train mode (its
  running statistics updated, as SB3's train mode does) and the critic's BN in eval mode (the
  fix of docs/rl.md, "The fix"); then the targets' weights soft-updated with ``tau`` and their
  running statistics copied (SB3's ``polyak_update(..., 1.0)``), or soft-updated with ``tau``
  too (``soft_stats``, the candidate of "The other candidates, measured").
* Rollouts and validation call the nets without ``train``: eval mode, as SB3's ``predict``.
* :class:`BNOptions` (``TrainConfig.bn_momentum``, ``bn_renorm``, ``bn_renorm_warmup``) gives
  every BN layer its running statistics' rate and, off by default, batch renormalisation
  (Ioffe 2017, as CrossQ uses it; docs/rl.md, "Batch renormalisation and wider critics (ninth
  stop)"): in train mode ``(x - mu_B) / sigma_B * r + d``, ``r = sigma_B / sigma`` clipped to
  ``[1 / r_max, r_max]`` and ``d = (mu_B - mu) / sigma`` clipped to ``[-d_max, d_max]``, both
  without gradient, from the running ``mu``, ``sigma`` before the batch moves them; plain batch
  norm (``r = 1``, ``d = 0``) for the layer's first ``warmup`` train-mode calls.
* ``TrainConfig.bn_td`` chooses the batch the critic's BN normalises in the TD loss
  (:func:`critic_update`; ``crossq``: the joint batch [(s, a); (s', mu'(s'))], Bhatt et al.'s
  CrossQ), ``bn_layout`` ``actor`` / ``critic`` BN in one network only (docs/rl.md, "Why the
  critic runs away (eighth stop)").

:func:`copy_bn_to_torch` and :func:`copy_bn_from_torch` carry the BN layers to and from the SB3
model (for :func:`sumo_acc.rl.jax_policy.to_sb3` and ``from_sb3``), so the agent file (and the
numpy actor folded from it) is the SB3 backend's.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import flax.linen as fnn
import jax
import jax.numpy as jnp
import optax
from sbx.common.type_aliases import RLTrainState

from sumo_acc.params import ACCParams
from sumo_acc.rl.jax_env import reward
from sumo_acc.rl.jax_policy import TorchDense

if TYPE_CHECKING:  # jax_backend imports this module
    from sumo_acc.rl.jax_backend import Batch

TORCH_BN_MOMENTUM = 0.1  # torch.nn.BatchNorm1d's default, the SB3 backend's [-]
TORCH_BN_EPS = 1e-5  # torch.nn.BatchNorm1d's default [-]


class BNOptions(NamedTuple):
    """Every BN layer's settings (see the module docstring); the defaults are torch's BN."""

    momentum: float = TORCH_BN_MOMENTUM  # rate of the running statistics per train call [-]
    renorm: bool = False  # batch renormalisation in train mode
    r_max: float = 1.0  # batch renorm: r clipped to [1 / r_max, r_max] [-]
    d_max: float = 0.0  # batch renorm: d clipped to [-d_max, d_max] [-]
    warmup: int = 0  # batch renorm: train-mode calls of plain batch norm first [-]


class TorchBatchNorm(fnn.Module):
    """torch's ``BatchNorm1d`` over the batch axis 0, or batch renorm (the module docstring)."""

    options: BNOptions = BNOptions()

    @fnn.compact
    def __call__(self, x: jax.Array, train: bool = False) -> jax.Array:  # noqa: D102
        n = x.shape[-1]
        scale = self.param("scale", fnn.initializers.ones, (n,), jnp.float32)
        bias = self.param("bias", fnn.initializers.zeros, (n,), jnp.float32)
        mean = self.variable("batch_stats", "mean", jnp.zeros, (n,), jnp.float32)
        var = self.variable("batch_stats", "var", jnp.ones, (n,), jnp.float32)
        if self.options.renorm:  # its train-mode calls so far (the warm-up's clock)
            steps = self.variable("batch_stats", "steps", jnp.zeros, (), jnp.float32)
        if not train:
            return (x - mean.value) / jnp.sqrt(var.value + TORCH_BN_EPS) * scale + bias
        mu = jnp.mean(x, axis=0)
        biased = jnp.mean(jnp.square(x - mu), axis=0)
        x_hat = (x - mu) / jnp.sqrt(biased + TORCH_BN_EPS)
        if self.options.renorm and not self.is_initializing():
            x_hat = self._renormalised(x_hat, mu, biased, mean.value, var.value, steps)
        if not self.is_initializing():
            m, rate = x.shape[0], self.options.momentum
            unbiased = jax.lax.stop_gradient(biased * (m / (m - 1)))
            mean.value = (1 - rate) * mean.value + rate * (jax.lax.stop_gradient(mu))
            var.value = (1 - rate) * var.value + rate * unbiased
        return x_hat * scale + bias

    def _renormalised(
        self,
        x_hat: jax.Array,
        mu: jax.Array,
        biased: jax.Array,
        run_mean: jax.Array,
        run_var: jax.Array,
        steps: Any,
    ) -> jax.Array:
        """``x_hat r + d`` from the running statistics before this batch; counts the call."""
        o = self.options
        sigma_b = jnp.sqrt(biased + TORCH_BN_EPS)
        sigma = jnp.sqrt(run_var + TORCH_BN_EPS)
        r = jnp.clip(sigma_b / sigma, 1.0 / o.r_max, o.r_max)
        d = jnp.clip((mu - run_mean) / sigma, -o.d_max, o.d_max)
        warm = steps.value >= o.warmup
        r = jax.lax.stop_gradient(jnp.where(warm, r, 1.0))
        d = jax.lax.stop_gradient(jnp.where(warm, d, 0.0))
        steps.value = steps.value + 1.0
        return x_hat * r + d


class BNMLP(fnn.Module):
    """Dense -> BN -> ReLU per hidden width, then a linear output (``l0``.., ``bn0``..)."""

    widths: Sequence[int]  # hidden widths, then the output width
    bn: BNOptions = BNOptions()

    @fnn.compact
    def __call__(self, x: jax.Array, train: bool = False) -> jax.Array:  # noqa: D102
        for i, width in enumerate(self.widths):
            x = TorchDense(width, name=f"l{i}")(x)
            if i < len(self.widths) - 1:
                x = fnn.relu(TorchBatchNorm(self.bn, name=f"bn{i}")(x, train))
        return x


class LateActionBNMLP(fnn.Module):
    """Lillicrap et al.'s critic net: ``relu(BN(l0(s)))``, the action joined, then a ReLU MLP.

    The layers are named as :class:`BNMLP`'s (``l0``, ``bn0``, ``l1``, ...), only ``bn0`` exists;
    torch's twin is :class:`sumo_acc.rl.policies.LateActionQ`.
    """

    widths: Sequence[int]  # hidden widths, then the output width
    bn: BNOptions = BNOptions()

    @fnn.compact
    def __call__(  # noqa: D102
        self, x: jax.Array, action: jax.Array, train: bool = False
    ) -> jax.Array:
        h = TorchDense(self.widths[0], name="l0")(x)
        x = fnn.relu(TorchBatchNorm(self.bn, name="bn0")(h, train))
        x = jnp.concatenate([x, action], axis=-1)
        for i, width in enumerate(self.widths[1:], start=1):
            x = TorchDense(width, name=f"l{i}")(x)
            if i < len(self.widths) - 1:
                x = fnn.relu(x)
        return x


class BNActor(fnn.Module):
    """The batch-norm actor on raw observations [e, e_v, a]; output in (-1, 1).

    ``batch_stats`` False freezes its BN layers at their initial running statistics (mean 0,
    variance 1) in train mode too: a per-unit affine layer, the BN-free ablation of layout
    ``critic`` (docs/rl.md, "Why the critic runs away (eighth stop)").
    """

    hidden: Sequence[int]
    inv_scale: Sequence[float]
    batch_stats: bool = True
    bn: BNOptions = BNOptions()

    @fnn.compact
    def __call__(self, obs: jax.Array, train: bool = False) -> jax.Array:  # noqa: D102
        x = obs * jnp.asarray(self.inv_scale, jnp.float32)
        mu = BNMLP((*self.hidden, 1), self.bn, name="mu")
        return jnp.tanh(mu(x, train and self.batch_stats))


class BNCritic(fnn.Module):
    """``n_critics`` batch-norm Q heads on [obs / scale, action], shape (n_critics, batch, 1).

    ``layout`` is the ``bn_layout`` of :class:`sumo_acc.rl.config.TrainConfig` (docs/rl.md,
    "The batch-norm layout"); layout ``actor`` has ``all``'s layers with ``batch_stats`` False
    (frozen statistics, as :class:`BNActor`'s).
    """

    hidden: Sequence[int]
    inv_scale: Sequence[float]
    n_critics: int = 1
    reward_params: ACCParams | None = None  # set: the reward critic
    layout: str = "all"  # "ddpg": :class:`LateActionBNMLP` heads
    batch_stats: bool = True
    bn: BNOptions = BNOptions()

    @fnn.compact
    def __call__(  # noqa: D102
        self, obs: jax.Array, action: jax.Array, train: bool = False
    ) -> jax.Array:
        x = obs * jnp.asarray(self.inv_scale, jnp.float32)
        train = train and self.batch_stats
        widths = (*self.hidden, 1)
        if self.layout == "ddpg":
            heads = [
                LateActionBNMLP(widths, self.bn, name=f"qf{i}")(x, action, train)
                for i in range(self.n_critics)
            ]
        else:
            xa = jnp.concatenate([x, action], axis=-1)
            heads = [
                BNMLP(widths, self.bn, name=f"qf{i}")(xa, train) for i in range(self.n_critics)
            ]
        q = jnp.stack(heads)
        if self.reward_params is not None:
            q = q + reward(obs, action, self.reward_params)[None, :, None]
        return q


def _with_stats(variables: Any, params: Any) -> dict[str, Any]:
    return {"params": params, "batch_stats": variables["batch_stats"]}


def _step(state: RLTrainState, grads: Any, stats: Any) -> RLTrainState:
    """Adam on ``params`` (zero gradient on the statistics), then the new running statistics."""
    full = {"params": grads, "batch_stats": jax.tree.map(jnp.zeros_like, stats)}
    state = state.apply_gradients(grads=full)
    return state.replace(params={"params": state.params["params"], "batch_stats": stats})


# TrainConfig.bn_td (docs/rl.md, "Why the critic runs away (eighth stop)")
TD_MODES = ("replay", "joint", "crossq", "online", "separate")


def td_targets(
    actor: RLTrainState, critic: RLTrainState, batch: Batch, gamma: float, online: bool = False
) -> jax.Array:
    """``r + gamma min_i Q'_i(s', mu'(s'))`` with both targets in eval mode, shape (batch, 1).

    SB3's target-policy noise for DDPG is clipped to 0, so none is added. ``online``: Q from
    the online critic (eval mode) instead of the target critic.
    """
    nxt_act = jnp.clip(actor.apply_fn(actor.target_params, batch.nxt), -1.0, 1.0)
    q_params = critic.params if online else critic.target_params
    q_next = jnp.min(critic.apply_fn(q_params, batch.nxt, nxt_act), axis=0)
    return jax.lax.stop_gradient(batch.rew[:, None] + gamma * q_next)


def joint_inputs(actor: RLTrainState, batch: Batch) -> tuple[jax.Array, jax.Array]:
    """``[s; s']`` and ``[a; mu'(s')]`` (target actor, eval mode): the joint batch of 2n rows."""
    nxt_act = jnp.clip(actor.apply_fn(actor.target_params, batch.nxt), -1.0, 1.0)
    return jnp.concatenate([batch.obs, batch.nxt]), jnp.concatenate([batch.act, nxt_act])


def _train_mode_q(critic: RLTrainState, params: Any, obs: jax.Array, act: jax.Array) -> jax.Array:
    """``min_i Q_i`` of ``params`` in train mode (its batch statistics unkept), (rows, 1)."""
    q, _ = critic.apply_fn(params, obs, act, train=True, mutable="batch_stats")
    return jnp.min(q, axis=0)


def critic_update(
    actor: RLTrainState, critic: RLTrainState, batch: Batch, gamma: float, td: str = "replay"
) -> tuple[RLTrainState, jax.Array]:
    """The TD step with the critic in train mode; returns it and SBX's loss (0.5 MSE summed).

    ``td`` (one of :data:`TD_MODES`) is where the batch statistics come from: ``replay`` the
    replay's (s, a) only, targets in eval mode (SB3's); ``joint`` the joint batch of
    :func:`joint_inputs` through the online critic, and through the target critic for the
    targets, both in train mode; ``crossq`` the joint batch through the online critic alone,
    whose second half (gradient stopped) is Q(s', a') (CrossQ's, with the target actor kept);
    ``online`` as ``replay`` but Q(s', a') from the online critic in eval mode (the ablation
    of ``crossq``'s dropped target critic without its joint statistics); ``separate`` as
    ``replay`` but Q(s', a') from the online critic in train mode on the (s', a') batch alone,
    by its own batch statistics (``crossq``'s train-mode targets without shared statistics).
    """
    n = batch.rew.shape[0]
    if td in ("replay", "online"):
        obs, act = batch.obs, batch.act
        y = td_targets(actor, critic, batch, gamma, online=td == "online")
    elif td == "separate":
        obs, act = batch.obs, batch.act
        nxt_obs, nxt_act = joint_inputs(actor, batch)
        q_next = _train_mode_q(critic, critic.params, nxt_obs[n:], nxt_act[n:])
        y = jax.lax.stop_gradient(batch.rew[:, None] + gamma * q_next)
    else:
        obs, act = joint_inputs(actor, batch)
        y = None  # crossq: from the loss's own forward pass
        if td == "joint":
            q_next = _train_mode_q(critic, critic.target_params, obs, act)[n:]
            y = jax.lax.stop_gradient(batch.rew[:, None] + gamma * q_next)

    def loss(p: Any) -> tuple[jax.Array, Any]:
        q, new = critic.apply_fn(
            _with_stats(critic.params, p), obs, act, train=True, mutable="batch_stats"
        )
        target = y
        if target is None:  # crossq
            q_next = jnp.min(q[:, n:], axis=0)
            target = jax.lax.stop_gradient(batch.rew[:, None] + gamma * q_next)
        sq = jnp.square(target - q[:, :n])
        return 0.5 * jnp.sum(jnp.mean(sq, axis=1)), new["batch_stats"]

    (value, stats), grads = jax.value_and_grad(loss, has_aux=True)(critic.params["params"])
    return _step(critic, grads, stats), value


def actor_update(
    actor: RLTrainState, critic: RLTrainState, batch: Batch
) -> tuple[RLTrainState, jax.Array]:
    """``-mean Q1(s, mu(s))``: the actor in train mode, the critic's BN in eval mode."""

    def loss(p: Any) -> tuple[jax.Array, Any]:
        variables = _with_stats(actor.params, p)
        act, new = actor.apply_fn(variables, batch.obs, train=True, mutable="batch_stats")
        return -jnp.mean(critic.apply_fn(critic.params, batch.obs, act)[0]), new["batch_stats"]

    (value, stats), grads = jax.value_and_grad(loss, has_aux=True)(actor.params["params"])
    return _step(actor, grads, stats), value


def soft_update(state: RLTrainState, tau: float, soft_stats: bool) -> RLTrainState:
    """Target weights moved by ``tau``; running statistics copied (or moved by ``tau`` too)."""
    online, target = state.params, state.target_params
    stats_rate = tau if soft_stats else 1.0
    return state.replace(
        target_params={
            "params": optax.incremental_update(online["params"], target["params"], tau),
            "batch_stats": optax.incremental_update(
                online["batch_stats"], target["batch_stats"], stats_rate
            ),
        }
    )


def bn_update(
    actor: RLTrainState,
    critic: RLTrainState,
    batch: Batch,
    gamma: float,
    tau: float,
    soft_stats: bool = False,
    td: str = "replay",
) -> tuple[RLTrainState, RLTrainState, jax.Array]:
    """One DDPG update of batch-norm nets in SB3's order; (critic loss, actor loss) as SBX's."""
    critic, critic_loss = critic_update(actor, critic, batch, gamma, td)
    actor, actor_loss = actor_update(actor, critic, batch)
    critic, actor = soft_update(critic, tau, soft_stats), soft_update(actor, tau, soft_stats)
    return actor, critic, jnp.stack([critic_loss, actor_loss])


def torch_bn_layers(module: Any) -> list[Any]:
    """The ``BatchNorm1d`` layers of a torch module, in order (``bn0``, ``bn1``, ...)."""
    from torch import nn

    return [m for m in module.modules() if isinstance(m, nn.BatchNorm1d)]


def bn_names(tree: Any, name: str) -> list[str]:
    """The BN layer names of network ``name`` in a variable tree, in order ([] without BN)."""
    layers = tree["params"][name]
    return [f"bn{i}" for i in range(len(layers)) if f"bn{i}" in layers]


def copy_bn_to_torch(tree: Any, name: str, layers: Sequence[Any]) -> None:
    """Write network ``name``'s BN scale, bias and running statistics into torch ``layers``."""
    import numpy as np
    import torch as th

    names = bn_names(tree, name)
    if len(names) != len(layers):
        raise ValueError(f"{name}: {len(names)} JAX BN layers, {len(layers)} torch BN layers")
    for bn, layer in zip(names, layers, strict=True):
        p, s = tree["params"][name][bn], tree["batch_stats"][name][bn]
        for torch_value, value in (
            (layer.weight, p["scale"]),
            (layer.bias, p["bias"]),
            (layer.running_mean, s["mean"]),
            (layer.running_var, s["var"]),
        ):
            torch_value.copy_(th.as_tensor(np.asarray(value).copy()))


def copy_bn_from_torch(tree: Any, name: str, layers: Sequence[Any]) -> None:
    """Inverse of :func:`copy_bn_to_torch`, into ``tree`` (a mutable copy) in place.

    A batch-renorm layer's call count (``steps``, which torch has not) keeps ``tree``'s value.
    """
    for i, layer in enumerate(layers):
        tree["params"][name][f"bn{i}"] = {
            "scale": jnp.asarray(layer.weight.detach().numpy()),
            "bias": jnp.asarray(layer.bias.detach().numpy()),
        }
        tree["batch_stats"][name][f"bn{i}"] = {
            **tree["batch_stats"][name][f"bn{i}"],
            "mean": jnp.asarray(layer.running_mean.detach().numpy()),
            "var": jnp.asarray(layer.running_var.detach().numpy()),
        }
