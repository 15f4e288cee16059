"""A PettingZoo ``ParallelEnv`` over the COM platoon: one agent per controlled car.

docs/platoons.md section 7. Agents ``car1`` ... ``carN`` follow a point lead (a scripted
:class:`~sumo_acc.platoon.disturbance.LeadDisturbance`, or a constant speed) in one lane,
each car i behind car i - 1, stepped by the N-vehicle loop (:class:`~sumo_acc.platoon.
PlatoonLoop`) with the one sensor stage. Each agent observes its own ACC state [e [m], e_v
[m/s], a [m/s^2]] (float32, the single-car environment's bounds) and, with ``v2v=True``, two
more entries: the predecessor's acceleration from its last V2V message [m/s^2] and that
message's age [s] (0 and ``V2V_NONE_AGE`` before one arrives). Action: shape (1,) in [-1, 1],
mapped onto [u_min, u_max] as ``sumo_acc/CarFollowing-v0`` does; reward: minus the car's stage
cost, clipped to [-1, 0]. Every agent ends together: ``truncated`` at the episode's end,
``terminated`` on a collision (a gap <= 0, any pair).

:class:`SharedPolicyVecEnv` turns the environment into a Stable-Baselines3 ``VecEnv`` with one
slot per agent, so that one policy is trained on every car's experience (parameter sharing).
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv
from stable_baselines3.common.vec_env import VecEnv

from sumo_acc.envs.observation import OBS_BOUND
from sumo_acc.model import cost_terms
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop
from sumo_acc.platoon.disturbance import LeadDisturbance
from sumo_acc.sensor import PERFECT, SensorConfig

DEFAULT_DISTURBANCE = LeadDisturbance()  # a 4 m/s dip over 6 s from t = 5 s
V2V_NONE_AGE = 10.0  # [s]: the age reported before any message has arrived
_V2V_BOUND = np.array([50.0, 1e3], dtype=np.float32)


class _Agent:
    """The controller slot of an agent: the loop needs one per car; actions come from outside."""

    name = "agent"

    def reset(self) -> None:
        """Nothing to forget."""

    def act(self, obs: Any) -> float:  # pragma: no cover - the environment never calls it
        raise RuntimeError("an agent's command comes from its action")

    def diagnostics(self) -> dict[str, Any]:
        """No diagnostics."""
        return {}


class PlatoonParallelEnv(ParallelEnv):
    """N COM cars behind a lead, one agent each (see the module docstring).

    ``n`` cars, initial speed ``v0`` [m/s] at equilibrium (x0 = 0 for every car),
    ``disturbance`` of the lead (None: constant speed), ``sensor`` (noise, V2V delay and loss;
    docs/observation.md), ``v2v`` adds the V2V entries to the observation.
    """

    metadata = {"name": "sumo_acc_platoon_v0", "render_modes": []}

    def __init__(
        self,
        n: int = 3,
        v0: float = 20.0,
        disturbance: LeadDisturbance | None = DEFAULT_DISTURBANCE,
        params: ACCParams | None = None,
        sensor: SensorConfig = PERFECT,
        v2v: bool = False,
    ) -> None:
        self.params = params or ACCParams()
        self.n, self.v0, self.v2v = int(n), float(v0), bool(v2v)
        self.disturbance = disturbance
        self.sensor = sensor
        self.possible_agents = [f"car{i}" for i in range(1, self.n + 1)]
        self.agents: list[str] = []
        self._loop: PlatoonLoop | None = None
        self._k = 0
        self.render_mode = None
        hi = np.concatenate([OBS_BOUND, _V2V_BOUND]) if self.v2v else OBS_BOUND
        self._obs_spaces = {
            a: gymnasium.spaces.Box(-hi, hi, dtype=np.float32) for a in self.possible_agents
        }
        self._act_spaces = {
            a: gymnasium.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
            for a in self.possible_agents
        }

    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        """The agent's observation space (3 entries, 5 with V2V); one object per agent."""
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> gymnasium.spaces.Box:
        """The normalised command in [-1, 1]; one object per agent."""
        return self._act_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start at equilibrium; ``seed`` seeds the sensor stage (noise, V2V losses)."""
        p, steps = self.params, self.params.n_steps
        lead = (
            None
            if self.disturbance is None
            else self.disturbance.accelerations(self.v0, p.dt, steps)
        )
        scene = ComPlatoonScene(self.n, lead, detect_collisions=True)
        agents = [_Agent() for _ in range(self.n)]
        plants = [COMPlant(p) for _ in range(self.n)]
        self._loop = PlatoonLoop(scene, agents, plants, p, self.sensor)
        self._loop.reset(np.zeros(3), self.v0, 0 if seed is None else int(seed))
        self._k = 0
        self.agents = list(self.possible_agents)
        return self._observations(), {a: {} for a in self.agents}

    def _observations(self) -> dict[str, np.ndarray]:
        assert self._loop is not None
        batch, _ = self._loop.observe()
        self._batch = batch
        z = batch.state
        if self.v2v:
            extra = np.array(
                [[0.0, V2V_NONE_AGE] if m is None else [m.a, batch.t - m.t] for m in batch.v2v]
            )
            z = np.hstack([z, extra])
        obs = np.asarray(z, dtype=np.float32)
        return {a: obs[i] for i, a in enumerate(self.possible_agents)}

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        """Apply every agent's action for one control step."""
        loop, p = self._loop, self.params
        if loop is None or not self.agents:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        raw = np.array([float(np.asarray(actions[a]).reshape(-1)[0]) for a in self.agents])
        if np.isnan(raw).any():
            raise ValueError(f"an action is NaN: {actions!r}")
        u = np.array([p.action_to_u(a) for a in np.clip(raw, -1.0, 1.0).tolist()])
        x = loop.state.copy()
        events = loop.step(u)
        self._k += 1
        costs = [sum(cost_terms(xi[0], ui, xi[2], p)) for xi, ui in zip(x, u.tolist(), strict=True)]
        obs = self._observations()
        done = bool(events.collision)
        trunc = (not done) and self._k >= p.n_steps
        ids = self.agents
        rewards = {a: -min(max(c, 0.0), 1.0) for a, c in zip(ids, costs, strict=True)}
        infos = {a: {"cost": c, "u": ui} for a, c, ui in zip(ids, costs, u.tolist(), strict=True)}
        terminations = dict.fromkeys(ids, done)
        truncations = dict.fromkeys(ids, trunc)
        if done or trunc:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def close(self) -> None:
        """Release the loop."""
        if self._loop is not None:
            self._loop.close()
            self._loop = None


class SharedPolicyVecEnv(VecEnv):
    """A :class:`PlatoonParallelEnv` as an SB3 ``VecEnv``: slot i is agent ``car{i+1}``.

    SB3 then trains one policy on all cars' transitions (parameter sharing, the
    SuperSuit-style conversion of a parallel environment with identical agents). Every agent
    ends together, so the wrapper resets the platoon when they do and, as SB3 expects, returns
    the first observations of the new episode with each slot's last one in
    ``infos[i]["terminal_observation"]``. ``seed`` seeds the next reset.
    """

    def __init__(self, env: PlatoonParallelEnv) -> None:
        self.env = env
        agent = env.possible_agents[0]
        super().__init__(env.n, env.observation_space(agent), env.action_space(agent))
        self._actions = np.zeros((env.n, 1), dtype=np.float32)
        self._seed: int | None = None

    def _stack(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        return np.stack([obs[a] for a in self.env.possible_agents])

    def reset(self) -> np.ndarray:
        """Reset the platoon; the observations of every slot, shape (N, obs)."""
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None
        return self._stack(obs)

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions of every slot, shape (N, 1)."""
        self._actions = np.asarray(actions, dtype=np.float32).reshape(self.env.n, 1)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """Step the platoon; on its end, reset it (SB3's auto-reset convention)."""
        ids = self.env.possible_agents
        obs, rew, term, trunc, info = self.env.step(dict(zip(ids, self._actions, strict=True)))
        stacked = self._stack(obs)
        dones = np.array([term[a] or trunc[a] for a in ids])
        infos = [dict(info[a]) for a in ids]
        if dones.all():
            for i, a in enumerate(ids):
                infos[i]["terminal_observation"] = stacked[i]
                infos[i]["TimeLimit.truncated"] = trunc[a] and not term[a]
            stacked = self.reset()
        return stacked, np.array([rew[a] for a in ids], dtype=np.float32), dones, infos

    def close(self) -> None:
        """Close the platoon."""
        self.env.close()

    def seed(self, seed: int | None = None) -> list[int | None]:
        """Seed the next reset."""
        self._seed = seed
        return [seed] * self.num_envs

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The platoon's attribute, once per slot."""
        return [getattr(self.env, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set the platoon's attribute (shared by every slot)."""
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kw: Any) -> list:
        """Call the platoon's method once, reported for every slot."""
        out = getattr(self.env, method_name)(*args, **kw)
        return [out] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """No gymnasium wrappers inside."""
        return [False] * len(self._indices(indices))

    def _indices(self, indices: Any) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        return [indices] if isinstance(indices, int) else list(indices)
