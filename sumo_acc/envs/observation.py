"""The observation variants of both environments (``docs/environments.md`` section 3).

Per control step the features are the ACC state [e, e_v, a] as the loop's sensor stage measures
it (with Gaussian noise on e and e_v when configured; docs/observation.md), optionally followed
by the leader's speed (measured) and acceleration. The observation
stacks the last ``obs_history`` of those (oldest first), then the last ``obs_commands`` commands
u sent (oldest first). Before the first step the history repeats the initial observation and the
commands equal the initial acceleration a0 (the plants' steady-state assumption). With
``obs_normalise`` every entry is divided by its scale (:data:`SPEED_SCALE` and the values of
:func:`feature_scales`).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from sumo_acc.envs.config import EnvConfig
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.sensor import SensorConfig

# Generous physical bounds [m, m/s, m/s^2]: no car-following state gets near them.
OBS_BOUND = np.array([1e4, 100.0, 50.0], dtype=np.float32)
LEAD_BOUND = np.array([100.0, 50.0])  # leader speed [m/s], acceleration [m/s^2]
COMMAND_BOUND = 50.0  # [m/s^2]
SPEED_SCALE = 40.0  # leader-speed scale [m/s]: the shipped vehicle types' maxSpeed


def feature_scales(params: ACCParams, lead: bool) -> np.ndarray:
    """Scales of one step's features: e_nmax [m], e_nmax / t_g [m/s], max |u| [m/s^2] (...).

    With ``lead`` also the leader's speed (:data:`SPEED_SCALE`) and acceleration (max |u|).
    """
    a_scale = max(params.u_max, -params.u_min)
    base = [params.e_nmax, params.e_nmax / params.t_g, a_scale]
    return np.array(base + ([SPEED_SCALE, a_scale] if lead else []))


class Observer:
    """Builds the configured observation from the loop's :class:`Observation` each step.

    The noise is the loop's sensor stage's (:attr:`sensor`, docs/observation.md section 2),
    drawn from the environment's generator; the commands are the observation's.
    """

    def __init__(self, cfg: EnvConfig, params: ACCParams) -> None:
        self.k, self.m, self.lead = cfg.obs_history, cfg.obs_commands, cfg.obs_lead
        self.n_feat = 5 if self.lead else 3
        bound_feat = np.concatenate([OBS_BOUND, LEAD_BOUND if self.lead else []])
        bound = np.concatenate([np.tile(bound_feat, self.k), np.full(self.m, COMMAND_BOUND)])
        if cfg.obs_normalise:
            scale_feat = feature_scales(params, self.lead)
            self.scale = np.concatenate(
                [np.tile(scale_feat, self.k), np.full(self.m, scale_feat[2])]
            )
        else:
            self.scale = np.ones(bound.size)
        hi = (bound / self.scale).astype(np.float32)
        self.space = spaces.Box(-hi, hi, dtype=np.float32)
        self.sensor = SensorConfig(noise_gap=cfg.noise_e, noise_rel_speed=cfg.noise_e_v)
        self._hist = np.zeros((self.k, self.n_feat))

    def _features(self, obs: Observation) -> np.ndarray:
        f = np.empty(self.n_feat)
        f[:3] = obs.state
        if self.lead:
            f[3], f[4] = obs.v_lead, obs.a_lead
        return f

    def _pack(self, commands: np.ndarray) -> np.ndarray:
        obs = np.concatenate([self._hist.reshape(-1), commands]) / self.scale
        return obs.astype(np.float32)

    def reset(self, obs: Observation) -> np.ndarray:
        """The first observation of an episode."""
        self._hist[:] = self._features(obs)
        return self._pack(obs.commands)

    def step(self, obs: Observation) -> np.ndarray:
        """The observation after a step."""
        self._hist[:-1] = self._hist[1:]
        self._hist[-1] = self._features(obs)
        return self._pack(obs.commands)
