"""IPO on x0 = [5, 5, 0] is the optimum of the (convex) COM episode."""

import casadi as ca
import numpy as np
import pytest

from sumo_acc.controllers import IPO
from sumo_acc.controllers._shooting import shooting_cost_expr
from sumo_acc.params import SINGLE_X0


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
    first = ipo.act(np.array(SINGLE_X0))
    # Later states are ignored: the plan made at t = 0 is replayed.
    rest = [ipo.act(np.array([100.0, -50.0, 1.0])) for _ in range(4)]
    np.testing.assert_array_equal([first, *rest], ipo.result.u)
    with pytest.raises(RuntimeError, match="covers 5 steps"):
        ipo.act(np.zeros(3))


def test_ipopt_agrees_on_a_short_episode(params):
    x0 = np.array(SINGLE_X0)
    a = IPO(params, n_steps=40).plan(x0)
    b = IPO(params, n_steps=40, solver="ipopt").plan(x0)
    assert a.success and b.success
    assert a.cost == pytest.approx(b.cost, rel=1e-7)
