"""Policy pieces for SB3's DDPG/TD3/SAC on the car-following task (docs/formulation.md section 3).

Everything here plugs into stable-baselines3 through its documented extension points
(``policy_kwargs``, a features-extractor class, a policy subclass overriding ``make_actor`` /
``make_critic`` / ``_build``); the algorithms themselves are SB3's, used unchanged.

* :class:`ScaledObs` divides the observation [e [m], e_v [m/s], a [m/s^2]] by fixed scales
  (default 15 m, 5 m/s, 3 m/s^2) so every input is O(1). The scales are buffers, so they are
  saved with the agent and the shipped agent takes raw ACC states.
* :class:`BNTD3Policy` is SB3's ``TD3Policy`` (also used by DDPG) with two options the paper needs:
  ``batch_norm`` (default on) inserts ``BatchNorm1d`` after each hidden ``Linear`` of actor and
  critic (Linear -> BN -> ReLU; ``bn_layout="ddpg"``: in the critic only on the state path
  before the action joins, :class:`LateActionQ`), and ``actor_lr_scale`` gives the actor its
  own learning rate, ``actor_lr_scale * learning_rate`` (SB3 has one ``learning_rate``, which it
  writes into every optimizer before each update; :class:`ScaledAdam` applies the factor at
  step time).
  SB3 already copies BN running statistics into the target networks (TD3.train) and switches the
  policy between train mode (updates) and eval mode (rollouts, prediction), and ``save``/``load``
  keep the running statistics, which live in the modules' state dicts. The critic is an
  :class:`ObjectiveCritic`: the actor's objective goes through its BN layers in eval mode, without
  which the paper's recipe diverges (docs/rl.md, "Batch normalisation").
* ``pin_action`` (off by default) makes the actor ``tanh(h(x) - h(0) + atanh(a_eq))``
  (:class:`PinnedMLP`): its action at the equilibrium x = 0 is exactly ``a_eq``, the action
  for u = 0. With the lead at constant speed x = 0, u = 0 is the equilibrium of the optimal
  closed loop (docs/formulation.md section 1), so this removes the steady-state gap error a plain
  MLP leaves wherever its output happens to cross u = 0. Everything else is learned as before.
* ``reward_params`` (off by default) makes the critic :class:`RewardCritic`:
  Q(s, a) = r(s, a) + N(s, a), with the stage reward r of docs/formulation.md section 2 computed
  exactly from the observation and the action, and only the remainder (the discounted future)
  learned. The L1-like kinks of the cost in u and in the jerk are then exact in Q, so the actor's
  gradient sees them; the TD targets and the update rule are SB3's, unchanged.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ContinuousCritic
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.td3.policies import Actor, TD3Policy
from torch import nn

from sumo_acc.model import cost_terms
from sumo_acc.params import ACCParams
from sumo_acc.rl.config import BN_LAYOUTS, DEFAULT_OBS_SCALE


class ScaledObs(BaseFeaturesExtractor):
    """Observation divided element-wise by fixed positive scales (no learnable parameters)."""

    inv_scale: th.Tensor  # a registered buffer: 1 / the observation scale

    def __init__(self, observation_space: spaces.Box, scale: Sequence[float] = DEFAULT_OBS_SCALE):
        n = int(np.prod(observation_space.shape))
        super().__init__(observation_space, features_dim=n)
        scale_arr = np.asarray(scale, dtype=np.float32).reshape(-1)
        if scale_arr.shape != (n,) or not np.all(np.isfinite(scale_arr)) or np.any(scale_arr <= 0):
            raise ValueError(f"obs scale must be {n} positive numbers, got {list(scale)}")
        self.register_buffer("inv_scale", th.as_tensor(1.0 / scale_arr))

    def forward(self, observations: th.Tensor) -> th.Tensor:
        """Scale a batch of observations."""
        return th.flatten(observations, start_dim=1) * self.inv_scale


class ScaledAdam(th.optim.Adam):
    """Adam whose step size is ``lr_scale`` times the ``lr`` stored in its parameter groups.

    SB3 overwrites every optimizer's ``lr`` with its schedule before each update; this keeps a
    fixed ratio to that value (the actor's 1e-4 against the critic's 1e-3 in the paper).
    """

    def __init__(self, params: Any, lr: float = 1e-3, lr_scale: float = 1.0, **kwargs: Any):
        if not (np.isfinite(lr_scale) and lr_scale > 0):
            raise ValueError(f"lr_scale must be positive, got {lr_scale}")
        super().__init__(params, lr=lr, **kwargs)
        self.lr_scale = float(lr_scale)

    @th.no_grad()
    def step(self, closure: Callable[[], float] | None = None) -> Any:  # noqa: D102
        saved = [group["lr"] for group in self.param_groups]
        for group in self.param_groups:
            group["lr"] = group["lr"] * self.lr_scale
        try:
            return super().step(closure)
        finally:
            for group, lr in zip(self.param_groups, saved, strict=True):
                group["lr"] = lr


def mlp(
    n_in: int, n_out: int, hidden: Sequence[int], batch_norm: bool, squash: bool
) -> nn.Sequential:
    """Linear [-> BatchNorm1d] -> ReLU per hidden layer, then Linear [-> Tanh]."""
    layers: list[nn.Module] = []
    last = n_in
    for width in hidden:
        layers.append(nn.Linear(last, width))
        if batch_norm:
            layers.append(nn.BatchNorm1d(width))
        layers.append(nn.ReLU())
        last = width
    layers.append(nn.Linear(last, n_out))
    if squash:
        layers.append(nn.Tanh())
    return nn.Sequential(*layers)


class LateActionQ(nn.Module):
    """Lillicrap et al.'s batch-norm critic on ``[s, a]``: BN on the state path only.

    ``relu(BN(W_0 s))`` for the first hidden layer, the action concatenated into the second
    layer's input, then Linear -> ReLU without batch norm (docs/rl.md, "The batch-norm layout").
    With one hidden layer the action joins at the output layer. The input is ``[s, a]`` as SB3's
    ``ContinuousCritic`` builds it, split at ``n_obs``.
    """

    def __init__(self, n_obs: int, n_act: int, hidden: Sequence[int]) -> None:
        super().__init__()
        self.n_obs = int(n_obs)
        self.state = nn.Sequential(
            nn.Linear(n_obs, hidden[0]), nn.BatchNorm1d(hidden[0]), nn.ReLU()
        )
        self.head = mlp(hidden[0] + n_act, 1, hidden[1:], batch_norm=False, squash=False)

    def forward(self, x: th.Tensor) -> th.Tensor:
        """Q-values of a batch of ``[scaled observation, action]`` rows, shape (batch, 1)."""
        s, a = x[:, : self.n_obs], x[:, self.n_obs :]
        return self.head(th.cat([self.state(s), a], dim=1))


class PinnedMLP(nn.Module):
    """``tanh(z + atanh(a_eq))`` with ``z = D(h(x) - h(0))`` for an MLP ``h`` without squashing.

    ``D`` is the identity, or with ``dead_zone`` > 0 a leaky soft threshold: slope ``leak`` for
    ``|z| <= dead_zone`` and 1 outside (continuous). It lets the actor hold u close to 0 over a
    region of states, the coasting arcs of the L1-like cost's optimum, without having to make
    ``h`` flat there.
    """

    def __init__(
        self, inner: nn.Sequential, a_eq: float, dead_zone: float = 0.0, leak: float = 0.05
    ) -> None:
        super().__init__()
        if not -1.0 < a_eq < 1.0:
            raise ValueError(f"pinned action must lie in (-1, 1), got {a_eq}")
        if not (dead_zone >= 0 and 0 < leak <= 1):
            raise ValueError(f"need dead_zone >= 0 and 0 < leak <= 1, got {dead_zone}, {leak}")
        self.inner = inner
        self.dead_zone = float(dead_zone)
        self.leak = float(leak)
        self.register_buffer("offset", th.tensor(float(np.arctanh(a_eq)), dtype=th.float32))

    def forward(self, x: th.Tensor) -> th.Tensor:
        """Actions for a batch of (scaled) observations."""
        h = self.inner(th.cat([x, th.zeros_like(x[:1])], dim=0))
        z = h[:-1] - h[-1:]
        if self.dead_zone > 0:
            z = z - (1.0 - self.leak) * z.clamp(-self.dead_zone, self.dead_zone)
        return th.tanh(z + self.offset)


@contextmanager
def batch_norm_eval(module: nn.Module) -> Iterator[None]:
    """Every batch-norm layer of ``module`` in eval mode (running statistics) inside the block."""
    layers = [m for m in module.modules() if isinstance(m, nn.modules.batchnorm._BatchNorm)]
    modes = [m.training for m in layers]
    for m in layers:
        m.eval()
    try:
        yield
    finally:
        for m, mode in zip(layers, modes, strict=True):
            m.train(mode)


class ObjectiveCritic(ContinuousCritic):
    """SB3's critic whose actor objective ``q1_forward`` uses its running BN statistics.

    SB3's ``TD3.train`` (DDPG too) computes the actor loss ``-mean Q(s, mu(s))`` with the critic
    in train mode. A batch-norm layer after the first ``Linear`` of [s, a] then subtracts the
    batch mean of ``W_a a``, so the loss is blind to any shift of all the batch's actions alike:
    the per-sample action gradients sum to zero and the actor's output level is never learned
    (docs/rl.md, "Batch normalisation"). In eval mode the normalisation is a fixed affine map and
    the gradient is that of Q. Nothing else in SB3 calls ``q1_forward``, and the running
    statistics are not updated by it (the actor's batches of ``mu(s)`` are not replay data).

    Args:
        *args: As for ``ContinuousCritic``.
        objective_bn_eval: Evaluate ``q1_forward`` with running statistics (the fix); ``False``
            is SB3's behaviour, kept to measure the difference.
        **kwargs: As for ``ContinuousCritic``.
    """

    def __init__(self, *args: Any, objective_bn_eval: bool = True, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.objective_bn_eval = bool(objective_bn_eval)

    def q1_forward(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q-value of the first head (the actor's objective)."""
        if not self.objective_bn_eval:
            return super().q1_forward(obs, actions)
        with batch_norm_eval(self):
            return super().q1_forward(obs, actions)


class RewardCritic(ObjectiveCritic):
    """The critic plus the known stage reward: Q(s, a) = -min(c(s, u(a)), 1) + N(s, a).

    Args:
        *args: As for :class:`ObjectiveCritic`.
        reward_params: Problem parameters of the cost (and the action -> u map).
        **kwargs: As for :class:`ObjectiveCritic`.
    """

    def __init__(self, *args: Any, reward_params: ACCParams, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.reward_params = reward_params

    def reward(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """The environment's reward for raw observations [e, e_v, a] and actions in [-1, 1]."""
        p = self.reward_params
        u = p.u_min + (actions[:, :1].clamp(-1.0, 1.0) + 1.0) * (0.5 * (p.u_max - p.u_min))
        c_e, c_u, c_j = cost_terms(obs[:, :1], u, obs[:, 2:3], p)
        return -(c_e + c_u + c_j).clamp(max=1.0)

    def forward(self, obs: th.Tensor, actions: th.Tensor) -> tuple[th.Tensor, ...]:
        """Q-values of every critic head."""
        r = self.reward(obs, actions)
        return tuple(q + r for q in super().forward(obs, actions))

    def q1_forward(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q-value of the first head (the actor's objective)."""
        return super().q1_forward(obs, actions) + self.reward(obs, actions)


class BNTD3Policy(TD3Policy):
    """SB3 ``TD3Policy`` with optional batch norm between hidden layers and a separate actor lr.

    Args:
        *args: As for ``TD3Policy``.
        batch_norm: Insert ``BatchNorm1d`` after each hidden layer of actor and critic.
        bn_layout: ``"all"`` (the above) or ``"ddpg"``: the critic is a :class:`LateActionQ`
            (the actor is the same in both).
        actor_lr_scale: Actor learning rate = ``actor_lr_scale * learning_rate``.
        pin_action: If set, the actor's action at observation 0 (see :class:`PinnedMLP`).
        dead_zone: Soft-threshold half-width of a pinned actor (pre-activation units).
        reward_params: If set, the critic is a :class:`RewardCritic` for this cost.
        objective_bn_eval: The actor's objective uses the critic's running BN statistics
            (:class:`ObjectiveCritic`); ``False`` is SB3's train-mode objective.
        **kwargs: As for ``TD3Policy``.
    """

    def __init__(
        self,
        *args: Any,
        batch_norm: bool = True,
        bn_layout: str = "all",
        actor_lr_scale: float = 1.0,
        pin_action: float | None = None,
        dead_zone: float = 0.0,
        reward_params: ACCParams | None = None,
        objective_bn_eval: bool = True,
        **kwargs: Any,
    ):
        self.reward_params = reward_params
        self.objective_bn_eval = bool(objective_bn_eval)
        self.batch_norm = bool(batch_norm)
        if bn_layout not in BN_LAYOUTS:
            raise ValueError(f"bn_layout must be one of {BN_LAYOUTS}, got {bn_layout!r}")
        self.bn_layout = str(bn_layout)
        self.actor_lr_scale = float(actor_lr_scale)
        self.pin_action = None if pin_action is None else float(pin_action)
        self.dead_zone = float(dead_zone)
        if self.pin_action is not None and self.batch_norm:
            raise ValueError("a pinned actor has no batch norm (h(0) would depend on the batch)")
        super().__init__(*args, **kwargs)

    def make_actor(self, features_extractor: BaseFeaturesExtractor | None = None) -> Actor:
        """SB3's actor with its ``mu`` network rebuilt with optional batch norm."""
        actor = super().make_actor(features_extractor)
        assert self.action_space.shape is not None  # a Box
        n_act = int(np.prod(self.action_space.shape))
        if self.pin_action is None:
            mu: nn.Module = mlp(actor.features_dim, n_act, actor.net_arch, self.batch_norm, True)
        else:
            inner = mlp(actor.features_dim, n_act, actor.net_arch, False, squash=False)
            mu = PinnedMLP(inner, self.pin_action, dead_zone=self.dead_zone)
        actor.mu = mu.to(self.device)  # type: ignore[assignment]  # any module maps obs to action
        return actor

    def make_critic(
        self, features_extractor: BaseFeaturesExtractor | None = None
    ) -> ContinuousCritic:
        """An :class:`ObjectiveCritic` or a :class:`RewardCritic`; Q nets with optional BN."""
        kwargs = self._update_features_extractor(self.critic_kwargs, features_extractor)
        kwargs["objective_bn_eval"] = self.objective_bn_eval
        if self.reward_params is None:
            critic: ObjectiveCritic = ObjectiveCritic(**kwargs)
        else:
            critic = RewardCritic(**kwargs, reward_params=self.reward_params)
        critic = critic.to(self.device)
        first = critic.q_networks[0]
        assert isinstance(first, nn.Sequential) and isinstance(first[0], nn.Linear)
        n_in = first[0].in_features  # features + action
        assert self.action_space.shape is not None  # a Box
        n_act = int(np.prod(self.action_space.shape))
        arch = cast(list[int], self.critic_kwargs["net_arch"])
        critic.q_networks = []
        for idx in range(critic.n_critics):
            if self.batch_norm and self.bn_layout == "ddpg":
                q_net: nn.Module = LateActionQ(n_in - n_act, n_act, arch)
            else:
                q_net = mlp(n_in, 1, arch, self.batch_norm, squash=False)
            q_net = q_net.to(self.device)
            critic.add_module(f"qf{idx}", q_net)  # replaces SB3's module of the same name
            critic.q_networks.append(q_net)
        return critic

    def _build(self, lr_schedule: Callable[[float], float]) -> None:
        super()._build(lr_schedule)
        if self.actor_lr_scale != 1.0:
            kwargs = {k: v for k, v in self.optimizer_kwargs.items() if k != "lr_scale"}
            self.actor.optimizer = ScaledAdam(
                self.actor.parameters(), lr=lr_schedule(1), lr_scale=self.actor_lr_scale, **kwargs
            )

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            batch_norm=self.batch_norm,
            bn_layout=self.bn_layout,
            actor_lr_scale=self.actor_lr_scale,
            pin_action=self.pin_action,
            dead_zone=self.dead_zone,
            reward_params=self.reward_params,
            objective_bn_eval=self.objective_bn_eval,
        )
        return data
