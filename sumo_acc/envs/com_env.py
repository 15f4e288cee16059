"""``sumo_acc/CarFollowing-v0``: the COM car-following task of docs/formulation.md sections 1-3.

A thin shell over :class:`sumo_acc.loop.ControlLoop` with a plant from
:data:`sumo_acc.plants.PLANTS` (the COM by default) and a point lead. Configuration, observation
variants and rendering: ``docs/environments.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from sumo_acc.envs._common import CarFollowingBase, control_step, step_tuple
from sumo_acc.envs.config import ComEnvConfig, ComEpisode, LeadProfile
from sumo_acc.envs.observation import OBS_BOUND
from sumo_acc.loop import ControlLoop
from sumo_acc.params import ACCParams, StateRange, validate_state
from sumo_acc.plants import make_plant, plant_config
from sumo_acc.scene import PointLeadScene

__all__ = ["OBS_BOUND", "CarFollowingEnv"]


class CarFollowingEnv(CarFollowingBase):
    """Follow a lead vehicle at a constant time gap; the ego is the COM (optionally delayed).

    Observation (``float32``, shape (3,), by default; variants in ``docs/environments.md``
    section 3):

    ===== ========= ======== ==================================================
    index name      unit     meaning
    ===== ========= ======== ==================================================
    0     e         m        gap-keeping error gap - (d_0 + t_g v_ego)
    1     e_v       m/s      relative speed v_lead - v_ego
    2     a         m/s^2    ego acceleration
    ===== ========= ======== ==================================================

    Action: shape (1,) in [-1, 1], mapped linearly onto [u_min, u_max] = [-3, 2] m/s^2.
    Reward: minus the stage cost (docs/formulation.md section 2), clipped to [-1, 0] by default
    (``reward_clip``).
    Episodes: ``params.episode_s`` (20 s = 200 steps), then ``truncated``; ``terminated`` only on
    a collision, which the COM does not model unless ``detect_collisions`` is set. Stepping a
    finished episode raises ``gymnasium.error.ResetNeeded``.
    ``info`` holds the three cost terms ``c_e``, ``c_u``, ``c_j``, the unclipped ``cost`` and
    the applied ``u`` [m/s^2], all plain floats.

    ``config`` (:class:`~sumo_acc.envs.config.ComEnvConfig`, fixed for the environment's life);
    reset options (:class:`~sumo_acc.envs.config.ComEpisode`, for that episode only): ``x0``
    ([e, e_v, a]; default drawn uniformly from the config's ranges), ``v0`` (ego speed [m/s]),
    ``delay`` (actuation delay [s]) and ``lead_accel`` (lead acceleration, one value per step or
    a function of time).
    """

    _title = "sumo_acc/CarFollowing-v0"
    config: ComEnvConfig

    def __init__(
        self,
        params: ACCParams | None = None,
        config: Mapping[str, Any] | ComEnvConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__()
        self.params = params or ACCParams()
        cfg = ComEnvConfig.from_mapping(config)
        self._setup(cfg, self.params, render_mode)
        self.init_range: StateRange = cfg.init_range
        self._n_steps = self.params.n_steps
        self._loop_key: tuple[float | None, LeadProfile] = (cfg.delay, cfg.lead_accel)
        self._loop = self._make_loop(*self._loop_key)

    def _make_loop(self, delay: float | None, lead_accel: LeadProfile) -> ControlLoop:
        cfg = self.config
        scene = PointLeadScene(lead_accel, detect_collisions=cfg.detect_collisions)
        plant = make_plant(plant_config(cfg.plant, delay=delay), self.params)
        return ControlLoop(scene, plant, self.params)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; see the class docstring for ``options`` (this episode only)."""
        super().reset(seed=seed)
        ep = ComEpisode.from_mapping(options)
        cfg = self.config
        key = (
            cfg.delay if ep.delay is None else ep.delay,
            cfg.lead_accel if ep.lead_accel is None else ep.lead_accel,
        )
        if key != self._loop_key:
            self._loop_key = key
            self._loop = self._make_loop(*key)
        v0 = cfg.v0 if ep.v0 is None else ep.v0
        if ep.x0 is not None:
            x0 = validate_state(ep.x0, "reset option 'x0'")
        else:
            x0 = self.init_range.sample(self.np_random)
        state = self._loop.reset(x0, v0)
        info = {"x0": tuple(float(v) for v in x0), "v0": float(v0)}
        return self._first(state), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply the normalised action for one 0.1 s step."""
        if self._needs_reset:
            self._check_can_step()
        u, out = control_step(self._loop, self.params, action)
        self._k += 1
        result = step_tuple(out, u, self._k, self._n_steps, self._clip)
        if self._fast:  # the default observation: nothing else to do (keep the step lean)
            self._needs_reset = result[2] or result[3]
            self._u, self._reward = u, result[1]
            return result
        return self._after_step(result, out.state)

    def close(self) -> None:
        """Close the loop and any window."""
        self._loop.close()
        self._close_window()
