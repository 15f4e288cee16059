"""highway-env as a second traffic backend behind the Scene protocol (docs/highway.md).

:class:`~sumo_acc.highway.config.HighwayScenario` is plain (no highway-env import); the scene,
the episode runner and the environment import highway-env (and pygame) when first used.
"""

from __future__ import annotations

from sumo_acc._lazy import lazy_attributes
from sumo_acc.highway.config import HighwayScenario

_LAZY = {
    "HighwayScene": "sumo_acc.highway.scene",
    "highway_episode": "sumo_acc.highway.runner",
    "HighwayCarFollowingEnv": "sumo_acc.highway.env",
}

__getattr__ = lazy_attributes(__name__, _LAZY)

__all__ = ["HighwayCarFollowingEnv", "HighwayScenario", "HighwayScene", "highway_episode"]
