"""``sumo_acc/SumoCarFollowing-v0``: car following in a SUMO scenario (a route file).

A thin shell over :class:`sumo_acc.loop.ControlLoop` with a :class:`~sumo_acc.traffic.SumoScene`
and a plant from :data:`sumo_acc.plants.PLANTS`: the same loop, state and cost as every other run.
SUMO runs through libsumo, or through traci (one SUMO process per environment) when the process
already runs a libsumo simulation (config ``sumo_backend``, ``docs/traffic.md`` "Backends"): so
several environments step in one process (gymnasium's sync vector env, SB3's ``DummyVecEnv`` and
``EvalCallback``) with the same results; ``SubprocVecEnv`` keeps libsumo in every worker.
Configuration, observation variants and rendering: ``docs/environments.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.envs._common import CarFollowingBase, control_step, step_tuple
from sumo_acc.envs.config import SumoEnvConfig, SumoEpisode
from sumo_acc.envs.render import Frame
from sumo_acc.loop import ControlLoop
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import make_plant, plant_config
from sumo_acc.traffic.runner import initial_speed, scenario_params
from sumo_acc.traffic.scenario import EGO_ID, Scenario, load_scenario
from sumo_acc.traffic.scene import SumoScene
from sumo_acc.traffic.session import SumoSession

SEED_BOUND = 2**31 - 1  # SUMO's --seed is a signed 32-bit integer
VIEW_AHEAD, VIEW_BEHIND = 300.0, 30.0  # other vehicles drawn within this window [m]


class SumoCarFollowingEnv(CarFollowingBase):
    """Follow whatever vehicle leads the ego in a SUMO scenario; the ego is the chosen plant.

    Observation (``float32``, shape (3,), by default), as in ``sumo_acc/CarFollowing-v0``
    (variants in ``docs/environments.md`` section 3):

    ===== ========= ======== ==================================================
    index name      unit     meaning
    ===== ========= ======== ==================================================
    0     e         m        gap-keeping error gap - (d_0 + t_g v_ego)
    1     e_v       m/s      relative speed v_leader - v_ego
    2     a         m/s^2    ego acceleration
    ===== ========= ======== ==================================================

    The leader is SUMO's leader of the ego within the sensor range (a cut-in changes it); with
    none in range, a virtual leader at the sensor range (see ``sumo_acc.traffic.scene``).
    Action: shape (1,) in [-1, 1], mapped linearly onto [u_min, u_max] = [-3, 2] m/s^2.
    Reward: minus the stage cost (docs/formulation.md section 2), clipped to [-1, 0] by default
    (``reward_clip``).
    Episodes: the scenario's length (20 s, or the lead's drive cycle), then ``truncated``; the
    registration's ``max_episode_steps`` (200) is the default route's, so for a longer route pass
    ``gym.make(..., max_episode_steps=-1)`` (no TimeLimit) or the route's number of steps;
    ``terminated`` on a collision in SUMO (``info["collision"]`` says which vehicles). Stepping
    a finished episode raises ``gymnasium.error.ResetNeeded``.
    ``info`` holds ``c_e``, ``c_u``, ``c_j``, the unclipped ``cost``, the applied ``u``
    [m/s^2] (plain floats) and the ``leader`` id.

    SUMO's random number seed (``--seed``: random flows, departures, driver imperfection) is
    drawn from the environment's ``np_random`` at every reset, so ``reset(seed=...)`` fixes the
    traffic too. ``config``: :class:`~sumo_acc.envs.config.SumoEnvConfig`; reset options
    (:class:`~sumo_acc.envs.config.SumoEpisode`, that episode only): ``x0``, ``v0``, ``delay``
    and ``route``.
    """

    _title = "sumo_acc/SumoCarFollowing-v0"
    config: SumoEnvConfig

    def __init__(
        self,
        params: ACCParams | None = None,
        config: Mapping[str, Any] | SumoEnvConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__()
        self._base_params = params or ACCParams()
        cfg = SumoEnvConfig.from_mapping(config)
        self._setup(cfg, self._base_params, render_mode)
        self.init_range = None if cfg.x0_from_route else cfg.init_range
        self._session = SumoSession(cfg.sumo_backend)
        self._plant_key: tuple[Path | None, float | None] = (None, None)
        self._route: Path | None = None
        self._set_route(cfg.route)

    def _set_route(self, route: Path) -> None:
        self._route = route
        self.scenario: Scenario = load_scenario(route)
        self.params = scenario_params(self.scenario, self._base_params)
        self._scene = SumoScene(
            self.scenario, session=self._session, sumo_options=dict(self.config.sumo_options)
        )
        self._plant_key = (None, None)

    def _set_plant(self, delay: float | None) -> None:
        key = (self._route, delay)
        if key != self._plant_key:
            plant = make_plant(plant_config(self.config.plant, delay=delay), self.params)
            self._loop = ControlLoop(self._scene, plant, self.params)
            self._plant_key = key

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; see the class docstring for ``options`` (this episode only)."""
        super().reset(seed=seed)
        ep = SumoEpisode.from_mapping(options)
        cfg = self.config
        route = cfg.route if ep.route is None else ep.route
        if route != self._route:
            self._set_route(route)
        self._set_plant(cfg.delay if ep.delay is None else ep.delay)
        if ep.x0 is not None:
            x0 = validate_state(ep.x0, "reset option 'x0'")
        elif self.init_range is not None:
            x0 = self.init_range.sample(self.np_random)
        else:
            x0 = validate_state(self.scenario.x0)
        v0 = initial_speed(self.scenario, x0, cfg.v0 if ep.v0 is None else ep.v0)
        self._scene.seed = int(self.np_random.integers(SEED_BOUND))
        self._n_steps = self.scenario.n_steps(self.params.dt)
        state = self._loop.reset(x0, v0)
        info = {
            "x0": tuple(float(v) for v in x0),
            "v0": float(v0),
            "leader": self._scene.observe().vehicle,
            "sumo_seed": self._scene.seed,
        }
        return self._first(state), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply the normalised action for one 0.1 s step."""
        if self._needs_reset:
            self._check_can_step()
        u, out = control_step(self._loop, self.params, action)
        self._k += 1
        result = step_tuple(out, u, self._k, self._n_steps, self._clip)
        result[4]["leader"] = self._scene.observe().vehicle
        return self._after_step(result, out.state)

    def _frame(self) -> Frame:
        frame = super()._frame()
        sc = self.scenario
        return replace(
            frame,
            ego_length=sc.ego.vtype.length,
            lead_length=self._leader_length(frame.leader),
            others=self._others(frame.leader),
        )

    def _leader_length(self, vid: str) -> float:
        if not vid:
            return self.scenario.lead.vtype.length
        return float(self._ls().vehicle.getLength(vid))

    def _ls(self) -> Any:
        return self._scene.handle

    def _others(self, leader: str) -> tuple[tuple[float, int, float], ...]:
        """Vehicles near the ego other than its leader: (front position, lane offset, length)."""
        vehicle = self._ls().vehicle
        # the plant's position: SUMO's lags behind a moveTo (reset) until its next step
        s_ego, lane_ego = self._loop.ego.s, self.scenario.lane
        out = []
        for vid in vehicle.getIDList():
            if vid in (EGO_ID, leader):
                continue
            x = vehicle.getLanePosition(vid) - s_ego
            if -VIEW_BEHIND <= x <= VIEW_AHEAD:
                out.append((x, vehicle.getLaneIndex(vid) - lane_ego, vehicle.getLength(vid)))
        return tuple(out)

    def close(self) -> None:
        """End the SUMO simulation and close any window."""
        self._session.close()
        self._close_window()
