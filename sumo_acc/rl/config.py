"""Training configuration: the paper's DDPG settings (docs/formulation.md section 3) as defaults.

Light on purpose (no torch, no SB3): the ``train`` command derives its flags from these fields
(help, unit and extra spellings in each field's metadata; :mod:`sumo_acc.configs`) and reads
``--config FILE.toml`` of them (docs/cli.md, "Training flags").
"""

from __future__ import annotations

import math
import typing
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

from sumo_acc.errors import UserInputError
from sumo_acc.model import delay_split
from sumo_acc.params import MAX_SEED, TRAINING_RANGE, ACCParams

Algo = Literal["ddpg", "td3", "sac"]
NoiseType = Literal["normal", "ou"]
# Where batch norm goes (docs/rl.md, "The batch-norm layout"): "all" after every hidden Linear
# of actor and critic; "ddpg" Lillicrap et al.'s, the critic's BN on the state path only, the
# action joining at the second layer.
# "actor" / "critic": batch norm in that network only (the JAX backend's ablations of docs/rl.md,
# "Why the critic runs away (eighth stop)").
BNLayout = Literal["all", "ddpg", "actor", "critic"]
# Which batch the critic's BN normalises in the TD loss (same section): "replay" SB3's (s, a)
# only; "joint" [(s, a); (s', mu'(s'))] through online and target critics; "crossq" that
# joint batch through the online critic alone, which also gives Q(s', a'); "online" the replay's
# (s, a), Q(s', a') from the online critic in eval mode, "separate" in train mode on the (s', a')
# batch alone (crossq's ablations).
BNTD = Literal["replay", "joint", "crossq", "online", "separate"]
ALGOS: tuple[str, ...] = typing.get_args(Algo)
NOISE_TYPES: tuple[str, ...] = typing.get_args(NoiseType)
BN_LAYOUTS: tuple[str, ...] = typing.get_args(BNLayout)
BN_TDS: tuple[str, ...] = typing.get_args(BNTD)
SB3_BN_LAYOUTS = ("all", "ddpg")  # the SB3 backend's (the others are the JAX backend's)
DEFAULT_OBS_SCALE = (15.0, 5.0, 3.0)  # [m, m/s, m/s^2]: e_nmax, training e_v range, |u_min|


# Upper bounds of the sizes (each with its reason): past them a run exhausts memory or time
# before it learns anything, so they are refused up front.
INT_MAX: dict[str, tuple[int, str]] = {
    "total_steps": (1_000_000_000, "a billion transitions"),
    "buffer_size": (10_000_000, "about 0.4 GB of float32 transitions"),
    "batch_size": (65_536, "a mini-batch, not the replay memory"),
    "train_freq": (1_000_000, "env steps between updates"),
    "n_envs": (256, "lockstep env copies in one process"),
    "eval_every": (1_000_000_000, "transitions between validations"),
    "n_val": (10_000, "validation episodes per evaluation"),
    "threads": (256, "torch threads"),
    "n_step": (1_000, "n-step returns (an episode is 200 steps)"),
    "learning_starts": (1_000_000_000, "random-action transitions"),
    "gradient_steps": (1_000_000, "gradient steps per update"),
    "seed": (MAX_SEED, "a seed of the simulators and generators"),
}
_COUNTS = (
    "total_steps",
    "buffer_size",
    "batch_size",
    "train_freq",
    "n_envs",
    "eval_every",
    "n_val",
    "threads",
    "n_step",
)
MAX_LAYERS, MAX_WIDTH = 8, 4096  # hidden layers and units per layer
FLOAT_MAX: dict[str, tuple[float, str]] = {
    "noise_std": (100.0, "m/s^2"),
    "noise_corr_s": (3600.0, "s"),
    "dead_zone": (100.0, "pre-tanh units"),
}


def _f(default: Any, help_text: str, unit: str = "", aliases: tuple[str, ...] = ()) -> Any:
    """A field with its help, unit and extra flag spellings (read by :mod:`sumo_acc.configs`)."""
    meta: dict[str, Any] = {"help": help_text, "aliases": aliases}
    if unit:
        meta["unit"] = unit
    return field(default=default, metadata=meta)


def _check_bounds(c: TrainConfig) -> None:
    """Sizes below the limits of :data:`INT_MAX`, :data:`FLOAT_MAX` and the network's."""
    for name, (hi, why) in INT_MAX.items():
        if getattr(c, name) > hi:
            raise UserInputError(
                f"TrainConfig.{name} must be at most {hi:,} ({why}), got {getattr(c, name)!r}"
            )
    if len(c.hidden) > MAX_LAYERS or max(c.hidden) > MAX_WIDTH:
        raise UserInputError(
            f"TrainConfig.hidden: at most {MAX_LAYERS} layers of at most {MAX_WIDTH} units, "
            f"got {c.hidden!r}"
        )
    for name, (top, unit) in FLOAT_MAX.items():
        if getattr(c, name) > top:
            raise UserInputError(
                f"TrainConfig.{name} must be at most {top:g} {unit}, got {getattr(c, name)!r}"
            )
    if max(c.obs_scale) > 1e6:
        raise UserInputError(f"TrainConfig.obs_scale must be at most 1e6, got {c.obs_scale!r}")


DEFAULT_BN_MOMENTUM = 0.1  # torch's BatchNorm1d, the SB3 backend's [-]
PLAIN_BN_CLIPS = (1.0, 0.0)  # batch renorm's r_max, d_max that make it plain batch norm [-]
# Batch renorm's largest clips (Ioffe 2017 relaxes to r_max 3, d_max 5) and warm-up (updates).
MAX_RENORM_CLIP, MAX_RENORM_WARMUP = 1e3, 1_000_000_000


def _check_bn_options(c: TrainConfig) -> None:
    """BN momentum, batch renorm and the critic's widths (docs/rl.md, "... (ninth stop)")."""
    if not (math.isfinite(c.bn_momentum) and 0 < c.bn_momentum <= 1):
        raise UserInputError(f"TrainConfig.bn_momentum must be in (0, 1], got {c.bn_momentum!r}")
    clips = c.bn_renorm
    ok = len(clips) == 2 and all(math.isfinite(v) for v in clips)
    if not (ok and 1 <= clips[0] <= MAX_RENORM_CLIP and 0 <= clips[1] <= MAX_RENORM_CLIP):
        raise UserInputError(
            f"TrainConfig.bn_renorm must be R_MAX D_MAX with 1 <= R_MAX <= {MAX_RENORM_CLIP:g} "
            f"and 0 <= D_MAX <= {MAX_RENORM_CLIP:g}, got {clips!r}"
        )
    w = c.bn_renorm_warmup
    if not (isinstance(w, int) and not isinstance(w, bool) and 0 <= w <= MAX_RENORM_WARMUP):
        raise UserInputError(
            f"TrainConfig.bn_renorm_warmup must be an integer in [0, {MAX_RENORM_WARMUP:,}], "
            f"got {w!r}"
        )
    widths = c.critic_hidden
    if any(not (isinstance(h, int) and 1 <= h <= MAX_WIDTH) for h in widths) or (
        len(widths) > MAX_LAYERS
    ):
        raise UserInputError(
            f"TrainConfig.critic_hidden: at most {MAX_LAYERS} layers of 1 to {MAX_WIDTH} units, "
            f"got {widths!r}"
        )
    bn_only = [f for f in jax_only_bn_fields(c) if f != "critic_hidden"]
    if bn_only and not c.use_batch_norm:
        raise UserInputError(
            f"TrainConfig.{' / '.join(bn_only)}: only with batch norm (drop --no-batch-norm)"
        )


def jax_only_bn_fields(c: TrainConfig) -> list[str]:
    """The fields of :func:`_check_bn_options` off their defaults (the sb3 backend has none)."""
    defaults = {
        "bn_momentum": DEFAULT_BN_MOMENTUM,
        "bn_renorm": PLAIN_BN_CLIPS,
        "bn_renorm_warmup": 0,
        "critic_hidden": (),
    }
    return [name for name, value in defaults.items() if getattr(c, name) != value]


RANGE_FIELDS = ("rand_delay", "rand_tau", "rand_noise", "init_e")
# Largest randomised delay [s] and lag [s], gap error [m]: the study's delays end at 0.4 s.
MAX_RAND_DELAY, MAX_RAND_TAU, MAX_INIT_E = 1.0, 10.0, 100.0
# Most commands in the observation: 5 s of them at the 0.1 s step, far past any delay studied.
MAX_OBS_COMMANDS = 50


def _check_pair(c: TrainConfig, name: str, lo: float, hi: float, unit: str) -> None:
    """A [low, high] range inside [lo, hi]."""
    pair = getattr(c, name)
    ok = len(pair) == 2 and all(math.isfinite(v) for v in pair)
    if not (ok and lo <= pair[0] <= pair[1] <= hi):
        raise UserInputError(
            f"TrainConfig.{name} must be LOW HIGH with {lo:g} <= LOW <= HIGH <= {hi:g} {unit}, "
            f"got {pair!r}"
        )


def _check_randomisation(c: TrainConfig) -> None:
    """The randomisation ranges (docs/rl.md, "The robust agent"); the jax backend only."""
    _check_pair(c, "rand_delay", 0.0, MAX_RAND_DELAY, "s")
    _check_pair(c, "rand_tau", 0.0, MAX_RAND_TAU, "s")
    if max(c.rand_tau) > 0 and c.rand_tau[0] < 1e-3:
        raise UserInputError(f"TrainConfig.rand_tau must be 0 0 or >= 0.001 s, got {c.rand_tau!r}")
    if not all(math.isfinite(v) and 0 <= v <= 100 for v in c.rand_noise):
        raise UserInputError(
            f"TrainConfig.rand_noise must be two stds in [0, 100] (m, m/s), got {c.rand_noise!r}"
        )
    _check_pair(c, "init_e", -MAX_INIT_E, MAX_INIT_E, "m")
    if c.init_agent and not Path(c.init_agent).is_file():
        raise UserInputError(f"TrainConfig.init_agent: agent file {c.init_agent} not found")
    lead = c.rand_lead_std
    if not (math.isfinite(lead) and 0 <= lead <= 100):
        raise UserInputError(f"TrainConfig.rand_lead_std must be in [0, 100] m/s^2, got {lead!r}")
    corr = c.rand_lead_tau
    if not (math.isfinite(corr) and 1e-3 <= corr <= 100):
        raise UserInputError(f"TrainConfig.rand_lead_tau must be in [0.001, 100] s, got {corr!r}")
    _check_robust_options(c)


def _check_robust_options(c: TrainConfig) -> None:
    """The commands in the observation, the delay curriculum, the nominal validation weight."""
    k = c.obs_commands
    if not (isinstance(k, int) and 0 <= k <= MAX_OBS_COMMANDS):
        raise UserInputError(
            f"TrainConfig.obs_commands must be an integer in [0, {MAX_OBS_COMMANDS}], got {k!r}"
        )
    for name in ("delay_curriculum", "val_nominal_weight", "val_lead_weight"):
        value = getattr(c, name)
        if not (math.isfinite(value) and 0 <= value <= 1):
            raise UserInputError(f"TrainConfig.{name} must be in [0, 1], got {value!r}")
    w = c.hold_actor
    if not (isinstance(w, int) and not isinstance(w, bool) and 0 <= w < c.total_steps):
        raise UserInputError(
            f"TrainConfig.hold_actor must be an integer in [0, total_steps), got {w!r}"
        )
    if c.val_nominal_weight + c.val_lead_weight > 1:
        raise UserInputError(
            "TrainConfig.val_nominal_weight + val_lead_weight must be at most 1, got "
            f"{c.val_nominal_weight!r} + {c.val_lead_weight!r}"
        )
    if c.val_lead_weight > 0 and c.rand_lead_std <= 0:
        raise UserInputError(
            "TrainConfig.val_lead_weight needs a moving lead (--rand-lead-std > 0), got "
            f"rand_lead_std {c.rand_lead_std!r}"
        )
    if c.delay_curriculum > 0 and c.rand_delay[1] <= c.rand_delay[0]:
        raise UserInputError(
            "TrainConfig.delay_curriculum needs a delay range to widen (--rand-delay LOW HIGH "
            f"with LOW < HIGH), got rand_delay {c.rand_delay!r}"
        )


# Largest anchor weight: past it the actor only copies the anchor (the Q term is O(1) here).
MAX_ANCHOR_WEIGHT = 1e6


def _check_anchor(c: TrainConfig) -> None:
    """The anchor's agent, weight and width (docs/rl.md, "A robust agent anchored ...")."""
    w = c.anchor_weight
    if not (math.isfinite(w) and 0 <= w <= MAX_ANCHOR_WEIGHT):
        raise UserInputError(
            f"TrainConfig.anchor_weight must be in [0, {MAX_ANCHOR_WEIGHT:g}], got {w!r}"
        )
    width = c.anchor_width
    if not (math.isfinite(width) and 0 <= width <= MAX_INIT_E):
        raise UserInputError(
            f"TrainConfig.anchor_width must be in [0, {MAX_INIT_E:g}] m, got {width!r}"
        )
    if (w > 0 or width > 0) and not c.anchor_agent:
        raise UserInputError(
            "TrainConfig.anchor_weight and anchor_width need an anchor agent (--anchor-agent ZIP)"
        )
    if c.anchor_agent and not Path(c.anchor_agent).is_file():
        raise UserInputError(f"TrainConfig.anchor_agent: agent file {c.anchor_agent} not found")
    if c.anchor_agent and c.use_batch_norm:
        raise UserInputError(
            "TrainConfig.anchor_agent needs an actor without batch norm (add --no-batch-norm)"
        )


# Longest prediction of the Smith-predictor composition [s]: the randomised delays' range.
MAX_PREDICT_DELAY = 0.4


def _check_predict(c: TrainConfig) -> None:
    """The prediction's delay and what it needs (docs/rl.md, "The HWFET target (ninth stop)")."""
    d = c.predict_delay
    if not (math.isfinite(d) and 0 <= d <= MAX_PREDICT_DELAY):
        raise UserInputError(
            f"TrainConfig.predict_delay must be in [0, {MAX_PREDICT_DELAY:g}] s, got {d!r}"
        )
    if d == 0:
        return
    if not (c.init_agent or c.anchor_agent):
        raise UserInputError(
            "TrainConfig.predict_delay needs an agent to compose (--init-agent or --anchor-agent)"
        )
    need = commands_needed(d, ACCParams.dt)
    if c.obs_commands < need:
        raise UserInputError(
            f"TrainConfig.predict_delay {d!r} s reads the {need} commands in flight: needs "
            f"obs_commands >= {need} (--obs-commands), got {c.obs_commands!r}"
        )


def commands_needed(delay: float, dt: float) -> int:
    """Commands in flight over ``delay`` [s] (steps of ``dt``): m, one more for a split step."""
    m, rest = delay_split(delay, dt)
    return m + (1 if rest > 0 else 0)


# Largest target-policy noise std [m/s^2]: the width of the command range of any vehicle here.
MAX_TARGET_NOISE = 40.0


def _check_target_noise(c: TrainConfig) -> None:
    """TD3's target smoothing: a std in [0, 40] m/s^2, on the jax backend's DDPG without BN."""
    sigma = c.target_noise
    if not (math.isfinite(sigma) and 0 <= sigma <= MAX_TARGET_NOISE):
        raise UserInputError(
            f"TrainConfig.target_noise must be in [0, {MAX_TARGET_NOISE:g}] m/s^2, got {sigma!r}"
        )
    if sigma > 0 and (c.algo != "ddpg" or c.use_batch_norm):
        raise UserInputError(
            "TrainConfig.target_noise needs ddpg without batch norm (add --no-batch-norm)"
        )


@dataclass(frozen=True)
class TrainConfig:
    """One training run. Defaults are the paper's DDPG (section 3) plus observation scaling.

    Speed-only settings (they do not change the update rule or the 1:1 ratio of gradient steps
    to environment transitions): ``n_envs`` (lockstep copies of the env in one process, one
    batched policy call per step), ``train_freq`` (env steps between update bursts), ``threads``
    (torch intra-op threads; 1 is fastest for these tiny nets), ``fused_adam``.
    ``gradient_steps=-1`` means one gradient step per collected transition.

    ``noise_type="ou"`` makes the exploration noise temporally correlated (correlation time
    ``noise_corr_s``, the same stationary std), which moves the state away from the policy's own
    trajectory far more than white noise of the same size. ``n_step > 1`` uses SB3's n-step
    returns for the critic target.

    ``pin_equilibrium`` builds the actor so that its output at x = 0 is exactly u = 0 (see
    :class:`sumo_acc.rl.policies.PinnedMLP`); ``dead_zone > 0`` adds its leaky soft threshold.

    ``reward_critic`` adds the known stage reward to the critic's output, so only the future is
    learned (see :class:`sumo_acc.rl.policies.RewardCritic`).

    ``policy_avg`` keeps an exponential moving average of the actor's parameters (Polyak
    averaging of the iterates, window about ``1 / (1 - policy_avg)`` transitions). It never feeds
    back into training; it is validated beside the live actor and can be the kept model.
    """

    algo: Algo = _f("ddpg", "learning algorithm")
    total_steps: int = _f(1_000_000, "environment transitions", "-", aliases=("--steps",))
    seed: int = _f(0, "seed of the environments, networks and noise")
    critic_lr: float = _f(1e-3, "critic learning rate (SAC: all nets)", "-")
    lr_decay: bool = _f(False, "decay both learning rates linearly to 0 over total_steps")
    actor_lr: float = _f(1e-4, "actor learning rate", "-")
    tau: float = _f(0.001, "target update rate", "-")
    gamma: float = _f(0.99, "discount", "-")
    buffer_size: int = _f(500_000, "replay memory", "transitions")
    batch_size: int = _f(64, "mini-batch", "transitions")
    noise_std: float = _f(0.02, "exploration noise on u, stationary std (ddpg/td3)", "m/s^2")
    noise_type: NoiseType = _f("normal", "white Gaussian or Ornstein-Uhlenbeck noise")
    noise_corr_s: float = _f(1.0, "OU noise correlation time", "s", aliases=("--noise-corr",))
    n_step: int = _f(1, "n-step returns in the critic target", "-")
    hidden: tuple[int, ...] = _f((64, 64), "ReLU units per hidden layer, actor and critic")
    batch_norm: bool | None = _f(None, "batch norm between hidden layers; none = on for ddpg/td3")
    bn_layout: BNLayout = _f(
        "all",
        "batch-norm layout: all hidden layers, ddpg's (no BN at or after the action), "
        "or in the actor / critic only (jax backend)",
    )
    bn_td: BNTD = _f(
        "replay",
        "batch the critic's BN normalises in the TD loss: replay (s, a), joint "
        "[(s, a); (s', mu'(s'))] in online and target critic, crossq (online critic only), or "
        "online / separate (replay batch, Q(s', a') from the online critic in eval mode / in "
        "train mode on the (s', a') batch; jax backend)",
    )
    # Batch renormalisation and a critic of its own width (docs/rl.md, "Batch renormalisation
    # and wider critics (ninth stop)"; jax backend): the defaults leave the training as it was.
    bn_momentum: float = _f(
        DEFAULT_BN_MOMENTUM, "rate of the BN running statistics per update (jax backend)", "-"
    )
    bn_renorm: tuple[float, float] = _f(
        PLAIN_BN_CLIPS,
        "batch renorm's clips R_MAX D_MAX of r and d; 1 0 = plain BN (jax backend)",
        "-",
    )
    bn_renorm_warmup: int = _f(0, "updates of plain BN before batch renorm (jax backend)", "-")
    critic_hidden: tuple[int, ...] = _f(
        (), "the critic's ReLU units per hidden layer; none given = --hidden (jax backend)"
    )
    obs_scale: tuple[float, float, float] = _f(
        DEFAULT_OBS_SCALE, "observation scales E EV A", "m, m/s, m/s^2"
    )
    learning_starts: int = _f(1_000, "random-action transitions before the first update", "-")
    train_freq: int = _f(1, "env steps (of all n_envs) between updates", "-")
    gradient_steps: int = _f(-1, "gradient steps per update; -1 = one per transition", "-")
    n_envs: int = _f(1, "lockstep training envs", "-")
    eval_every: int = _f(10_000, "transitions between validations", "-")
    n_val: int = _f(20, "validation initial states", "-")
    threads: int = _f(1, "torch threads", "-")
    fused_adam: bool = _f(True, "one fused kernel per Adam step (same update, faster)")
    pin_equilibrium: bool = _f(False, "actor gives exactly u = 0 at x = 0 (no batch norm)")
    dead_zone: float = _f(0.0, "pinned actor's soft-threshold half-width, pre-tanh units", "-")
    reward_critic: bool = _f(False, "Q = known stage reward + learned remainder (ddpg/td3)")
    policy_avg: float = _f(0.0, "EMA decay per transition of an averaged actor; 0 = off", "-")
    # Every validated actor kept for selection after the run (docs/rl.md, "Selection that
    # predicts the grids"); changes no number of the training.
    snapshots: bool = _f(False, "keep every validated actor (live, averaged) in OUT/snapshots/")
    # Domain randomisation (docs/rl.md, "The robust agent"; sumo_acc.rl.randomisation): the
    # defaults randomise nothing and leave the training as it was.
    rand_delay: tuple[float, float] = _f((0.0, 0.0), "per-episode actuation delay LOW HIGH", "s")
    rand_tau: tuple[float, float] = _f(
        (0.0, 0.0), "per-episode powertrain lag LOW HIGH; 0 0 = the model's", "s"
    )
    rand_lead_std: float = _f(0.0, "largest per-episode std of an OU lead accel", "m/s^2")
    rand_lead_tau: float = _f(2.0, "OU lead acceleration's correlation time", "s")
    rand_noise: tuple[float, float] = _f(
        (0.0, 0.0), "largest per-episode observation noise std on E EV", "m, m/s"
    )
    init_e: tuple[float, float] = _f(TRAINING_RANGE.e, "initial gap error LOW HIGH", "m")
    init_agent: str = _f("", "warm start: actor and critic of this agent zip; '' = none")
    # The robust agent's observation, curriculum and selection (docs/rl.md, "The robust
    # agent"); the defaults leave the training as it was.
    obs_commands: int = _f(0, "last K commands sent, appended to the observation", "-")
    delay_curriculum: float = _f(
        0.0, "fraction of the run over which the delay range widens to rand_delay", "-"
    )
    val_nominal_weight: float = _f(
        0.0, "weight of the nominal validation (no delay) in the robust one", "-"
    )
    val_lead_weight: float = _f(
        0.0, "weight of the moving-lead validation (OU lead, 0.2 s delay) in the robust one", "-"
    )
    # A warm-started critic first learns the randomised domain with the actor held (its
    # learning rate 0); the default leaves the training as it was.
    hold_actor: int = _f(0, "transitions after learning_starts with the actor held", "-")
    # The anchor (docs/rl.md, "A robust agent anchored to the nominal one"): a behaviour-cloning
    # term towards an agent's action on the same state in the actor loss; the defaults leave the
    # training as it was.
    anchor_agent: str = _f("", "agent zip whose actions anchor the actor; '' = none")
    anchor_weight: float = _f(0.0, "weight of the anchor term (actions in [-1, 1])", "-")
    anchor_width: float = _f(
        0.0, "anchor weight's Gaussian width in the gap error e; 0 = the same everywhere", "m"
    )
    # The Smith-predictor composition (docs/rl.md, "The HWFET target (ninth stop)"): the
    # warm-start and anchor agents act on the state predicted over this delay from the commands
    # in the observation; the default leaves the training as it was.
    predict_delay: float = _f(
        0.0, "warm-start/anchor agents act on the state predicted this far ahead; 0 = none", "s"
    )
    # TD3's target policy smoothing (docs/rl.md, "Ninth stop"): noise on the target actor's
    # command in the critic's target, clipped at TD3's 2.5 stds; the default 0 is DDPG's target.
    target_noise: float = _f(
        0.0, "std of the target actor's command noise (TD3 smoothing); 0 = off (jax)", "m/s^2"
    )

    def __post_init__(self) -> None:
        self._check_choices()
        self._check_counts()
        self._check_rates()
        self._check_shapes()
        _check_bounds(self)
        self._check_options()
        _check_randomisation(self)
        _check_anchor(self)
        _check_predict(self)
        _check_target_noise(self)
        _check_bn_options(self)

    def _check_choices(self) -> None:
        """The algorithm and the noise type are known ones."""
        if self.algo not in ALGOS:
            raise UserInputError(f"algo must be one of {', '.join(ALGOS)}, got {self.algo!r}")
        if self.noise_type not in NOISE_TYPES:
            raise UserInputError(
                f"noise_type must be one of {', '.join(NOISE_TYPES)}, got {self.noise_type!r}"
            )
        if self.bn_layout not in BN_LAYOUTS:
            raise UserInputError(
                f"TrainConfig.bn_layout must be one of {', '.join(BN_LAYOUTS)}, "
                f"got {self.bn_layout!r}"
            )
        if self.bn_td not in BN_TDS:
            raise UserInputError(
                f"TrainConfig.bn_td must be one of {', '.join(BN_TDS)}, got {self.bn_td!r}"
            )

    def _check_counts(self) -> None:
        """Sizes and counts are integers >= 1 (learning_starts >= 0, gradient_steps -1 allowed)."""
        for name in _COUNTS:
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise UserInputError(f"TrainConfig.{name} must be an integer >= 1, got {value!r}")
        if not (isinstance(self.learning_starts, int) and self.learning_starts >= 0):
            raise UserInputError(
                f"TrainConfig.learning_starts must be >= 0, got {self.learning_starts!r}"
            )
        g = self.gradient_steps
        if not (isinstance(g, int) and (g >= 1 or g == -1)):
            raise UserInputError(f"TrainConfig.gradient_steps must be >= 1 or -1, got {g!r}")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise UserInputError(
                f"TrainConfig.seed must be a non-negative integer, got {self.seed!r}"
            )

    def _check_rates(self) -> None:
        """Rates in (0, 1]; noise, correlation time, averaging and dead zone in range."""
        for name in ("critic_lr", "actor_lr", "tau", "gamma"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0 < value <= 1):
                raise UserInputError(f"TrainConfig.{name} must be in (0, 1], got {value!r}")
        if not (math.isfinite(self.noise_std) and self.noise_std >= 0):
            raise UserInputError(
                f"TrainConfig.noise_std must be >= 0 m/s^2, got {self.noise_std!r}"
            )
        if not (math.isfinite(self.noise_corr_s) and self.noise_corr_s > 0):
            raise UserInputError(
                f"TrainConfig.noise_corr_s must be > 0 s, got {self.noise_corr_s!r}"
            )
        if not (math.isfinite(self.policy_avg) and 0 <= self.policy_avg < 1):
            raise UserInputError(
                f"TrainConfig.policy_avg must be in [0, 1), got {self.policy_avg!r}"
            )
        if not (math.isfinite(self.dead_zone) and self.dead_zone >= 0):
            raise UserInputError(f"TrainConfig.dead_zone must be >= 0, got {self.dead_zone!r}")

    def _check_shapes(self) -> None:
        """Hidden widths positive; three positive observation scales."""
        if not self.hidden or any(not (isinstance(h, int) and h >= 1) for h in self.hidden):
            raise UserInputError(
                f"TrainConfig.hidden must be positive layer widths, got {self.hidden!r}"
            )
        if len(self.obs_scale) != 3 or any(
            not (math.isfinite(s) and s > 0) for s in self.obs_scale
        ):
            raise UserInputError(
                f"TrainConfig.obs_scale must be 3 positive numbers, got {self.obs_scale!r}"
            )

    def _check_options(self) -> None:
        """Options that need another: pinning, dead zone, reward critic, batch norm."""
        if self.pin_equilibrium and (self.algo == "sac" or self.use_batch_norm):
            raise UserInputError(
                "pin_equilibrium needs ddpg or td3 without batch norm (add --no-batch-norm)"
            )
        if self.dead_zone > 0 and not self.pin_equilibrium:
            raise UserInputError("dead_zone needs pin_equilibrium (--pin-equilibrium)")
        if self.reward_critic and self.algo == "sac":
            raise UserInputError("reward_critic is available for ddpg and td3 only")
        if self.algo == "sac" and self.batch_norm:
            raise UserInputError(
                "batch norm is available for ddpg and td3 only; use --no-batch-norm with sac"
            )
        if self.bn_td != "replay" and not self.use_batch_norm:
            raise UserInputError(f"bn_td {self.bn_td!r} needs batch norm (drop --no-batch-norm)")

    @property
    def randomised(self) -> bool:
        """Whether the run needs the randomised env (any robust-agent field off its default)."""
        return (
            max(self.rand_delay) > 0
            or self.obs_commands > 0
            or self.delay_curriculum > 0
            or self.val_nominal_weight > 0
            or self.val_lead_weight > 0
            or self.hold_actor > 0
            or max(self.rand_tau) > 0
            or self.rand_lead_std > 0
            or max(self.rand_noise) > 0
            or tuple(self.init_e) != TRAINING_RANGE.e
            or bool(self.init_agent)
            or bool(self.anchor_agent)
        )

    @property
    def full_obs_scale(self) -> tuple[float, ...]:
        """Scales of the whole observation: ``obs_scale``, then a's scale for each command."""
        return (*self.obs_scale, *(self.obs_scale[2],) * self.obs_commands)

    @property
    def net_arch(self) -> list[int] | dict[str, list[int]]:
        """SB3's / SBX's ``net_arch``: the shared widths, or the actor's and the critic's."""
        if not self.critic_hidden:
            return list(self.hidden)
        return {"pi": list(self.hidden), "qf": list(self.critic_hidden)}

    @property
    def use_batch_norm(self) -> bool:
        """Whether the policy has batch norm (resolves the ``None`` default)."""
        return (self.algo != "sac") if self.batch_norm is None else bool(self.batch_norm)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping, with the resolved batch-norm flag."""
        out = asdict(self)
        out["hidden"] = list(self.hidden)
        out["obs_scale"] = list(self.obs_scale)
        out["critic_hidden"] = list(self.critic_hidden)
        out["bn_renorm"] = list(self.bn_renorm)
        for key in RANGE_FIELDS:
            out[key] = list(getattr(self, key))
        out["batch_norm"] = self.use_batch_norm
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrainConfig:
        """Inverse of :meth:`to_dict` (unknown keys are an error)."""
        data = dict(data)
        # files written before the field existed had batch norm after every hidden layer
        data.setdefault("bn_layout", "all")
        data.setdefault("bn_td", "replay")
        for key in ("hidden", "obs_scale", "critic_hidden", "bn_renorm", *RANGE_FIELDS):
            if key in data:
                data[key] = tuple(data[key])
        try:
            return cls(**data)
        except TypeError as exc:
            raise UserInputError(f"bad training configuration: {exc}") from None
