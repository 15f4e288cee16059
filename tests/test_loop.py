"""The control loop: one state read-out, stage costs, summaries, and faults."""

import math

import numpy as np
import pytest

from sumo_acc.controllers import IPO, MPC
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.model import com_step, stage_cost
from sumo_acc.plants import make_plant
from sumo_acc.plants.com import COMConfig, COMPlant
from sumo_acc.scene import PointLeadScene

COLUMNS = {"t", "e", "e_v", "a", "u", "jerk", "c_e", "c_u", "c_j", "cost", "v_ego", "v_lead", "gap"}
SUMMARY = {
    "cost",
    "e_min",
    "e_mean",
    "e_max",
    "jerk_min",
    "jerk_mean",
    "jerk_max",
    "wall_s",
    "steps",
    "status",
    "collision",
    "solver_failures",
    "solve_s_median",
    "solve_s_p99",
}


class Replay:
    """A fixed input sequence (a baseline controller for loop tests)."""

    name = "replay"

    def __init__(self, us):
        self.us = list(us)

    def reset(self):
        self.k = 0

    def act(self, state):
        u = self.us[self.k]
        self.k += 1
        return u

    def diagnostics(self):
        return {}


def _controllers(params):
    return {"mpc": lambda: MPC(params, 2.0), "ipo": lambda: IPO(params)}


@pytest.mark.parametrize("controller", ["mpc", "ipo"])
@pytest.mark.parametrize("plant", [COMConfig(), COMConfig(delay=0.2)])
def test_episode_summary_and_log(params, controller, plant):
    ctrl = _controllers(params)[controller]()
    with ControlLoop(PointLeadScene(), make_plant(plant, params), params) as loop:
        res = run_episode(ctrl, loop, [5.0, 5.0, 0.0])
    assert SUMMARY <= set(res.summary)
    assert COLUMNS <= set(res.trajectory.columns)
    assert res.summary["steps"] == params.n_steps == len(res.trajectory)
    assert res.summary["status"] == "ok" and not res.summary["collision"]
    assert res.summary["cost"] == pytest.approx(res.trajectory["cost"].sum())
    tr = res.trajectory
    np.testing.assert_allclose(tr["jerk"], (tr["u"] - tr["a"]) / params.tau)
    np.testing.assert_allclose(tr["c_e"] + tr["c_u"] + tr["c_j"], tr["cost"])
    assert tr["t"].iloc[-1] == pytest.approx(params.episode_s - params.dt)


def test_loop_state_is_the_com_error_model(params):
    # Plant (ego motion) + scene (lead point) + acc_state == the COM error recursion.
    rng = np.random.default_rng(3)
    us = rng.uniform(-3, 2, params.n_steps)
    x0 = np.array([-2.5, 2.5, -3.0])
    with ControlLoop(PointLeadScene(), COMPlant(params), params) as loop:
        res = run_episode(Replay(us), loop, x0, v0=15.0)
    x = x0.copy()
    cost = 0.0
    for k, u in enumerate(us):
        row = res.trajectory.iloc[k]
        np.testing.assert_allclose([row.e, row.e_v, row.a], x, rtol=0, atol=1e-9)
        cost += stage_cost(x, u, params)
        x = com_step(x, u, params)
    assert res.summary["cost"] == pytest.approx(cost, rel=1e-12)


def test_lead_acceleration_disturbance(params):
    # Lead brakes at 1 m/s^2 for 2 s: the error model with a_lead = -1 over those steps.
    prof = np.r_[np.full(20, -1.0), np.zeros(params.n_steps - 20)]
    us = np.zeros(params.n_steps)
    with ControlLoop(PointLeadScene(prof), COMPlant(params), params) as loop:
        res = run_episode(Replay(us), loop, [0.0, 0.0, 0.0])
    x = np.zeros(3)
    for k in range(40):
        np.testing.assert_allclose(res.trajectory[["e", "e_v", "a"]].iloc[k], x, atol=1e-9)
        x = com_step(x, 0.0, params, a_lead=prof[k])
    assert res.trajectory["e_v"].iloc[-1] == pytest.approx(-2.0)


def test_callable_disturbance_equals_array(params):
    arr = [0.5 * math.sin(0.1 * k) for k in range(params.n_steps)]
    fn = lambda t: 0.5 * math.sin(t)  # noqa: E731  t = k * dt, dt = 0.1
    us = np.full(params.n_steps, 0.3)
    out = []
    for prof in (arr, fn):
        with ControlLoop(PointLeadScene(prof), COMPlant(params), params) as loop:
            out.append(run_episode(Replay(us), loop, [1.0, 0.0, 0.0]).summary["cost"])
    assert out[0] == pytest.approx(out[1], rel=1e-12)


def test_nonfinite_action_is_reported_not_applied(params):
    us = [0.5, 0.5, math.nan, 0.5]
    with ControlLoop(PointLeadScene(), COMPlant(params), params) as loop:
        res = run_episode(Replay(us), loop, [0.0, 0.0, 0.0], n_steps=4)
    assert res.summary["status"] == "nonfinite_action"
    assert "nan" in res.summary["detail"]
    assert res.summary["steps"] == 2
    assert np.all(np.isfinite(res.trajectory["u"]))


def test_collision_ends_the_episode_when_detected(params):
    scene = PointLeadScene(detect_collisions=True)
    with ControlLoop(scene, COMPlant(params), params) as loop:
        # Gap 0.5 m at 20 m/s, lead 5 m/s slower, ego does nothing: contact within 0.2 s.
        res = run_episode(
            Replay(np.zeros(params.n_steps)),
            loop,
            [0.5 - params.d0 - params.t_g * 20.0, -5.0, 0.0],
            v0=20.0,
        )
    assert res.summary["status"] == "collision" and res.summary["collision"]
    assert res.summary["collision_time"] <= 0.2 + 1e-9
    assert res.summary["steps"] < params.n_steps


def test_the_log_is_kept_by_column_until_its_rows_gain_one(params):
    """The rows are the log's columns step by step; a column added to them joins the log."""
    with ControlLoop(PointLeadScene(), make_plant(COMConfig(delay=0.2), params), params) as loop:
        res = run_episode(IPO(params), loop, [5.0, 5.0, 0.0])
    assert res.log_columns() is res.log
    for name, values in res.log.items():
        assert [row[name] for row in res.rows] == values.tolist(), name
    res.rows[3]["leader"] = "lead"  # as a scene's runner adds its ids
    cols = res.log_columns()
    assert cols["leader"] == [None] * 3 + ["lead"] + [None] * (params.n_steps - 4)
    assert all(cols[name] == values.tolist() for name, values in res.log.items())


def test_logged_stage_costs_are_the_formula_on_numpy_scalars(params):
    """The log's costs, computed on Python floats, carry the bits numpy's scalars give."""
    from sumo_acc.model import cost_terms

    with ControlLoop(PointLeadScene(), make_plant(COMConfig(delay=0.1), params), params) as loop:
        res = run_episode(IPO(params), loop, [5.0, -3.0, 0.5])
    log = res.log
    for j in range(params.n_steps):
        e, u, a = log["e"][j], float(log["u"][j]), log["a"][j]  # np.float64, float, np.float64
        assert cost_terms(e, u, a, params) == (log["c_e"][j], log["c_u"][j], log["c_j"][j]), j


class _Polled:
    """A COM plant without its own signal log: the log asks it for its signals every step."""

    def __init__(self, plant):
        self._plant, self.dt, self.delay = plant, plant.dt, plant.delay

    def reset(self, ego):
        return self._plant.reset(ego)

    def step(self, u):
        return self._plant.step(u)

    def signals(self):
        return self._plant.signals()

    def summary(self):
        return self._plant.summary()


@pytest.mark.parametrize("delay", [0.0, 0.2, 0.25])
def test_a_plant_s_own_signal_log_is_the_per_step_one(params, delay):
    """A plant read once per episode (``signal_log``) logs what one polled every step does."""
    from sumo_acc.runlog import RunLog

    results = []
    for plant in (COMPlant(params, delay), _Polled(COMPlant(params, delay))):
        assert RunLog(1, [plant]).polls == isinstance(plant, _Polled)
        with ControlLoop(PointLeadScene(), plant, params) as loop:
            results.append(run_episode(IPO(params, delay=delay), loop, [5.0, -3.0, 0.5]))
    own, polled = (r.log for r in results)
    assert list(own) == list(polled)
    for name in own:
        np.testing.assert_array_equal(own[name], polled[name], err_msg=name)


def test_a_collision_s_last_step_is_in_the_plant_s_signal_log(params):
    """An episode that stops early logs the signals of exactly the steps it took."""
    scene = PointLeadScene(detect_collisions=True)
    with ControlLoop(scene, COMPlant(params, 0.2), params) as loop:
        res = run_episode(Replay(np.full(params.n_steps, 0.5)), loop, [-1.0, -5.0, 0.0], v0=20.0)
    assert res.summary["status"] == "collision"
    assert len(res.log["u_applied"]) == res.summary["steps"] < params.n_steps
    assert res.log["u_applied"].tolist() == [0.0, 0.0] + [0.5] * (res.summary["steps"] - 2)


class _Signals:
    """A plant stand-in for the log: the signals given per step (a dict, or a function of k)."""

    def __init__(self, at):
        self.at, self.k = at, 0

    def signals(self):
        self.k += 1
        return self.at(self.k - 1)


@pytest.mark.parametrize("ragged", [False, True])
def test_polled_signal_columns_are_each_value_in_its_place(ragged):
    """Columns (N, steps) of the polled signals; NaN where a plant did not report one."""
    from sumo_acc.runlog import RunLog

    def at(i):
        def signals(k):
            out = {"a": 10.0 * i + k, "on": k % 2 == 0, "n": k}
            if ragged and i == 1 and k % 3 == 0:
                del out["a"]  # reported at some steps only
            return out

        return signals

    plants = [_Signals(at(i)) for i in range(3)]
    log = RunLog(3)
    for _ in range(7):
        log._steps.append(())  # what record() adds; only its count matters here
        log.signals(plants)
    cols = log._signal_columns()
    assert list(cols) == ["a", "on", "n"]
    for i in range(3):
        for k in range(7):
            expected = at(i)(k)
            for name, col in cols.items():
                assert col.flags.c_contiguous and col.shape == (3, 7)
                np.testing.assert_equal(col[i, k], float(expected.get(name, math.nan)))
