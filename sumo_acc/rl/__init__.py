"""Deep RL for the ACC task with stable-baselines3 (PAPER.md section 3)."""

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
