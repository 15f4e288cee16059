"""``sumo_acc/HighwayCarFollowing-v0``: car following in highway-env's traffic (docs/highway.md).

A thin shell over :class:`sumo_acc.loop.ControlLoop` with a
:class:`~sumo_acc.highway.scene.HighwayScene` and a plant from :data:`sumo_acc.plants.PLANTS`:
the same loop, state, cost and contract as ``sumo_acc/CarFollowing-v0`` and
``sumo_acc/SumoCarFollowing-v0`` (``docs/environments.md`` section 1); the picture is
highway-env's own renderer.
"""

from __future__ import annotations

import typing
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, Literal

import gymnasium as gym
import numpy as np

from sumo_acc.envs._common import RENDER_MODES, CarFollowingBase, control_step, step_tuple
from sumo_acc.envs.config import EnvConfig, _Checked
from sumo_acc.errors import UserInputError
from sumo_acc.highway.config import HighwayScenario
from sumo_acc.highway.runner import highway_params
from sumo_acc.highway.scene import HighwayScene
from sumo_acc.loop import ControlLoop
from sumo_acc.params import ACCParams, validate_state
from sumo_acc.plants import make_plant, plant_config

SEED_BOUND = 2**31 - 1  # highway-env seeds numpy's generator; kept in SUMO's range for symmetry


@dataclass(frozen=True)
class HighwayEnvConfig(EnvConfig):
    """``sumo_acc/HighwayCarFollowing-v0``: the shared keys plus the scene's (docs/highway.md).

    The scene keys are :class:`~sumo_acc.highway.config.HighwayScenario`'s, same names and
    units; ``v0`` [m/s] is the ego's initial speed (None = 20 m/s, or a lead cycle's first speed
    minus e_v0).
    """

    lanes: int = 3  # [-]
    ego_lane: int = 1  # [-]
    vehicles: int = 20  # [-]
    density: float = 1.0  # [-]
    duration_s: float | None = None  # [s]
    lead_model: Literal["scripted", "idm"] | None = None
    lead_accel: float | tuple[float, ...] | None = None  # [m/s^2]
    lead_cycle: str | None = None
    speed_limit: float = 30.0  # [m/s]
    sensor_range: float = 250.0  # [m]
    simulation_frequency: int = 10  # [Hz]
    v0: float | None = None  # [m/s]

    def _check(self) -> None:
        super()._check()
        self.scenario()  # the scene's own checks, one line each

    def scenario(self) -> HighwayScenario:
        """The scene settings as a :class:`HighwayScenario`."""
        names = {f.name for f in fields(HighwayScenario)}
        return HighwayScenario(**{k: getattr(self, k) for k in names})


@dataclass(frozen=True)
class HighwayEpisode(_Checked):
    """Reset options of ``sumo_acc/HighwayCarFollowing-v0``, one episode (None = the config's)."""

    _what: typing.ClassVar[str] = "reset option"

    x0: tuple[float, float, float] | None = None  # [e m, e_v m/s, a m/s^2]
    v0: float | None = None  # [m/s]
    delay: float | None = None  # [s]

    def _check(self) -> None:
        if self.delay is not None and self.delay < 0:
            self._fail("delay", "None or a number of seconds >= 0", self.delay)


class HighwayCarFollowingEnv(CarFollowingBase):
    """Follow whatever vehicle leads the ego in highway-env's IDM/MOBIL traffic.

    Observation, action and reward as ``sumo_acc/CarFollowing-v0`` (``docs/environments.md``):
    [e, e_v, a] by default, action in [-1, 1] onto [u_min, u_max], reward minus the stage cost
    clipped to [-1, 0]. The leader is the nearest vehicle ahead in the ego's lane within the
    sensor range (a lane change of the lead or a cut-in changes it; ``info["leader"]``).
    Episodes: the scenario's length (20 s by default), then ``truncated``; ``terminated`` on a
    collision of the ego in highway-env (``info["collision"]``). ``reset(seed=...)`` seeds the
    initial state and highway-env's traffic (``info["highway_seed"]``). Rendering:
    highway-env's viewer, ``rgb_array`` (works headless) or ``human`` (a window).
    """

    _title = "sumo_acc/HighwayCarFollowing-v0"
    config: HighwayEnvConfig

    def __init__(
        self,
        params: ACCParams | None = None,
        config: Mapping[str, Any] | HighwayEnvConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__()
        cfg = HighwayEnvConfig.from_mapping(config)
        self._setup(cfg, params or ACCParams(), None)  # highway-env draws, not envs.render
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise UserInputError(
                f"render_mode must be one of {', '.join(RENDER_MODES)} or None, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.scenario = cfg.scenario()
        self.params = highway_params(self.scenario, params)
        self._scene = HighwayScene(self.scenario, render_mode=render_mode)
        self._delay_key: tuple[float | None] | None = None
        self._n_steps = self.params.n_steps

    def _set_plant(self, delay: float | None) -> None:
        if self._delay_key != (delay,):
            plant = make_plant(plant_config(self.config.plant, delay=delay), self.params)
            self._loop = ControlLoop(self._scene, plant, self.params)
            self._delay_key = (delay,)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; ``options``: ``x0``, ``v0``, ``delay`` (this episode only)."""
        super().reset(seed=seed)
        ep = HighwayEpisode.from_mapping(options)
        cfg = self.config
        self._set_plant(cfg.delay if ep.delay is None else ep.delay)
        if ep.x0 is not None:
            x0 = validate_state(ep.x0, "reset option 'x0'")
        else:
            x0 = self.init_range_sample()
        state3 = (float(x0[0]), float(x0[1]), float(x0[2]))
        v0 = ep.v0 if ep.v0 is not None else cfg.v0
        v0 = self.scenario.initial_speed(self.params, state3) if v0 is None else float(v0)
        self._scene.seed = int(self.np_random.integers(SEED_BOUND))
        state = self._loop.reset(x0, v0)
        info = {
            "x0": state3,
            "v0": float(v0),
            "leader": self._scene.observe().vehicle,
            "highway_seed": self._scene.seed,
        }
        return self._first(state), info

    def init_range_sample(self) -> np.ndarray:
        """An initial state drawn uniformly from the config's ranges."""
        return self.config.init_range.sample(self.np_random)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply the normalised action for one 0.1 s step."""
        if self._needs_reset:
            self._check_can_step()
        u, out = control_step(self._loop, self.params, action)
        self._k += 1
        result = step_tuple(out, u, self._k, self._n_steps, self._clip)
        result[4]["leader"] = self._scene.observe().vehicle
        return self._after_step(result, out.state)

    def render(self) -> np.ndarray | None:
        """highway-env's view of the road around the ego (``rgb_array``: H x W x 3 uint8)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode at gym.make")
            return None
        if self._needs_reset and self._scene.world is None:
            raise gym.error.ResetNeeded("call reset() before render()")
        return self._scene.render()

    def close(self) -> None:
        """Close highway-env's viewer."""
        self._scene.close()
