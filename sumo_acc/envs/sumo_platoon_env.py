"""A PettingZoo ``ParallelEnv`` over the SUMO platoon of a route file: one agent per controlled car.

docs/platoons.md section 7.1. The agents are the route file's controlled vehicles (``ego``
first, then front to back; ``routes/README.md``, "Platoons"), driven by the N-vehicle loop in
SUMO (:class:`~sumo_acc.traffic.platoon.SumoPlatoonScene`): each car's plant is its ``plant``
params' (default the COM), its leader is whatever SUMO reports ahead, so human drivers changing
lanes into the platoon (``routes/mixed5.rou.xml``) become leaders. Observations, actions and
rewards are those of the COM platoon environment (:class:`~sumo_acc.envs.platoon_env.
PlatoonParallelEnv`): the own ACC state, with ``v2v=True`` the predecessor's last V2V
acceleration and its age (a human leader sends nothing: age ``V2V_NONE_AGE``). The episode is
the route file's ``duration``; a collision of a controlled car terminates every agent. SUMO's
seed is the reset's seed. One SUMO session serves every episode of the environment (reloaded
at each reset); ``backend="traci"`` lets several environments live in one process.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.envs.platoon_env import PlatoonParallelEnv, _Agent
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.platoon import PlatoonLoop
from sumo_acc.sensor import PERFECT, SensorConfig
from sumo_acc.traffic.platoon import SumoPlatoonScene, load_platoon, route_plants
from sumo_acc.traffic.runner import initial_speed, scenario_params
from sumo_acc.traffic.session import SumoSession


class _KeepOpen(SumoSession):
    """The environment's session: the loop's close at a new reset leaves SUMO running."""

    def close(self) -> None:
        """Kept open; :meth:`shutdown` ends it."""

    def shutdown(self) -> None:
        """End the simulation."""
        super().close()


class SumoPlatoonParallelEnv(PlatoonParallelEnv):
    """The controlled cars of ``route`` in SUMO, one agent each (see the module docstring)."""

    metadata = {"name": "sumo_acc_sumo_platoon_v0", "render_modes": []}

    def __init__(
        self,
        route: str | Path = "routes/platoon5.rou.xml",
        params: ACCParams | None = None,
        sensor: SensorConfig = PERFECT,
        v2v: bool = False,
        backend: str = "auto",
    ) -> None:
        self.platoon = load_platoon(route)
        sc = self.platoon.scenario
        p = scenario_params(sc, params)
        super().__init__(len(self.platoon.vehicles), sc.v0, None, p, sensor, v2v)
        self.possible_agents = list(self.platoon.vehicles)
        self._obs_spaces = dict(zip(self.possible_agents, self._obs_spaces.values(), strict=True))
        self._act_spaces = dict(zip(self.possible_agents, self._act_spaces.values(), strict=True))
        self._session = _KeepOpen(backend)
        self.scene: SumoPlatoonScene | None = None

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Load SUMO with ``seed`` (default 0), the cars at the route file's initial states."""
        p, platoon = self.params, self.platoon
        s = 0 if seed is None else int(seed)
        self.scene = SumoPlatoonScene(platoon, seed=s, session=self._session)
        agents = [_Agent() for _ in platoon.vehicles]
        plants = route_plants(platoon, COMConfig(), p)
        self._loop = PlatoonLoop(self.scene, agents, plants, p, self.sensor)
        self._loop.reset(platoon.x0, initial_speed(platoon.scenario, platoon.x0[0]), s)
        self._k = 0
        self.agents = list(self.possible_agents)
        return self._observations(), {a: {} for a in self.agents}

    def close(self) -> None:
        """End SUMO."""
        self._loop = None
        self._session.shutdown()
