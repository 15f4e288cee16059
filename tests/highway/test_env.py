"""sumo_acc/HighwayCarFollowing-v0: the gymnasium contract over real highway-env traffic."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sumo_acc  # noqa: F401  (registers the environments)
from sumo_acc.errors import UserInputError
from sumo_acc.highway.env import HighwayCarFollowingEnv
from sumo_acc.highway.scene import EGO_COLOR
from sumo_acc.model import cost_terms
from sumo_acc.params import ACCParams

SMALL = {"vehicles": 6, "density": 2.0}
ENV_ID = "sumo_acc/HighwayCarFollowing-v0"


@pytest.mark.parametrize("variant", [{}, {"obs_history": 2, "obs_lead": True}])
def test_check_env_passes(variant: dict[str, object]) -> None:
    env = gym.make(ENV_ID, config={**SMALL, **variant}, render_mode="rgb_array").unwrapped
    check_env(env)  # made by gym.make: the checker also tries the other render modes
    sb3_check_env(HighwayCarFollowingEnv(config={**SMALL, **variant}), warn=False)
    env.close()


def test_registered_with_the_episode_length() -> None:
    env = gym.make(ENV_ID, config=SMALL)
    assert env.spec is not None and env.spec.max_episode_steps == 200
    assert isinstance(env.unwrapped, HighwayCarFollowingEnv)
    assert env.unwrapped.params.n_steps == 200
    env.close()


def test_same_seed_same_episode_and_reward_is_minus_the_cost() -> None:
    runs = []
    for _ in range(2):
        env = HighwayCarFollowingEnv(config={**SMALL, "duration_s": 3.0, "reward_clip": False})
        obs, info = env.reset(seed=11)
        traj = [obs]
        for k in range(30):
            x = env._loop.state.copy()
            obs, reward, term, trunc, step_info = env.step(np.array([np.sin(k / 5)], np.float32))
            c = sum(cost_terms(x[0], step_info["u"], x[2], ACCParams()))
            assert reward == pytest.approx(-c, rel=1e-12)
            assert all(type(step_info[k]) is float for k in ("c_e", "c_u", "c_j", "cost", "u"))
            assert isinstance(step_info["leader"], str)
            traj.append(obs)
        assert trunc and not term
        runs.append((np.array(traj), info["highway_seed"]))
        with pytest.raises(gym.error.ResetNeeded):
            env.step(np.zeros(1, np.float32))
        env.close()
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1]


def test_rgb_array_is_highway_envs_picture_with_the_ego() -> None:
    env = gym.make(ENV_ID, config=SMALL, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.zeros(1, np.float32))
    img = env.render()
    assert isinstance(img, np.ndarray) and img.dtype == np.uint8 and img.shape[2] == 3
    ego_pixels = np.all(img == np.array(EGO_COLOR, np.uint8), axis=2).sum()
    assert ego_pixels > 50  # the ego's rectangle, drawn in its colour
    env.close()


def test_collision_terminates_with_the_vehicles() -> None:
    env = HighwayCarFollowingEnv(config={"vehicles": 0, "lead_model": "scripted"})
    env.reset(seed=0, options={"x0": [-20.0, -15.0, 0.0], "v0": 20.0})
    for _ in range(20):
        _obs, _r, term, _trunc, info = env.step(np.ones(1, np.float32))
        if term:
            break
    assert term and info["collision"]["vehicles"] == ["ego", "lead"]
    env.close()


def test_bad_config_and_options_are_one_line_errors() -> None:
    with pytest.raises(UserInputError, match=r"unknown config key\(s\) \['lane'\]"):
        HighwayCarFollowingEnv(config={"lane": 2})
    with pytest.raises(UserInputError, match="ego_lane must be an integer in \\[0, 1\\]"):
        HighwayCarFollowingEnv(config={"lanes": 2, "ego_lane": 2})
    env = HighwayCarFollowingEnv(config=SMALL)
    with pytest.raises(UserInputError, match="unknown reset option"):
        env.reset(options={"route": "x"})
    with pytest.raises(ValueError, match="NaN"):
        env.reset(seed=0)
        env.step(np.array([np.nan], np.float32))
    env.close()
