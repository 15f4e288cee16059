"""The two transcriptions of the shooting problem agree, and so do the two solvers."""

import numpy as np
import pytest

from sumo_acc.controllers._condensed import CondensedProblem
from sumo_acc.controllers._shooting import IpoptShooting, NewtonShooting
from sumo_acc.model import com_step, stage_cost

N = 20  # 2 s horizon keeps IPOPT's build fast


@pytest.fixture(scope="module")
def ipopt(params):
    return IpoptShooting(N, params, warm=False, tol=1e-10)


def test_condensed_prediction_is_the_model(params):
    prob = CondensedProblem(N, params)
    rng = np.random.default_rng(0)
    x0 = rng.uniform([-5, -5, -3], [5, 5, 2])
    u = rng.uniform(-3, 2, N)
    pred = prob.predict(u, x0)
    x = x0.copy()
    cost = 0.0
    for k in range(N):
        np.testing.assert_allclose(pred[k], x, rtol=0, atol=1e-12)
        cost += stage_cost(x, u[k], params)
        x = com_step(x, u[k], params)
    assert prob.cost(u, x0) == pytest.approx(cost, rel=1e-13)


def test_condensed_and_symbolic_costs_and_gradients_agree(params, ipopt):
    prob = CondensedProblem(N, params)
    rng = np.random.default_rng(1)
    for _ in range(10):
        x0 = rng.uniform([-20, -5, -3], [5, 5, 2])
        u = rng.uniform(-3, 2, N)
        assert prob.cost(u, x0) == pytest.approx(ipopt.cost(u, x0), rel=1e-13)
        np.testing.assert_allclose(
            prob.gradient(u, x0), ipopt.gradient(u, x0), rtol=1e-9, atol=1e-12
        )


@pytest.mark.parametrize("x0", [[5, 5, 0], [-5, -5, -3], [-20, 2.5, 2], [0, 0, 0], [2.5, -5, 2]])
def test_newton_matches_ipopt(params, ipopt, x0):
    x0 = np.asarray(x0, dtype=float)
    newton = NewtonShooting(N, params)
    a, b = newton.solve(x0), ipopt.solve(x0)
    assert a.success and b.success, (a.status, b.status)
    assert a.cost == pytest.approx(b.cost, rel=1e-7)
    np.testing.assert_allclose(a.u, b.u, atol=1e-3)
