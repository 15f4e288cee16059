"""Gymnasium registration by string entry point (nothing is imported until ``gym.make``).

``import sumo_acc`` registers the environments without importing gymnasium itself (with numpy,
most of a command's start-up; docs/cli.md, "Start-up"): if gymnasium is loaded already they
are registered at once, else when it is first imported, by a one-shot import hook
(docs/environments.md, "Registration"). Either way, and in either import order,
``import sumo_acc; gymnasium.make("sumo_acc/CarFollowing-v0")`` works.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    import importlib.abc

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
    """Register the package's environments once (idempotent; imports gymnasium)."""
    import gymnasium as gym

    for env_id, entry_point in _ENVS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, max_episode_steps=EPISODE_STEPS)


# Duck-typed finder and loader: importing importlib.abc would add to the start-up it saves.
class _RegisteringLoader:
    """gymnasium's own loader, then :func:`register_envs` once the package has executed."""

    def __init__(self, loader: Any) -> None:
        self._loader = loader

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType | None:
        module: ModuleType | None = self._loader.create_module(spec)
        return module

    def exec_module(self, module: ModuleType) -> None:
        # The module keeps its real loader: importlib.resources and pkgutil read it later.
        module.__loader__ = self._loader
        if module.__spec__ is not None:
            module.__spec__.loader = self._loader
        self._loader.exec_module(module)
        register_envs()


class _GymnasiumHook:
    """Finds nothing itself: wraps the loader of the first ``import gymnasium``, then leaves."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != "gymnasium":
            return None
        _remove_hook()
        spec = importlib.util.find_spec("gymnasium")
        if spec is not None and spec.loader is not None:
            spec.loader = cast("importlib.abc.Loader", _RegisteringLoader(spec.loader))
        return spec


def _remove_hook() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _GymnasiumHook)]


def register_on_gymnasium_import() -> None:
    """Register now if gymnasium is loaded, else when it is first imported (idempotent)."""
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _GymnasiumHook) for f in sys.meta_path):
        sys.meta_path.insert(0, _GymnasiumHook())
