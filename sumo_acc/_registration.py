"""Gymnasium registration by string entry point (nothing is imported until ``gym.make``)."""

from __future__ import annotations

import gymnasium as gym

# All default to a 20 s episode: ACCParams().n_steps (the SUMO default route lasts 20 s too).
EPISODE_STEPS = 200

_ENVS = {
    "sumo_acc/CarFollowing-v0": "sumo_acc.envs.com_env:CarFollowingEnv",
    "sumo_acc/SumoCarFollowing-v0": "sumo_acc.envs.sumo_env:SumoCarFollowingEnv",
    "sumo_acc/HighwayCarFollowing-v0": "sumo_acc.highway.env:HighwayCarFollowingEnv",
}
# PettingZoo environments have no registry: the platoon's entry point, for discovery
PETTINGZOO_ENVS = {
    "sumo_acc/Platoon-v0": "sumo_acc.envs.platoon_env:PlatoonParallelEnv",
    "sumo_acc/SumoPlatoon-v0": "sumo_acc.envs.sumo_platoon_env:SumoPlatoonParallelEnv",
}


def register_envs() -> None:
    """Register the package's environments once (idempotent)."""
    for env_id, entry_point in _ENVS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, max_episode_steps=EPISODE_STEPS)
