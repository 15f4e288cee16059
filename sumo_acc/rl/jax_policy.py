"""The JAX backend's networks: SBX's TD3 policy with the SB3 backend's actor and critic.

:class:`ACCJaxPolicy` subclasses ``sbx.td3.policies.TD3Policy`` and overrides only ``build``, so
the train states are SBX's ``RLTrainState`` and SBX's own update functions (``DDPG.update_critic``,
``update_actor``, ``soft_update``) train them. The modules mirror :mod:`sumo_acc.rl.policies`
layer for layer (docs/rl.md, "JAX backend"):

* observations divided by ``obs_scale`` inside both networks (:class:`ScaledObs`);
* ReLU MLPs with torch's ``nn.Linear`` initialisation, U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for
  weights and biases, so a JAX run starts from the same distribution as an SB3 one;
* the pinned actor ``tanh(D(h(x) - h(0)) + atanh(a_eq))`` (:class:`PinnedMLP`);
* the reward critic Q = -min(c(s, u(a)), 1) + N(s, a) (:class:`RewardCritic`), the known stage
  reward being :func:`sumo_acc.rl.jax_env.reward`, the env's own.

:func:`to_sb3` writes trained weights into an SB3 model of the same architecture (built by
:func:`sumo_acc.rl.train.build_model`), which is then saved as SB3 saves it: the agent file the
DRL controller loads is the same kind of file whichever backend trained it. :func:`from_sb3` is
the inverse (the backend-equivalence tests start both from the same weights).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import flax.linen as fnn
import jax
import jax.numpy as jnp
import numpy as np
import optax
from sbx.common.type_aliases import RLTrainState
from sbx.td3.policies import TD3Policy

from sumo_acc.params import ACCParams
from sumo_acc.rl.jax_env import reward

PIN_LEAK = 0.05  # PinnedMLP's default slope inside the dead zone [-]


class TorchDense(fnn.Module):
    """``x @ kernel + bias`` initialised like torch's ``nn.Linear`` (kernel is (in, out))."""

    features: int

    @fnn.compact
    def __call__(self, x: jax.Array) -> jax.Array:  # noqa: D102
        bound = 1.0 / math.sqrt(x.shape[-1])

        def init(key: jax.Array, shape: tuple[int, ...]) -> jax.Array:
            return jax.random.uniform(key, shape, jnp.float32, -bound, bound)

        kernel = self.param("kernel", init, (x.shape[-1], self.features))
        bias = self.param("bias", init, (self.features,))
        return x @ kernel + bias


class MLP(fnn.Module):
    """Dense -> ReLU per hidden width, then a linear output layer (layers ``l0``, ``l1``, ...)."""

    widths: Sequence[int]  # hidden widths, then the output width

    @fnn.compact
    def __call__(self, x: jax.Array) -> jax.Array:  # noqa: D102
        for i, width in enumerate(self.widths):
            x = TorchDense(width, name=f"l{i}")(x)
            if i < len(self.widths) - 1:
                x = fnn.relu(x)
        return x


class ACCActor(fnn.Module):
    """Deterministic actor on raw observations [e, e_v, a]; output in (-1, 1)."""

    hidden: Sequence[int]
    inv_scale: Sequence[float]
    pin_offset: float | None = None  # atanh(a_eq) of a pinned actor
    dead_zone: float = 0.0

    @fnn.compact
    def __call__(self, obs: jax.Array) -> jax.Array:  # noqa: D102
        x = obs * jnp.asarray(self.inv_scale, jnp.float32)
        mlp = MLP((*self.hidden, 1), name="mu")
        if self.pin_offset is None:
            return jnp.tanh(mlp(x))
        h = mlp(jnp.concatenate([x, jnp.zeros_like(x[:1])], axis=0))
        z = h[:-1] - h[-1:]
        if self.dead_zone > 0:
            z = z - (1.0 - PIN_LEAK) * jnp.clip(z, -self.dead_zone, self.dead_zone)
        return jnp.tanh(z + jnp.float32(self.pin_offset))


class ACCCritic(fnn.Module):
    """``n_critics`` Q heads on [obs / scale, action], shape (n_critics, batch, 1)."""

    hidden: Sequence[int]
    inv_scale: Sequence[float]
    n_critics: int = 1
    reward_params: ACCParams | None = None  # set: the reward critic

    @fnn.compact
    def __call__(self, obs: jax.Array, action: jax.Array) -> jax.Array:  # noqa: D102
        x = jnp.concatenate([obs * jnp.asarray(self.inv_scale, jnp.float32), action], axis=-1)
        q = jnp.stack([MLP((*self.hidden, 1), name=f"qf{i}")(x) for i in range(self.n_critics)])
        if self.reward_params is not None:
            q = q + reward(obs, action, self.reward_params)[None, :, None]
        return q


TORCH_ADAM_EPS = 1e-8  # torch.optim.Adam's default, the SB3 backend's
SBX_CRITIC_LOSS_FACTOR = 0.5  # SBX's critic loss is 0.5 * MSE, SB3's the MSE


def adam(learning_rate: float, loss_factor: float = 1.0) -> optax.GradientTransformation:
    """Adam whose rate is a state entry, so the backend sets SB3's schedule before each update.

    For a loss ``loss_factor`` times SB3's, ``eps`` is scaled alike: Adam's step
    g / (sqrt(v) + eps) is then exactly SB3's (g and sqrt(v) scale with the loss).
    """
    return optax.inject_hyperparams(optax.adam)(
        learning_rate=learning_rate, eps=TORCH_ADAM_EPS * loss_factor
    )


def set_learning_rate(state: RLTrainState, lr: jax.Array) -> RLTrainState:
    """The train state with its Adam rate replaced (for the next ``apply_gradients``)."""
    opt = state.opt_state
    hyper = {**opt.hyperparams, "learning_rate": lr}
    return state.replace(opt_state=opt._replace(hyperparams=hyper))


class ACCJaxPolicy(TD3Policy):
    """SBX's TD3 policy with the car-following actor and critic (see the module docstring).

    Args:
        *args: As for ``sbx.td3.policies.TD3Policy``.
        obs_scale: Observation scales [m, m/s, m/s^2].
        pin_action: If set, the actor's action at observation 0 (a pinned actor).
        dead_zone: Soft-threshold half-width of a pinned actor (pre-tanh units).
        reward_params: If set, the critic is the reward critic for this cost.
        batch_norm: Batch norm after each hidden layer (:mod:`sumo_acc.rl.jax_bn`).
        bn_layout: Where the batch norm goes: ``"all"``, ``"ddpg"`` (:class:`BNCritic`), or only
            in the ``"actor"`` / the ``"critic"`` (the other's BN layers frozen, :class:`BNActor`).
        bn_options: Every BN layer's momentum and batch renormalisation
            (:class:`sumo_acc.rl.jax_bn.BNOptions`; None: torch's batch norm).
        **kwargs: As for ``TD3Policy``.
    """

    def __init__(
        self,
        *args: Any,
        obs_scale: Sequence[float],
        pin_action: float | None = None,
        dead_zone: float = 0.0,
        reward_params: ACCParams | None = None,
        batch_norm: bool = False,
        bn_layout: str = "all",
        bn_options: Any = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(*args, **kwargs)
        self.batch_norm = bool(batch_norm)
        self.bn_layout = str(bn_layout)
        self.bn_options = bn_options
        self.inv_scale = tuple(float(1.0 / np.float32(s)) for s in obs_scale)
        self.pin_offset = None if pin_action is None else float(np.arctanh(pin_action))
        self.dead_zone = float(dead_zone)
        self.reward_params = reward_params

    def build(self, key: jax.Array, lr_schedule: Any, qf_learning_rate: float) -> jax.Array:
        """Create the actor and critic train states (targets start equal to the nets)."""
        key, actor_key, qf_key = jax.random.split(key, 3)
        shape = self.observation_space.shape or (3,)  # a Box's: (3 + commands,)
        obs = jnp.zeros((1, *shape), jnp.float32)
        action = jnp.zeros((1, 1), jnp.float32)
        self._make_modules()
        # jitted: eager initialisation would compile every primitive op on its own
        actor_params = jax.jit(self.actor.init)(actor_key, obs)
        self.actor_state = RLTrainState.create(
            apply_fn=self.actor.apply,
            params=actor_params,
            target_params=actor_params,
            tx=adam(lr_schedule(1)),
        )
        qf_params = jax.jit(self.qf.init)(qf_key, obs, action)
        self.qf_state = RLTrainState.create(
            apply_fn=self.qf.apply,
            params=qf_params,
            target_params=qf_params,
            tx=adam(qf_learning_rate, SBX_CRITIC_LOSS_FACTOR),
        )
        return key

    def _make_modules(self) -> None:
        """The actor and critic modules (batch-norm ones from :mod:`sumo_acc.rl.jax_bn`)."""
        # SBX types these as its own Actor/VectorCritic; ours take the same inputs and outputs
        if self.batch_norm:
            from sumo_acc.rl.jax_bn import BNActor, BNCritic, BNOptions

            layout = self.bn_layout  # "actor" / "critic": BN in that net only, frozen elsewhere
            bn = self.bn_options or BNOptions()
            self.actor = BNActor(  # type: ignore[assignment]
                self.net_arch_pi, self.inv_scale, batch_stats=layout != "critic", bn=bn
            )
            self.qf = BNCritic(  # type: ignore[assignment]
                self.net_arch_qf,
                self.inv_scale,
                self.n_critics,
                self.reward_params,
                layout,
                batch_stats=layout != "actor",
                bn=bn,
            )
            return
        self.actor = ACCActor(self.net_arch_pi, self.inv_scale, self.pin_offset, self.dead_zone)  # type: ignore[assignment]
        self.qf = ACCCritic(self.net_arch_qf, self.inv_scale, self.n_critics, self.reward_params)  # type: ignore[assignment]


def _dense(tree: Any, name: str) -> list[tuple[Any, Any]]:
    layers = tree["params"][name]
    n = sum(1 for k in layers if k.startswith("l"))  # batch-norm layers are "bn0", ...
    return [(layers[f"l{i}"]["kernel"], layers[f"l{i}"]["bias"]) for i in range(n)]


def _torch_linears(module: Any) -> list[Any]:
    from torch import nn

    return [m for m in module.modules() if isinstance(m, nn.Linear)]


def _sb3_nets(policy: Any) -> dict[str, Any]:
    """Each SB3 network's torch module, keyed like the JAX trees ("actor/mu", "qf/qf0", ...)."""
    out = {"actor/mu": policy.actor.mu, "actor_target/mu": policy.actor_target.mu}
    for i, (q, qt) in enumerate(
        zip(policy.critic.q_networks, policy.critic_target.q_networks, strict=True)
    ):
        out[f"qf/qf{i}"] = q
        out[f"qf_target/qf{i}"] = qt
    return out


def to_sb3(
    policy: Any, actor: Any, critic: Any, actor_target: Any = None, critic_target: Any = None
) -> None:
    """Copy JAX parameter trees into an SB3 ``BNTD3Policy`` of the same architecture (in place).

    Targets default to the nets themselves; batch-norm layers carry their running statistics.
    """
    import torch as th

    from sumo_acc.rl.jax_bn import copy_bn_to_torch, torch_bn_layers

    trees = {
        "actor": actor,
        "actor_target": actor if actor_target is None else actor_target,
        "qf": critic,
        "qf_target": critic if critic_target is None else critic_target,
    }
    with th.no_grad():
        for key, module in _sb3_nets(policy).items():
            tree, name = key.split("/")
            linears = _torch_linears(module)
            layers = _dense(trees[tree], name)
            if len(layers) != len(linears):
                raise ValueError(f"{key}: {len(layers)} JAX layers, {len(linears)} torch layers")
            for (kernel, bias), lin in zip(layers, linears, strict=True):
                lin.weight.copy_(th.as_tensor(np.asarray(kernel).T.copy()))
                lin.bias.copy_(th.as_tensor(np.asarray(bias).copy()))
            if "batch_stats" in trees[tree] or torch_bn_layers(module):
                copy_bn_to_torch(trees[tree], name, torch_bn_layers(module))


def from_sb3(policy: Any, template: dict[str, Any]) -> dict[str, Any]:
    """JAX trees ("actor", "actor_target", "qf", "qf_target") holding an SB3 policy's weights.

    ``template`` gives each tree's structure (e.g. the trees of an :class:`ACCJaxPolicy`).
    """
    from sumo_acc.rl.jax_bn import copy_bn_from_torch, torch_bn_layers

    out = {k: jax.tree.map(lambda a: a, v) for k, v in template.items()}
    for key, module in _sb3_nets(policy).items():
        tree, name = key.split("/")
        layers = out[tree]["params"][name]
        copy_bn_from_torch(out[tree], name, torch_bn_layers(module))
        for i, lin in enumerate(_torch_linears(module)):
            layers[f"l{i}"] = {
                "kernel": jnp.asarray(lin.weight.detach().numpy().T),
                "bias": jnp.asarray(lin.bias.detach().numpy()),
            }
    return out
