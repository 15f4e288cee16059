"""What a controller sees: the loop's Observation, its commands, and the batched DRL actor."""

import numpy as np
import pytest

from sumo_acc.controllers.drl import DRLController
from sumo_acc.loop import ControlLoop, commands_wanted, run_episode
from sumo_acc.observation import Observation, ObservationBatch, V2VMessage
from sumo_acc.params import GRIDS, ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.scene import PointLeadScene


class Recorder:
    """A scripted command sequence that keeps every observation it was given."""

    name = "recorder"

    def __init__(self, us, observation_commands=0):
        self.us = list(us)
        self.observation_commands = observation_commands
        self.seen: list[Observation] = []

    def reset(self):
        self.seen = []

    def act(self, obs):
        self.seen.append(obs)
        return self.us[len(self.seen) - 1]

    def diagnostics(self):
        return {}


def _lead(k_steps):
    return np.sin(0.3 * np.arange(k_steps))


@pytest.mark.parametrize("delay", [0.0, 0.3, 0.25])
def test_observation_fields_match_the_log(params, delay):
    """state is the logged true state; speeds, lead acceleration and time match the row."""
    us = np.linspace(-1.0, 1.5, params.n_steps)
    ctrl = Recorder(us)
    with ControlLoop(PointLeadScene(_lead(params.n_steps)), COMPlant(params, delay), params) as lp:
        res = run_episode(ctrl, lp, [3.0, -1.0, 0.5], v0=15.0)
    for obs, row in zip(ctrl.seen, res.rows, strict=True):
        assert obs.state is obs.true_state  # a perfect sensor measures the true state itself
        assert list(obs.state) == [row["e"], row["e_v"], row["a"]]
        assert (obs.t, obs.v_ego, obs.v_lead, obs.a_lead) == (
            row["t"],
            row["v_ego"],
            row["v_lead"],
            row["a_lead"],
        )
        assert obs.v2v is None  # a point lead sends nothing


@pytest.mark.parametrize(("delay", "asked", "expected"), [(0.0, 0, 0), (0.4, 0, 4), (0.25, 5, 5)])
def test_commands_are_the_unapplied_ones(params, delay, asked, expected):
    """obs.commands holds the last commands, oldest first, a0 before the first step.

    With a delay of n whole steps its oldest entry is the command the plant applies next.
    """
    us = np.linspace(-2.0, 1.0, params.n_steps)
    ctrl = Recorder(us, observation_commands=asked)
    plant = COMPlant(params, delay)
    assert commands_wanted(ctrl, plant) == expected
    a0 = 0.5
    with ControlLoop(PointLeadScene(), plant, params) as lp:
        res = run_episode(ctrl, lp, [3.0, -1.0, a0], v0=15.0)
    history = np.concatenate([np.full(expected, a0), us])
    for k, obs in enumerate(ctrl.seen):
        assert obs.commands.shape == (expected,)
        np.testing.assert_array_equal(obs.commands, history[k : k + expected])
        if expected and delay == 0.4:
            assert res.rows[k]["u_applied"] == obs.commands[0]


def test_commands_wanted_counts_a_fractional_delay(params):
    assert commands_wanted(Recorder([]), COMPlant(params, 0.25)) == 3


def test_batch_rows_and_take():
    n = 4
    state = np.arange(3.0 * n).reshape(n, 3)
    msg = V2VMessage(0.1, 0.5, 0.4)
    batch = ObservationBatch(
        state,
        state + 1.0,
        0.7,
        np.arange(n) + 10.0,
        np.arange(n) + 20.0,
        np.arange(n) + 30.0,
        np.zeros((n, 2)),
        (None, msg, None, msg),
    )
    row = batch.row(1)
    assert list(row.state) == [3.0, 4.0, 5.0] and list(row.true_state) == [4.0, 5.0, 6.0]
    assert (row.t, row.v_ego, row.v_lead, row.a_lead, row.v2v) == (0.7, 11.0, 21.0, 31.0, msg)
    sub = batch.take(np.array([3, 0]))
    assert sub.state.tolist() == [state[3].tolist(), state[0].tolist()]
    assert sub.v2v == (msg, None)


def test_drl_act_batch_equals_act():
    """The batched actor gives each row's act() to rounding and counts nothing non-finite."""
    params = ACCParams()
    ctrl = DRLController(params=params)
    states = GRIDS["cutin"].states()
    n = len(states)
    batch = ObservationBatch(
        states, states, 0.0, *(np.zeros(n) for _ in range(3)), np.zeros((n, 0)), (None,) * n
    )
    u = ctrl.act_batch(batch)
    assert u.shape == (n,)
    single = np.array([ctrl.act(Observation.exact(s)) for s in states])
    np.testing.assert_allclose(u, single, rtol=0, atol=1e-12)
    assert np.all((u >= params.u_min) & (u <= params.u_max))
    assert ctrl.diagnostics()["nonfinite_actions"] == 0
