import zipfile

import numpy as np
import pytest
import torch as th
from stable_baselines3 import DDPG

from sumo_acc.controllers import CONTROLLERS, Controller, make_controller
from sumo_acc.controllers.drl import DRLConfig, DRLController, default_agent_path, numpy_actor
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation
from sumo_acc.params import GRIDS, ACCParams
from sumo_acc.rl import TrainConfig
from sumo_acc.rl.train import build_model, make_env


def _agent(tmp_path, name="agent", **kw):
    cfg = TrainConfig(learning_starts=100, buffer_size=2_000, **kw)
    model = build_model(cfg, make_env(ACCParams(), 1, None, 0))
    model.learn(400)  # updates the BN statistics, so folding them is exercised
    path = tmp_path / f"{name}.zip"
    model.save(path)
    return model, path


@pytest.fixture(scope="module")
def agent(tmp_path_factory):
    return _agent(tmp_path_factory.mktemp("drl"))


def test_registered_and_protocol(agent):
    assert "drl" in CONTROLLERS
    ctrl = make_controller(DRLConfig(agent=agent[1]))
    assert isinstance(ctrl, Controller) and ctrl.name == "drl"


@pytest.mark.parametrize(
    "kw",
    [
        {"batch_norm": True},
        {"batch_norm": False},
        {"batch_norm": False, "pin_equilibrium": True, "dead_zone": 0.1, "reward_critic": True},
    ],
    ids=["bn", "plain", "pinned-dead-zone"],
)
def test_numpy_actor_matches_sb3(tmp_path, kw):
    model, path = _agent(tmp_path, **kw)
    ctrl = DRLController(path)
    obs = np.random.default_rng(0).uniform([-20, -5, -3], [5, 5, 2], (200, 3)).astype(np.float32)
    expected, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(ctrl.actor(obs), expected, atol=1e-5)
    p = ACCParams()
    for x in obs[:5]:
        a = float(model.predict(x, deterministic=True)[0][0])
        assert ctrl.act(Observation.exact(x)) == pytest.approx(p.action_to_u(a), abs=1e-5)


def test_deterministic_and_in_bounds(agent):
    ctrl = DRLController(agent[1])
    p = ACCParams()
    states = GRIDS["cutin"].states()
    u1 = [ctrl.act(Observation.exact(s)) for s in states]
    ctrl.reset()
    u2 = [ctrl.act(Observation.exact(s)) for s in states]
    assert u1 == u2
    assert all(p.u_min <= u <= p.u_max for u in u1)


def test_save_load_round_trip_identical_actions(agent, tmp_path):
    model, path = agent
    model.save(tmp_path / "again.zip")
    a, b = DRLController(path), DRLController(tmp_path / "again.zip")
    states = GRIDS["normal"].states()
    assert [a.act(Observation.exact(s)) for s in states] == [
        b.act(Observation.exact(s)) for s in states
    ]


def test_episode_uses_controller_on_the_com(agent):
    res = com_episode(DRLConfig(agent=agent[1]), [5.0, 5.0, 0.0])
    assert res.summary["status"] == "ok" and res.summary["steps"] == 200
    assert np.isfinite(res.summary["cost"])


def test_missing_agent(tmp_path):
    with pytest.raises(UserInputError, match="not found"):
        DRLController(tmp_path / "nope.zip")


def test_corrupt_agent(tmp_path):
    junk = tmp_path / "junk.zip"
    junk.write_bytes(b"this is not a zip file")
    with pytest.raises(UserInputError, match="not a readable"):
        DRLController(junk)
    empty = tmp_path / "empty.zip"
    with zipfile.ZipFile(empty, "w") as zf:
        zf.writestr("hello.txt", "hi")
    with pytest.raises(UserInputError, match="junk.zip|empty.zip"):
        DRLController(empty)


def test_truncated_agent(agent, tmp_path):
    data = agent[1].read_bytes()
    cut = tmp_path / "cut.zip"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(UserInputError, match="cut.zip"):
        DRLController(cut)


def test_agent_for_another_observation_space(tmp_path):
    other = DDPG("MlpPolicy", "MountainCarContinuous-v0", device="cpu", seed=0)
    other.save(tmp_path / "mcar.zip")
    with pytest.raises(UserInputError, match=r"observations of shape \(2,\)"):
        DRLController(tmp_path / "mcar.zip")


def test_nonfinite_action_is_reported_not_applied(agent, tmp_path):
    model, _ = agent
    bad = DDPG.load(agent[1], device="cpu")
    with th.no_grad():
        bad.policy.actor.mu[-2].bias.fill_(float("nan"))
    bad.save(tmp_path / "nan.zip")
    ctrl = DRLController(tmp_path / "nan.zip")
    res = com_episode(ctrl, [5.0, 5.0, 0.0])
    assert res.summary["status"] == "nonfinite_action"
    assert len(res.trajectory) == 0  # stopped before applying anything
    assert ctrl.diagnostics()["nonfinite_actions"] == 1


def test_folded_actor_has_three_affine_layers(agent):
    actor = numpy_actor(agent[0].policy)
    assert [w.shape for w in actor.weights] == [(64, 3), (64, 64), (1, 64)]
    assert actor.activations == ("relu", "relu", "tanh")


def test_shipped_agent_is_the_default():
    ctrl = make_controller(DRLConfig())
    assert ctrl.agent == default_agent_path()
    assert default_agent_path().stat().st_size < 1_000_000
    assert ctrl.metadata["seed"] is not None and "validation" in ctrl.metadata
