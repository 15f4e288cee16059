"""Deep RL for the ACC task with stable-baselines3 (PAPER.md section 3).

``sumo-acc train`` builds SB3's own DDPG (or TD3/SAC) by composition (:func:`build_model`):

* **Paper settings are the defaults** (:class:`TrainConfig`): 2x64 ReLU actor and critic,
  tau 0.001, gamma 0.99, actor lr 1e-4 and critic lr 1e-3 (SB3 has one ``learning_rate``; the
  actor gets its own through :class:`ScaledAdam`, a fixed ratio to SB3's rate), replay 500k,
  batch 64, Gaussian noise std 0.02 m/s^2 on u (0.008 on the [-1, 1] action), batch norm between
  hidden layers (``--no-batch-norm`` to switch off), 1M steps.
* **Observation scaling** [e/15 m, e_v/5 m/s, a/3 m/s^2] inside the policy (:class:`ScaledObs`),
  so saved agents take raw ACC states.
* **Model selection** on a fixed validation set of 20 initial states drawn from the training
  ranges (:func:`validation_states`), never the test grids; the best model is kept.
* **Speed settings that do not change the update rule** (measured by
  ``benchmarks/train_speed.py``): one torch thread (``threads=1``; more threads are slower for
  these tiny nets and fight other processes), fused Adam, and optionally ``train_freq`` /
  ``n_envs`` (same one-gradient-step-per-transition ratio).
* **Settings that do change learning**, used for the shipped agent because they learned far
  more per CPU second here (see ``agents/ddpg_com.json`` for the exact configuration and the
  README for the command): no batch norm (with BN the DDPG runs here diverged: validation cost
  45 -> 466 between 20k and 70k steps, while the same run without BN reached 9.0 at 30k), one
  gradient step with a batch of 256 per 4 transitions (about 3x the transitions per CPU second
  of the 1:1 ratio), tau 0.005, actor lr 3e-4, and a linear decay of both learning rates to 0
  (``--lr-decay``, SB3's schedule).
"""

from sumo_acc.rl.config import ALGOS, TrainConfig
from sumo_acc.rl.evaluation import episode_costs, validation_states
from sumo_acc.rl.policies import BNTD3Policy, ScaledAdam, ScaledObs
from sumo_acc.rl.train import TrainResult, build_model, train

__all__ = [
    "ALGOS",
    "BNTD3Policy",
    "ScaledAdam",
    "ScaledObs",
    "TrainConfig",
    "TrainResult",
    "build_model",
    "episode_costs",
    "train",
    "validation_states",
]
