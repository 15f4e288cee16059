import pytest

from sumo_acc.errors import UserInputError
from sumo_acc.rl import TrainConfig


def test_defaults_are_the_papers():
    c = TrainConfig()
    assert (c.algo, c.total_steps, c.tau, c.gamma) == ("ddpg", 1_000_000, 0.001, 0.99)
    assert (c.actor_lr, c.critic_lr, c.buffer_size, c.batch_size) == (1e-4, 1e-3, 500_000, 64)
    assert c.hidden == (64, 64) and c.noise_std == 0.02 and c.use_batch_norm


def test_round_trip():
    c = TrainConfig(algo="td3", seed=3, hidden=(32, 32))
    assert TrainConfig.from_dict(c.to_dict()) == TrainConfig(
        algo="td3", seed=3, hidden=(32, 32), batch_norm=True
    )


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"algo": "ppo"}, "algo"),
        ({"total_steps": 0}, "total_steps"),
        ({"tau": 0.0}, "tau"),
        ({"gamma": 1.5}, "gamma"),
        ({"noise_std": -1.0}, "noise_std"),
        ({"hidden": ()}, "hidden"),
        ({"obs_scale": (1.0, 0.0, 1.0)}, "obs_scale"),
        ({"gradient_steps": 0}, "gradient_steps"),
        ({"seed": -1}, "seed"),
        ({"algo": "sac", "batch_norm": True}, "batch norm"),
        ({"policy_avg": 1.0}, "policy_avg"),
        ({"pin_equilibrium": True}, "no-batch-norm"),
        ({"dead_zone": 0.1}, "pin_equilibrium"),
        ({"algo": "sac", "reward_critic": True, "batch_norm": False}, "reward_critic"),
        ({"policy_avg": -0.1}, "policy_avg"),
    ],
)
def test_bad_config(kw, match):
    with pytest.raises(UserInputError, match=match):
        TrainConfig(**kw)


def test_sac_has_no_batch_norm_by_default():
    assert not TrainConfig(algo="sac").use_batch_norm
