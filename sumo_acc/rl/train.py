"""Train a car-following agent with stable-baselines3 by composition (docs/formulation.md 3).

:func:`build_model` makes SB3's own ``DDPG`` / ``TD3`` / ``SAC`` with the paper's settings;
:func:`train` runs it with SB3 tools only: ``Monitor`` (CSV of the undiscounted episode reward),
``DummyVecEnv``, ``NormalActionNoise``, the SB3 logger (CSV + TensorBoard), its progress bar, and
a :class:`ValidationCallback` that evaluates the deterministic policy on the fixed validation set
and keeps the best model. Output folder::

    best_model.zip     lowest mean validation cost so far (the agent to ship), and
                       best_model.npz beside it: its actor for loading without torch
    checkpoint.zip     latest model, + checkpoint_replay_buffer.pkl (resume / Ctrl-C)
                       and checkpoint_policy_avg.pt (the averaged actor, if any)
    eval.csv           steps, wall_s, val_cost (mean unclipped episode cost of the live actor),
                       val_cost_avg (the averaged actor, blank if off), best_val_cost
    train.monitor.csv  SB3 Monitor: per training episode reward r (undiscounted, clipped), length
    progress.csv       SB3 logger, also as TensorBoard events under tb/
    run.json           config, seed, steps, wall time, best validation cost, provenance
"""

from __future__ import annotations

import csv
import json
import math
import platform
import shlex
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3 import DDPG, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.noise import (
    ActionNoise,
    NormalActionNoise,
    OrnsteinUhlenbeckActionNoise,
)
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sumo_acc.controllers.drl import save_numpy_actor
from sumo_acc.envs.com_env import CarFollowingEnv
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.provenance import provenance
from sumo_acc.rl.config import TrainConfig
from sumo_acc.rl.evaluation import episode_costs, sb3_batch_policy, validation_states
from sumo_acc.rl.policies import BNTD3Policy, ScaledObs

TD3_FAMILY: dict[str, type[TD3]] = {"ddpg": DDPG, "td3": TD3}  # the BN/pinned policy's algorithms
ALGO_CLASSES: dict[str, type[TD3] | type[SAC]] = {**TD3_FAMILY, "sac": SAC}
BEST = "best_model.zip"
CHECKPOINT = "checkpoint.zip"
REPLAY = "checkpoint_replay_buffer.pkl"
AVG = "checkpoint_policy_avg.pt"
EVAL_CSV = "eval.csv"
RUN_JSON = "run.json"


def make_env(params: ACCParams, n_envs: int, out_dir: Path | None, seed: int) -> DummyVecEnv:
    """``n_envs`` lockstep training envs, the first one logged by SB3's ``Monitor``."""

    def factory(i: int):  # noqa: ANN202
        def make() -> Monitor:
            name = "train" if i == 0 else f"train{i}"
            filename = None if out_dir is None else str(out_dir / name)
            # a resumed run appends to its log; a new one writes the header
            fresh = filename is None or not Path(filename + ".monitor.csv").exists()
            return Monitor(CarFollowingEnv(params), filename=filename, override_existing=fresh)

        return make

    venv = DummyVecEnv([factory(i) for i in range(n_envs)])
    venv.seed(seed)
    return venv


def build_model(
    config: TrainConfig,
    env: DummyVecEnv,
    params: ACCParams | None = None,
    tensorboard_log: str | None = None,
    policy_overrides: dict[str, Any] | None = None,
) -> BaseAlgorithm:
    """SB3's algorithm with the configured hyper-parameters (paper defaults, section 3).

    ``policy_overrides`` are extra :class:`BNTD3Policy` arguments (ddpg/td3), e.g.
    ``objective_bn_eval=False`` for SB3's train-mode actor objective (docs/rl.md, "Batch
    normalisation"); they are not part of :class:`TrainConfig`.
    """
    params = params or ACCParams()
    policy_kwargs: dict[str, Any] = {
        "net_arch": list(config.hidden),
        "features_extractor_class": ScaledObs,
        "features_extractor_kwargs": {"scale": list(config.full_obs_scale)},
        # Fused Adam: the same update in one kernel per step (speed only).
        "optimizer_kwargs": {"fused": True} if config.fused_adam else {},
    }
    common: dict[str, Any] = {
        # SB3's own schedule; the actor follows it through ScaledAdam's fixed ratio
        "learning_rate": (
            LinearSchedule(config.critic_lr, 0.0, 1.0) if config.lr_decay else config.critic_lr
        ),
        "buffer_size": config.buffer_size,
        "learning_starts": config.learning_starts,
        "batch_size": config.batch_size,
        "tau": config.tau,
        "gamma": config.gamma,
        "train_freq": (config.train_freq, "step"),
        "gradient_steps": config.gradient_steps,
        "n_steps": config.n_step,
        "seed": config.seed,
        "device": "cpu",
        "verbose": 0,
        "tensorboard_log": tensorboard_log,
    }
    if config.algo == "sac":
        return SAC("MlpPolicy", env, policy_kwargs=policy_kwargs, **common)
    assert env.action_space.shape is not None  # a Box
    n_act = int(np.prod(env.action_space.shape))
    sigma = params.u_spread_to_action(config.noise_std)
    policy_kwargs.update(
        batch_norm=config.use_batch_norm,
        bn_layout=config.bn_layout,
        actor_lr_scale=config.actor_lr / config.critic_lr,
    )
    if config.pin_equilibrium:
        policy_kwargs["pin_action"] = params.u_to_action(0.0)
        policy_kwargs["dead_zone"] = config.dead_zone
    if config.reward_critic:
        policy_kwargs["reward_params"] = params
    policy_kwargs.update(policy_overrides or {})
    noise = exploration_noise(config, sigma, n_act, params.dt)
    algo = TD3_FAMILY[config.algo]  # SAC returned above
    return algo(BNTD3Policy, env, action_noise=noise, policy_kwargs=policy_kwargs, **common)


def save_agent(model: BaseAlgorithm, path: Path) -> None:
    """Save an agent as the DRL controller loads it: the SB3 zip and its torch-free npz actor."""
    model.save(path)
    save_numpy_actor(model.policy, path)


SNAPSHOTS = "snapshots"  # OUT/snapshots/: every validated actor when TrainConfig.snapshots


def save_snapshot(model: BaseAlgorithm, out_dir: Path, step: int, which: str) -> Path:
    """Keep the actor just validated as ``snapshots/<step>_<which>.zip`` (``live`` / ``avg``).

    For selection after the run (docs/rl.md, "Selection that predicts the grids"); the zip is
    an agent file like ``best_model.zip``, with its numpy actor beside it.
    """
    path = Path(out_dir) / SNAPSHOTS / f"{step:09d}_{which}.zip"
    path.parent.mkdir(exist_ok=True)
    save_agent(model, path)
    return path


def exploration_noise(
    config: TrainConfig, sigma: float, n_act: int, dt: float
) -> ActionNoise | None:
    """SB3 action noise with stationary std ``sigma`` [action units]; ``dt`` is the step [s].

    SB3's OU process is the AR(1) ``x+ = (1 - theta dt) x + sigma_ou sqrt(dt) N(0, 1)``, whose
    stationary variance is ``sigma_ou^2 dt / (1 - (1 - theta dt)^2)``; ``sigma_ou`` is chosen so
    that this equals ``sigma^2``, with ``theta = 1 / noise_corr_s``.
    """
    if sigma <= 0:
        return None
    mean = np.zeros(n_act)
    if config.noise_type == "ou":
        theta = 1.0 / config.noise_corr_s
        if theta * dt >= 1.0:
            raise UserInputError(
                f"noise_corr_s must exceed the control step {dt} s, got {config.noise_corr_s}"
            )
        sigma_ou = sigma * np.sqrt((1.0 - (1.0 - theta * dt) ** 2) / dt)
        return OrnsteinUhlenbeckActionNoise(mean, np.full(n_act, sigma_ou), theta=theta, dt=dt)
    return NormalActionNoise(mean=mean, sigma=np.full(n_act, sigma))


def load_algorithm(path: Path, algo: str, env: DummyVecEnv | None = None) -> BaseAlgorithm:
    """Load a saved model of the given algorithm on the CPU."""
    return ALGO_CLASSES[algo].load(str(path), env=env, device="cpu")


def row_cost(row: dict[str, str]) -> float:
    """The better of the live and the averaged actor's validation cost in an ``eval.csv`` row."""
    avg = row.get("val_cost_avg") or "inf"
    return min(float(row["val_cost"]), float(avg))


class ActorAverage:
    """Exponential moving average of an actor's parameters and float buffers (Polyak averaging).

    The live actor keeps training undisturbed; :meth:`swapped_in` puts the average into it for
    the duration of a validation or a save, then restores the live weights.
    """

    def __init__(self, actor: nn.Module, decay: float) -> None:
        self.decay = float(decay)
        buffers = [b for b in actor.buffers() if b.is_floating_point()]
        # detached views share the live storage: read each step, written only by swapped_in
        self._live = [t.detach() for t in [*actor.parameters(), *buffers]]
        self.avg = [t.clone() for t in self._live]

    @th.no_grad()
    def update(self, transitions: int = 1) -> None:
        """Blend in the live weights once per ``transitions`` collected."""
        th._foreach_lerp_(self.avg, self._live, 1.0 - self.decay**transitions)

    @contextmanager
    def swapped_in(self) -> Iterator[None]:
        """The averaged weights in the actor inside the block, the live ones after it."""
        with th.no_grad():
            saved = [t.clone() for t in self._live]
            for live, avg in zip(self._live, self.avg, strict=True):
                live.copy_(avg)
        try:
            yield
        finally:
            with th.no_grad():
                for live, keep in zip(self._live, saved, strict=True):
                    live.copy_(keep)

    def save(self, path: Path) -> None:
        """Write the averaged tensors (for resume)."""
        th.save(self.avg, path)

    def load(self, path: Path) -> None:
        """Read tensors written by :meth:`save` for the same architecture."""
        saved = th.load(path, map_location="cpu")
        if len(saved) != len(self.avg) or any(
            a.shape != b.shape for a, b in zip(saved, self.avg, strict=True)
        ):
            raise UserInputError(f"{path} does not match this actor's architecture")
        self.avg = [t.clone() for t in saved]


class ValidationCallback(BaseCallback):
    """Every ``eval_every`` transitions: validate, log, keep the best model, write a checkpoint."""

    def __init__(
        self,
        out_dir: Path,
        states: np.ndarray,
        eval_every: int,
        params: ACCParams,
        t_start: float,
        wall_before: float = 0.0,
        best: float = float("inf"),
        avg_decay: float = 0.0,
        snapshots: bool = False,
    ) -> None:
        super().__init__(verbose=0)
        self.avg_decay = avg_decay
        self.snapshots = snapshots
        self.average: ActorAverage | None = None
        self.out_dir = out_dir
        self.states = states
        self.eval_every = eval_every
        self.params = params
        self.t_start = t_start
        self.wall_before = wall_before
        self.best = best
        self.best_step = -1
        self._last = 0

    def _on_training_start(self) -> None:
        self._last = self.num_timesteps
        if self.avg_decay > 0 and self.average is None:
            self.average = ActorAverage(self.model.actor, self.avg_decay)  # type: ignore[attr-defined]
            if (self.out_dir / AVG).is_file():  # resumed run
                self.average.load(self.out_dir / AVG)

    def wall(self) -> float:
        """Training wall time so far, including earlier segments of a resumed run [s]."""
        return self.wall_before + time.perf_counter() - self.t_start

    def _cost(self) -> float:
        return float(np.mean(episode_costs(sb3_batch_policy(self.model), self.states, self.params)))

    def validate(self) -> float:
        """Evaluate now, append to ``eval.csv``, save the best model; return the mean cost.

        With an averaged actor both are validated and the better one is the candidate.
        """
        cost = self._cost()
        if self.snapshots:
            save_snapshot(self.model, self.out_dir, self.num_timesteps, "live")
        avg_cost = math.nan
        if self.average is not None:
            with self.average.swapped_in():
                avg_cost = self._cost()
                if self.snapshots:
                    save_snapshot(self.model, self.out_dir, self.num_timesteps, "avg")
                if avg_cost < min(cost, self.best):
                    self.best, self.best_step = avg_cost, self.num_timesteps
                    save_agent(self.model, self.out_dir / BEST)
        if cost < self.best:
            self.best, self.best_step = cost, self.num_timesteps
            save_agent(self.model, self.out_dir / BEST)
        path = self.out_dir / EVAL_CSV
        new = not path.exists()
        with path.open("a", newline="") as fh:
            writer = csv.writer(fh)
            if new:
                writer.writerow(["steps", "wall_s", "val_cost", "val_cost_avg", "best_val_cost"])
            writer.writerow(
                [
                    self.num_timesteps,
                    f"{self.wall():.2f}",
                    f"{cost:.6f}",
                    "" if math.isnan(avg_cost) else f"{avg_cost:.6f}",
                    f"{self.best:.6f}",
                ]
            )
        self.logger.record("eval/val_cost", cost)
        if not math.isnan(avg_cost):
            self.logger.record("eval/val_cost_avg", avg_cost)
        self.logger.record("eval/best_val_cost", self.best)
        return min(cost, avg_cost) if not math.isnan(avg_cost) else cost

    def checkpoint(self) -> None:
        """Save the model and its replay buffer so training can resume."""
        self.model.save(self.out_dir / CHECKPOINT)
        self.model.save_replay_buffer(self.out_dir / REPLAY)  # type: ignore[attr-defined]
        if self.average is not None:
            self.average.save(self.out_dir / AVG)

    def _on_step(self) -> bool:
        if self.average is not None:
            self.average.update(self.training_env.num_envs)
        if self.num_timesteps - self._last >= self.eval_every:
            self._last = self.num_timesteps
            self.validate()
            self.checkpoint()
        return True


@dataclass(frozen=True)
class TrainResult:
    """What a run produced."""

    out_dir: Path
    best_val_cost: float
    steps: int
    wall_s: float
    interrupted: bool


def _write_run(
    out_dir: Path,
    config: TrainConfig,
    cb: ValidationCallback,
    steps: int,
    interrupted: bool,
    val_states: np.ndarray,
    best_step: int,
) -> None:
    rows = []
    if (out_dir / EVAL_CSV).exists():
        with (out_dir / EVAL_CSV).open() as fh:
            rows = list(csv.DictReader(fh))
    record = {
        "config": config.to_dict(),
        "seed": config.seed,
        "steps": steps,
        "wall_s": cb.wall(),
        "steps_per_s": steps / max(cb.wall(), 1e-9),
        "best_val_cost": cb.best,
        "best_step": best_step,
        "evaluations": len(rows),
        "validation": {"n": len(val_states), "states": val_states.tolist()},
        "interrupted": interrupted,
        "torch_threads": th.get_num_threads(),
        "backend": "sb3",
        "command": run_command(),
        "machine": machine(),
        **provenance(),
    }
    (out_dir / RUN_JSON).write_text(json.dumps(record, indent=2))


def run_command() -> str:
    """The command line of this process as a shell line (``run.json``'s ``command``, issue 13)."""
    return shlex.join([Path(sys.argv[0]).name, *sys.argv[1:]])


def machine() -> dict[str, str]:
    """The platform a run computed on (``run.json``'s ``machine``).

    A seed reproduces a JAX run bit for bit on one machine and software stack only: another
    CPU or XLA version rounds differently and DDPG amplifies it (docs/rl.md, "Reproducibility").
    """
    cpu = ""
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        names = [ln for ln in cpuinfo.read_text().splitlines() if ln.startswith("model name")]
        cpu = names[0].split(":", 1)[1].strip() if names else ""
    return {"platform": platform.platform(), "cpu": cpu or platform.processor()}


def prepare_out_dir(
    config: TrainConfig, out_dir: Path, resume: bool, backend: str = "sb3"
) -> dict[str, Any]:
    """Check ``out_dir`` for a new or resumed run, write ``config.json``; return the old run.json.

    A resumed run must have the same configuration (but ``total_steps``) and backend.
    """
    prior: dict[str, Any] = {}
    if resume:
        if not (out_dir / CHECKPOINT).is_file():
            raise UserInputError(f"cannot resume: no {CHECKPOINT} in {out_dir}")
        prior = (
            json.loads((out_dir / RUN_JSON).read_text()) if (out_dir / RUN_JSON).is_file() else {}
        )
        saved = prior.get("config")
        same = saved is None or (
            TrainConfig.from_dict({**saved, "total_steps": config.total_steps}).to_dict()
            == config.to_dict()
        )
        if not same:
            raise UserInputError(
                f"cannot resume {out_dir}: its run.json has a different configuration"
            )
        if prior.get("backend", "sb3") != backend:
            raise UserInputError(
                f"cannot resume {out_dir} with --backend {backend}: it was trained with "
                f"--backend {prior.get('backend', 'sb3')}"
            )
    elif (out_dir / CHECKPOINT).exists() or (out_dir / EVAL_CSV).exists():
        raise UserInputError(f"{out_dir} already holds a training run; use --resume or a new --out")
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "config.json").write_text(json.dumps(config.to_dict(), indent=2))
    return prior


def _model(
    config: TrainConfig,
    env: Any,
    params: ACCParams,
    out_dir: Path,
    resume: bool,
    tensorboard: bool,
) -> Any:
    """The algorithm to train: built new, or loaded with its replay buffer to resume."""
    tb_dir = str(out_dir / "tb") if tensorboard else None
    if resume:
        model = load_algorithm(out_dir / CHECKPOINT, config.algo, env)
        model.load_replay_buffer(out_dir / REPLAY)  # type: ignore[attr-defined]
        model.tensorboard_log = tb_dir
    else:
        model = build_model(config, env, params, tensorboard_log=tb_dir)
    formats = ["csv"] + (["tensorboard"] if tensorboard else [])
    model.set_logger(configure(str(out_dir), formats))
    return model


def train(
    config: TrainConfig,
    out_dir: Path,
    resume: bool = False,
    progress_bar: bool = True,
    params: ACCParams | None = None,
    tensorboard: bool = True,
) -> TrainResult:
    """Train per ``config`` into ``out_dir``; Ctrl-C saves a checkpoint and returns.

    With ``resume`` the model and replay buffer in ``out_dir/checkpoint.zip`` are loaded and
    training continues to ``config.total_steps`` transitions in all.
    """
    params = params or ACCParams()
    out_dir = Path(out_dir)
    provenance()  # cached now: the revision the run started from
    th.set_num_threads(config.threads)
    prior = prepare_out_dir(config, out_dir, resume)

    env = make_env(params, config.n_envs, out_dir, config.seed)
    model = _model(config, env, params, out_dir, resume, tensorboard)

    states = validation_states(config.n_val)
    cb = ValidationCallback(
        out_dir,
        states,
        config.eval_every,
        params,
        time.perf_counter(),
        wall_before=float(prior.get("wall_s", 0.0)),
        best=float(prior.get("best_val_cost", float("inf"))),
        avg_decay=config.policy_avg,
        snapshots=config.snapshots,
    )
    best_step = int(prior.get("best_step", -1))
    remaining = config.total_steps - model.num_timesteps
    interrupted = False
    try:
        if remaining > 0:
            model.learn(
                remaining,
                callback=CallbackList([cb]),
                progress_bar=progress_bar,
                reset_num_timesteps=not resume,
                log_interval=10,
            )
    except KeyboardInterrupt:
        interrupted = True
    finally:
        cb.checkpoint()
        if not interrupted and cb.num_timesteps != cb._last:
            cb.validate()
        if cb.best_step >= 0:
            best_step = cb.best_step
        _write_run(out_dir, config, cb, int(model.num_timesteps), interrupted, states, best_step)
        env.close()
    return TrainResult(out_dir, cb.best, int(model.num_timesteps), cb.wall(), interrupted)
