"""IPO on x0 = [5, 5, 0] is the optimum of the (convex) COM episode."""

import casadi as ca
import numpy as np
import pytest

from sumo_acc.controllers import IPO
from sumo_acc.controllers._shooting import shooting_cost_expr
from sumo_acc.observation import Observation
from sumo_acc.params import SINGLE_X0
from sumo_acc.plants import plant_config


@pytest.fixture(scope="module")
def solved(params):
    ipo = IPO(params)
    sol = ipo.plan(np.array(SINGLE_X0))
    # Cost and gradient from the symbolic single-shooting model: independent of the condensed
    # matrices the Newton solver uses.
    u, x0, cost = shooting_cost_expr(ipo.n, params)
    f = ca.Function("f", [u, x0], [cost, ca.gradient(cost, u)])
    return sol, f


def test_solver_converged(solved):
    sol, _ = solved
    assert sol.success, sol.status


def test_kkt_conditions(solved, params):
    sol, f = solved
    _, grad = f(sol.u, SINGLE_X0)
    g = np.asarray(grad).reshape(-1)
    u = sol.u
    at_lo = u <= params.u_min + 1e-9
    at_hi = u >= params.u_max - 1e-9
    free = ~(at_lo | at_hi)
    scale = max(1.0, np.max(np.abs(g)))
    # Stationarity on free inputs, and multipliers of the right sign on active bounds.
    assert np.max(np.abs(g[free])) < 1e-6 * scale
    assert np.all(g[at_lo] >= -1e-6 * scale)
    assert np.all(g[at_hi] <= 1e-6 * scale)
    assert at_hi.any(), "the optimum accelerates at u_max first"


def test_no_feasible_perturbation_lowers_the_cost(solved, params):
    sol, f = solved
    best = float(f(sol.u, SINGLE_X0)[0])
    rng = np.random.default_rng(0)
    for scale in (1e-1, 1e-2, 1e-3, 1e-4):
        for _ in range(50):
            du = rng.normal(size=sol.u.size) * scale
            trial = np.clip(sol.u + du, params.u_min, params.u_max)
            assert float(f(trial, SINGLE_X0)[0]) >= best - 1e-9
    # Single-coordinate moves too (the kinks of the smoothed |.| are coordinate-wise).
    for k in range(0, sol.u.size, 7):
        for step in (-1e-3, 1e-3):
            trial = sol.u.copy()
            trial[k] = np.clip(trial[k] + step, params.u_min, params.u_max)
            assert float(f(trial, SINGLE_X0)[0]) >= best - 1e-9


def test_replay_is_open_loop(params):
    ipo = IPO(params, n_steps=5)
    first = ipo.act(Observation.exact(np.array(SINGLE_X0)))
    # Later states are ignored: the plan made at t = 0 is replayed.
    rest = [ipo.act(Observation.exact(np.array([100.0, -50.0, 1.0]))) for _ in range(4)]
    np.testing.assert_array_equal([first, *rest], ipo.result.u)
    with pytest.raises(RuntimeError, match="covers 5 steps"):
        ipo.act(Observation.exact(np.zeros(3)))


def test_ipopt_agrees_on_a_short_episode(params):
    x0 = np.array(SINGLE_X0)
    a = IPO(params, n_steps=40).plan(x0)
    b = IPO(params, n_steps=40, solver="ipopt").plan(x0)
    assert a.success and b.success
    assert a.cost == pytest.approx(b.cost, rel=1e-7)


def test_replanning_never_fires_on_the_nominal_com(params):
    from sumo_acc.experiment import com_episode

    plain = com_episode(IPO(params), SINGLE_X0, params=params)
    ipo = IPO(params, replan_tol=1e-6)
    res = com_episode(ipo, SINGLE_X0, params=params)
    assert ipo.replans == 0
    assert res.summary["cost"] == pytest.approx(plain.summary["cost"], rel=1e-12)


def test_replanning_reacts_to_a_surprise(params):
    from sumo_acc.experiment import com_episode

    # The lead brakes at 2 m/s^2 for 1 s from t = 5 s: open-loop IPO cannot know.
    prof = np.zeros(params.n_steps)
    prof[50:60] = -2.0
    open_loop = com_episode(IPO(params), SINGLE_X0, params=params, lead_accel=prof)
    ipo = IPO(params, replan_tol=0.05)
    replanned = com_episode(ipo, SINGLE_X0, params=params, lead_accel=prof)
    assert ipo.replans >= 1
    assert replanned.summary["cost"] < open_loop.summary["cost"]
    assert replanned.summary["e_min"] > open_loop.summary["e_min"]


def test_bad_replan_tolerance(params):
    from sumo_acc.errors import UserInputError

    with pytest.raises(UserInputError, match="replan_tol"):
        IPO(params, replan_tol=0.0)


# --- The delayed IPO (docs/mpc.md section "Actuation delay") ---------------------------------

DELAYS = [0.1, 0.25, 0.4]  # 0.25 s splits a control step


class _Replay:
    """Sends a fixed command sequence (to score perturbed plans on the real loop)."""

    name = "replay"

    def __init__(self, u):
        self.u, self.k = u, 0

    def reset(self):
        self.k = 0

    def act(self, state):
        self.k += 1
        return float(self.u[self.k - 1])

    def diagnostics(self):
        return {}


def _closed_loop_cost(ctrl, params, delay, x0=SINGLE_X0):
    from sumo_acc.experiment import com_episode

    res = com_episode(ctrl, x0, plant_config("com", delay=delay), params=params)
    assert res.summary["completed"]
    return res.summary["cost"]


@pytest.fixture(scope="module", params=DELAYS)
def delayed(request, params):
    ipo = IPO(params, delay=request.param)
    cost = _closed_loop_cost(ipo, params, request.param)
    return request.param, ipo, cost


def test_delayed_plan_cost_is_the_logged_closed_loop_cost(delayed, params):
    delay, ipo, cost = delayed
    assert ipo.result.success, ipo.result.status
    assert ipo.result.cost == pytest.approx(cost, rel=1e-11)
    # the optimum for the delayed plant beats the undelayed optimum replayed on it
    assert cost < _closed_loop_cost(IPO(params), params, delay)


def test_delayed_plan_is_a_kkt_point_of_the_symbolic_model(delayed, params):
    from sumo_acc.controllers._condensed import buffer_length

    delay, ipo, cost = delayed
    u, xi0, j = shooting_cost_expr(ipo.n, params, delay)  # the model's RK4 text, step by step
    f = ca.Function("f", [u, xi0], [j, ca.gradient(j, u)])
    buffer = np.full(buffer_length(delay, params.dt), SINGLE_X0[2])
    xi = np.concatenate([SINGLE_X0, buffer])
    value, grad = (np.asarray(v).reshape(-1) for v in f(ipo.result.u, xi))
    assert float(value[0]) == pytest.approx(cost, rel=1e-11)
    projected = ipo.result.u - np.clip(ipo.result.u - grad, params.u_min, params.u_max)
    assert np.max(np.abs(projected)) < 1e-8


def test_no_perturbation_of_the_delayed_plan_lowers_the_closed_loop_cost(delayed, params):
    delay, ipo, cost = delayed
    rng = np.random.default_rng(1)
    for scale in (1e-1, 1e-3):
        for _ in range(8):
            trial = np.clip(ipo.result.u + rng.normal(size=ipo.n) * scale, params.u_min, 2.0)
            assert _closed_loop_cost(_Replay(trial), params, delay) >= cost - 1e-9


def test_delay_zero_is_the_undelayed_ipo(params):
    a, b = IPO(params).plan(np.array(SINGLE_X0)), IPO(params, delay=0.0).plan(np.array(SINGLE_X0))
    np.testing.assert_array_equal(a.u, b.u)


def test_delayed_replanning_never_fires_on_the_nominal_delayed_com(params):
    ipo = IPO(params, replan_tol=1e-6, delay=0.3)
    cost = _closed_loop_cost(ipo, params, 0.3, x0=[-5.0, 2.5, 2.0])
    assert ipo.replans == 0
    assert ipo.result.cost == pytest.approx(cost, rel=1e-11)


def test_delayed_replan_starts_from_the_commands_in_flight(params):
    """A replan mid-episode with a buffer: its plan is the optimum of the rest from there."""
    ipo = IPO(params, n_steps=60, replan_tol=1e-3, delay=0.3)
    sent = [ipo.act(Observation.exact(np.array(SINGLE_X0)))]
    sent += [
        ipo.act(Observation.exact(ipo._pred[k])) for k in range(1, 5)
    ]  # the plant as predicted
    assert ipo.replans == 0
    surprise = np.array([1.0, -2.0, 0.5])
    ipo.act(Observation.exact(surprise))
    assert ipo.replans == 1
    rest = IPO(params, n_steps=55, delay=0.3)
    from sumo_acc.controllers._condensed import buffered_state

    xi = buffered_state(surprise, np.array(sent), SINGLE_X0[2], 3)
    sol = rest._solver.solve(xi)
    np.testing.assert_allclose(ipo._plan, sol.u, atol=1e-6)


def test_bad_ipo_delay(params):
    from sumo_acc.errors import UserInputError

    for bad in (-0.1, float("nan"), "x"):
        with pytest.raises(UserInputError, match="IPO delay"):
            IPO(params, n_steps=5, delay=bad)
