"""Several ``sumo_acc/SumoCarFollowing-v0`` in one process: libsumo for one, traci for the rest."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

import sumo_acc  # noqa: F401  (registers the environments)
from sumo_acc.envs.sumo_env import SumoCarFollowingEnv
from sumo_acc.errors import UserInputError
from sumo_acc.paths import project_root

CUTIN = {"route": project_root() / "routes" / "cutin.rou.xml"}


def _backend(env: gym.Env) -> str:
    return env.unwrapped._session.backend


def test_two_envs_step_alike_on_libsumo_and_traci() -> None:
    """Same seed, same actions: the same observations, rewards and infos on both backends."""
    a, b = SumoCarFollowingEnv(config=CUTIN), SumoCarFollowingEnv(config=CUTIN)
    try:
        obs_a, info_a = a.reset(seed=4)
        obs_b, info_b = b.reset(seed=4)
        assert (_backend(a), _backend(b)) == ("libsumo", "traci")
        assert info_a == info_b
        np.testing.assert_array_equal(obs_a, obs_b)
        actions = np.random.default_rng(0).uniform(-1, 1, size=(200, 1)).astype(np.float32)
        for action in actions:
            out_a, out_b = a.step(action), b.step(action)
            np.testing.assert_allclose(out_b[0], out_a[0], rtol=1e-9, atol=1e-9)
            assert out_a[1:4] == pytest.approx(out_b[1:4], rel=1e-9)
            assert out_a[4].keys() == out_b[4].keys()
            if out_a[2] or out_a[3]:
                break
    finally:
        a.close()
        b.close()


@pytest.mark.filterwarnings("ignore:.*not having a spec")
def test_check_env_passes_on_the_traci_env_beside_a_libsumo_one() -> None:
    first = SumoCarFollowingEnv()
    first.reset(seed=0)
    second = SumoCarFollowingEnv(config={"sumo_backend": "traci"}, render_mode="rgb_array")
    try:
        check_env(second)
        sb3_check_env(second, warn=False)
        assert (_backend(first), _backend(second)) == ("libsumo", "traci")
    finally:
        second.close()
        first.close()


def test_gymnasium_sync_vector_env_and_dummy_vec_env() -> None:
    venv = gym.make_vec("sumo_acc/SumoCarFollowing-v0", num_envs=2, vectorization_mode="sync")
    try:
        obs, _ = venv.reset(seed=0)
        for _ in range(3):
            obs, rewards, *_ = venv.step(np.zeros((2, 1), dtype=np.float32))
        assert obs.shape == (2, 3) and np.all(rewards <= 0.0)
    finally:
        venv.close()
    dummy = DummyVecEnv([SumoCarFollowingEnv] * 2)
    try:
        dummy.seed(0)
        assert dummy.reset().shape == (2, 3)
        assert [_backend(e) for e in dummy.envs] == ["libsumo", "traci"]
        dones = 0
        for _ in range(205):  # past the end of the first episodes: auto-reset on both
            obs, rewards, done, _ = dummy.step(np.zeros((2, 1), dtype=np.float32))
            dones += int(done.sum())
        assert dones == 2 and np.all(np.isfinite(obs))
        for env in dummy.envs:  # both pass the checkers while the other one runs
            sb3_check_env(env, warn=False)
    finally:
        dummy.close()


def test_sb3_eval_callback_with_a_second_sumo_env(tmp_path: Path) -> None:
    """PPO trains on one SUMO env and evaluates on another, in the same process."""
    torch.set_num_threads(1)
    train = DummyVecEnv([SumoCarFollowingEnv])
    evaluate = DummyVecEnv([lambda: Monitor(SumoCarFollowingEnv())])
    callback = EvalCallback(evaluate, eval_freq=32, n_eval_episodes=1, log_path=str(tmp_path))
    model = PPO("MlpPolicy", train, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu")
    try:
        model.learn(total_timesteps=32, callback=callback)
        assert callback.evaluations_results and np.isfinite(callback.last_mean_reward)
    finally:
        train.close()
        evaluate.close()


def test_sumo_options_in_the_config_write_outputs(tmp_path: Path) -> None:
    fcd = tmp_path / "env.fcd.xml"
    env = SumoCarFollowingEnv(config={**CUTIN, "sumo_options": {"fcd-output": str(fcd)}})
    try:
        env.reset(seed=0)
        for _ in range(10):
            env.step(np.zeros(1, dtype=np.float32))
    finally:
        env.close()
    steps = list(ET.parse(fcd).getroot().iter("timestep"))
    assert len(steps) == 11 and {v.get("id") for v in steps[0]} == {"ego", "lead", "cutter"}
    with pytest.raises(UserInputError, match="config key 'sumo_options'.*'step-length'"):
        SumoCarFollowingEnv(config={"sumo_options": {"step-length": "0.2"}})
    with pytest.raises(UserInputError, match="config key 'sumo_backend'"):
        SumoCarFollowingEnv(config={"sumo_backend": "pysumo"})
