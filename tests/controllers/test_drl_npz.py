"""The torch-free actor (an ``.npz`` beside the agent zip) is exactly the zip's actor."""

from __future__ import annotations

import shutil
import subprocess
import sys

import numpy as np
import pytest

from sumo_acc.controllers.drl import (
    DRLController,
    actor_path,
    default_agent_path,
    load_policy,
    numpy_actor,
    read_numpy_actor,
)
from sumo_acc.rl import TrainConfig
from sumo_acc.rl.train import BEST, train


def _states(n: int = 2_000) -> np.ndarray:
    # well beyond the training ranges too: every ReLU pattern the actor has
    return np.random.default_rng(7).uniform(-1, 1, (n, 3)) * [40.0, 15.0, 5.0]


def _same_actor(a, b) -> None:
    x = _states()
    np.testing.assert_array_equal(a(x), b(x))
    for s in x[:200]:
        assert a.single(s) == b.single(s)


def test_shipped_npz_is_the_shipped_zip_actor():
    agent = default_agent_path()
    stored = read_numpy_actor(agent)
    assert stored is not None, f"{actor_path(agent)} missing or not written from {agent}"
    _same_actor(stored, numpy_actor(load_policy(agent)))


def test_zip_without_npz_still_loads_the_same_actor(tmp_path):
    lone = tmp_path / "agent.zip"
    shutil.copyfile(default_agent_path(), lone)
    assert not actor_path(lone).exists()
    _same_actor(DRLController(lone).actor, DRLController().actor)


def test_npz_of_another_zip_is_not_used(tmp_path):
    from stable_baselines3.common.save_util import load_from_zip_file, save_to_zip_file

    data, params, _ = load_from_zip_file(default_agent_path(), device="cpu")
    key = next(k for k in params["policy"] if k.startswith("actor.") and k.endswith("weight"))
    params["policy"][key] = params["policy"][key] * 1.5  # another agent, same architecture
    other = tmp_path / "other.zip"
    save_to_zip_file(other, data=data, params=params)
    shutil.copyfile(actor_path(default_agent_path()), actor_path(other))  # a stale npz
    assert read_numpy_actor(other) is None
    loaded = DRLController(other).actor
    _same_actor(loaded, numpy_actor(load_policy(other)))
    assert not np.array_equal(loaded(_states()), DRLController().actor(_states()))


def test_training_writes_the_npz_with_the_best_model(tmp_path):
    cfg = TrainConfig(
        total_steps=600, learning_starts=200, buffer_size=5_000, eval_every=300, n_val=2
    )
    train(cfg, tmp_path, progress_bar=False, tensorboard=False)
    stored = read_numpy_actor(tmp_path / BEST)
    assert stored is not None
    _same_actor(stored, numpy_actor(load_policy(tmp_path / BEST)))


@pytest.mark.parametrize("agent", ["shipped", "copy"])
def test_loading_an_agent_with_its_npz_needs_no_torch(agent, tmp_path):
    path = default_agent_path()
    if agent == "copy":
        for src in (path, actor_path(path)):
            shutil.copyfile(src, tmp_path / src.name)
        path = tmp_path / path.name
    code = (
        "import sys; from sumo_acc.controllers.drl import DRLController; "
        "from sumo_acc.observation import Observation; "
        f"c = DRLController({str(path)!r}); c.act(Observation.exact([1.0, 0.0, 0.0])); "
        "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
