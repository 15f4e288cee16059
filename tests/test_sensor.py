"""The sensor stage: a perfect default, seeded noise, sampling jitter, dropped samples, V2V."""

import numpy as np
import pytest

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.observation import V2VMessage
from sumo_acc.plants.com import COMPlant
from sumo_acc.scene import PointLeadScene
from sumo_acc.sensor import PERFECT, Sensor, SensorConfig, V2VChannel
from tests.test_observation import Recorder

X0 = [3.0, -1.0, 0.5]


def _episode(params, ctrl, sensor=PERFECT, seed=0, n=None):
    lead = np.sin(0.3 * np.arange(params.n_steps))
    with ControlLoop(PointLeadScene(lead), COMPlant(params), params, sensor) as loop:
        return run_episode(ctrl, loop, X0, v0=15.0, n_steps=n, seed=seed)


def test_default_is_bit_identical_to_no_sensor(params):
    """An explicit perfect sensor and any seed change nothing (rows and cost)."""
    base = _episode(params, LinearACC(params))
    other = _episode(params, LinearACC(params), SensorConfig(v2v_delay=0.3), seed=7)
    assert base.rows == other.rows
    assert "dropped_samples" not in base.summary


def test_noise_statistics_and_true_cost(params):
    """Noise is zero-mean with the configured stds on e and e_v only; the cost is the true one."""
    us = np.linspace(-1.0, 1.0, 2000)
    cfg = SensorConfig(noise_gap=0.5, noise_rel_speed=0.2)
    noisy, clean = Recorder(us), Recorder(us)
    res_noisy = _episode(params, noisy, cfg, seed=3, n=2000)
    res_clean = _episode(params, clean, n=2000)
    assert res_noisy.rows == res_clean.rows  # the commands do not depend on the measurement
    err = np.array([o.state - o.true_state for o in noisy.seen])
    n = len(err)
    for j, std in enumerate((0.5, 0.2)):
        assert abs(err[:, j].mean()) < 4 * std / np.sqrt(n)
        assert err[:, j].std() == pytest.approx(std, rel=4 / np.sqrt(2 * n))
    assert np.all(err[:, 2] == 0.0)
    for o in noisy.seen:  # the measured leader speed carries the relative-speed noise
        assert o.v_lead - o.v_ego == pytest.approx(o.state[1], abs=1e-9)


def test_noise_is_seeded(params):
    cfg = SensorConfig(noise_gap=0.3)
    runs = [_episode(params, LinearACC(params), cfg, seed=s).summary["cost"] for s in (1, 1, 2)]
    assert runs[0] == runs[1] != runs[2]


def test_jitter_interpolates_between_samples(params):
    """A sample of age alpha is x_k - alpha/dt (x_k - x_{k-1}), alpha in [0, jitter]."""
    us = np.linspace(-2.0, 1.5, params.n_steps)
    ctrl = Recorder(us)
    res = _episode(params, ctrl, SensorConfig(jitter=0.06), seed=5)
    true = np.array([[r["e"], r["e_v"], r["a"]] for r in res.rows])
    previous = np.vstack([true[:1], true[:-1]])
    meas = np.array([o.state for o in ctrl.seen])
    step = true - previous
    moved = np.abs(step) > 1e-6
    ages = np.where(moved, (true - meas) / np.where(moved, step, 1.0) * params.dt, np.nan)
    for k in range(1, len(ages)):
        a = ages[k][moved[k]]
        assert np.allclose(a, a[0], atol=1e-9)  # one age for the whole state
        assert -1e-9 <= a[0] <= 0.06 + 1e-9
    assert np.nanmax(ages) > 0.04  # the ages spread over the interval


def test_dropped_samples_hold_the_last_command(params):
    ctrl = LinearACC(params)
    res = _episode(params, ctrl, SensorConfig(drop_rate=0.3), seed=11)
    dropped = res.summary["dropped_samples"]
    assert ctrl.steps + dropped == len(res.rows)
    assert 0.15 * len(res.rows) < dropped < 0.45 * len(res.rows)
    # a dropped step repeats the previous command: count the repeats of a moving law
    u = [r["u"] for r in res.rows]
    repeats = sum(a == b for a, b in zip([X0[2], *u[:-1]], u, strict=True))
    assert repeats == dropped


@pytest.mark.parametrize(
    ("field", "value"),
    [("noise_gap", -0.1), ("noise_rel_speed", float("nan")), ("drop_rate", 1.5), ("jitter", True)],
)
def test_config_rejects_bad_values(field, value):
    with pytest.raises(UserInputError, match=f"SensorConfig.{field}"):
        SensorConfig(**{field: value})


def test_jitter_longer_than_the_step_is_refused(params):
    with pytest.raises(UserInputError, match="at most the control step"):
        Sensor(SensorConfig(jitter=0.2), params.dt)


def _messages(k, n):
    return [V2VMessage(0.1 * k, float(i + k), float(-i)) for i in range(n)]


def test_v2v_delay_and_loss(params):
    """Messages arrive v2v_delay late (whole steps, at least one); a lost one keeps the last."""
    rng = np.random.default_rng(0)
    senders = np.array([0, 1, -1])
    channel = V2VChannel(SensorConfig(v2v_delay=0.3), params.dt, 3)
    for k in range(6):
        held = channel.receive(senders, rng)
        if k < 3:
            assert held == [None, None, None]
        else:
            assert held[0] == _messages(k - 3, 3)[0] and held[1] == _messages(k - 3, 3)[1]
            assert held[2] is None
        channel.send(_messages(k, 3))
    lossy = V2VChannel(SensorConfig(v2v_loss=0.5), params.dt, 2)
    stamps = []
    for k in range(200):
        held = lossy.receive(np.array([0, 1]), rng)
        stamps.append(None if held[0] is None else held[0].t)
        lossy.send(_messages(k, 2))
    ages = [0.1 * k - t for k, t in enumerate(stamps) if t is not None]
    assert min(ages) == pytest.approx(0.1) and max(ages) > 0.25  # lost ones age the copy
    assert 150 < lossy.lost.sum() < 250  # two receivers, 199 messages due each
