"""What both environments share: the config, the step's 5-tuple, observations and rendering."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sumo_acc.envs.config import EnvConfig
from sumo_acc.envs.observation import OBS_BOUND, Observer
from sumo_acc.envs.render import Frame, Window, draw
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, StepOutcome
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams

RENDER_MODES = ("human", "rgb_array")


def control_step(
    loop: ControlLoop, params: ACCParams, action: np.ndarray
) -> tuple[float, StepOutcome]:
    """Map the normalised action onto u [m/s^2] (clipped to [-1, 1] first) and step the loop.

    Raises:
        ValueError: the action is NaN (a diverged policy; never applied).
    """
    a = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
    if math.isnan(a):
        raise ValueError(f"action is NaN: {action!r}")
    a = -1.0 if a < -1.0 else (1.0 if a > 1.0 else a)
    u = params.action_to_u(a)
    return u, loop.step(u)


def step_tuple(
    out: StepOutcome, u: float, k: int, n_steps: int, clip: bool = True
) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
    """The 5-tuple after step ``k`` of ``n_steps``: reward = -cost, clipped to [-1, 0] by default.

    ``terminated`` only on a collision, ``truncated`` at the time limit; ``info`` carries the
    three cost terms, the unclipped cost and the applied u (plain Python floats).
    """
    row = out.row
    cost = row["cost"]
    if clip:
        reward = -1.0 if cost > 1.0 else (0.0 if cost < 0.0 else -cost)
    else:
        reward = -cost
    terminated = bool(out.events.collision)
    truncated = (not terminated) and k >= n_steps
    info: dict[str, Any] = {
        "c_e": row["c_e"],
        "c_u": row["c_u"],
        "c_j": row["c_j"],
        "cost": row["cost"],
        "u": u,
    }
    if terminated:
        info["collision"] = {"vehicles": list(out.events.vehicles), "detail": out.events.detail}
    return out.state.astype(np.float32), reward, terminated, truncated, info


class CarFollowingBase(gym.Env):
    """Shared shell: spaces, the reset-needed guard, observation variants and ``render``.

    Subclasses set ``self._loop`` and ``self.params`` and call :meth:`_setup` in ``__init__``,
    :meth:`_first` at the end of ``reset`` and :meth:`_after_step` at the end of ``step``.
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}
    _loop: ControlLoop
    params: ACCParams
    config: EnvConfig
    _title = ""

    def _setup(self, cfg: EnvConfig, params: ACCParams, render_mode: str | None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise UserInputError(
                f"render_mode must be one of {', '.join(RENDER_MODES)} or None, got {render_mode!r}"
            )
        self.config = cfg
        self.render_mode = render_mode
        self._observer = None if cfg.plain else Observer(cfg, params)
        self.observation_space = (
            spaces.Box(-OBS_BOUND, OBS_BOUND, dtype=np.float32)
            if self._observer is None
            else self._observer.space
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        fps = self.metadata["render_fps"]
        self._window = Window(self._title, fps) if render_mode == "human" else None
        self._clip = cfg.reward_clip
        # the default observation without a window: step() returns step_tuple's result as is
        self._fast = self._observer is None and render_mode != "human"
        self._needs_reset = True
        self._u: float | None = None
        self._reward: float | None = None
        self._k = 0

    def _check_can_step(self) -> None:
        if self._needs_reset:
            raise gym.error.ResetNeeded(
                "the episode has ended (terminated or truncated) or not started: call reset() "
                "before step()"
            )

    def _first(self, state: np.ndarray) -> np.ndarray:
        self._needs_reset = False
        self._k = 0
        self._u = self._reward = None
        if self.render_mode == "human":
            self.render()
        if self._observer is None:
            return state.astype(np.float32)
        observer = self._observer
        self._loop.restart_sensor(observer.sensor, self.np_random, observer.m)
        return observer.reset(self._observation())

    def _observation(self) -> Observation:
        obs = self._loop.observe()
        assert obs is not None  # the environments' sensor drops no sample
        return obs

    def _after_step(
        self, result: tuple[np.ndarray, float, bool, bool, dict[str, Any]], state: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Observation variant, reset-needed flag and human rendering (off the default path)."""
        obs, reward, terminated, truncated, info = result
        self._needs_reset = terminated or truncated
        self._u, self._reward = info["u"], reward
        if self._observer is not None:
            obs = self._observer.step(self._observation())
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    # -- rendering -------------------------------------------------------------------------------

    def _frame(self) -> Frame:
        loop, p = getattr(self, "_loop", None), self.params
        if loop is None or loop.lead is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        lead = loop.lead
        e, e_v, a = (float(v) for v in loop.state)
        return Frame(
            t=loop.k * p.dt,
            e=e,
            e_v=e_v,
            a=a,
            v_ego=loop.ego.v,
            gap=lead.gap,
            desired_gap=lead.gap - e,
            v_lead=lead.v,
            leader=lead.vehicle,
            u=self._u,
            reward=self._reward,
            u_min=p.u_min,
            u_max=p.u_max,
            title=self._title,
        )

    def render(self) -> np.ndarray | None:
        """The current step as an RGB array (``"rgb_array"``) or in a window (``"human"``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode at gym.make")
            return None
        rgb = draw(self._frame())
        if self._window is not None:
            self._window.show(rgb)
            return None
        return rgb

    def _close_window(self) -> None:
        if self._window is not None:
            self._window.close()
