"""The Newton methods of the shooting problem: compiled and uncompiled, dense and Riccati agree."""

import pickle
import subprocess
import sys

import numpy as np
import pytest

from sumo_acc.controllers import IPO, MPC
from sumo_acc.controllers import _newton_kernels as kernels
from sumo_acc.controllers import _shooting as shooting
from sumo_acc.controllers._condensed import CondensedProblem, discrete_matrices
from sumo_acc.controllers._newton import NewtonSolver
from sumo_acc.controllers._shooting import NewtonShooting
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.observation import Observation
from sumo_acc.plants import plant_config

STATES = [[5, 5, 0], [-5, -5, -3], [-20, 2.5, 2], [2.5, -5, 2]]


def _episode_cost(params, horizon, x0, method, compiled, delay=0.0):
    mpc = MPC(params, horizon, newton_method=method, compiled=compiled)
    res = com_episode(mpc, x0, plant=plant_config("com", delay=delay), params=params)
    assert res.summary["solver_failures"] == 0
    return res.summary["cost"]


def _rel(a, b):
    return abs(a - b) / abs(b)


@pytest.mark.parametrize("horizon", [1.0, 2.5, 5.0])
@pytest.mark.parametrize("x0", STATES)
def test_compiled_dense_is_the_numpy_newton(params, horizon, x0):
    numpy_cost = _episode_cost(params, horizon, x0, "dense", compiled=False)
    assert _rel(_episode_cost(params, horizon, x0, "dense", True), numpy_cost) <= 1e-12


@pytest.mark.parametrize("horizon", [1.0, 2.5, 5.0])
@pytest.mark.parametrize("x0", STATES)
def test_riccati_closed_loop_equals_dense(params, horizon, x0):
    dense_cost = _episode_cost(params, horizon, x0, "dense", compiled=True)
    assert _rel(_episode_cost(params, horizon, x0, "riccati", True), dense_cost) <= 1e-9


def test_compiled_dense_is_bitwise_numpy_on_a_path_sensitive_episode(params):
    # Under a 0.4 s plant delay some solves take tens of iterations and their result depends on
    # rounding at the KKT tolerance: only the same arithmetic reproduces the episode exactly.
    x0 = [-2.5, 2.5, -3.0]
    numpy_cost = _episode_cost(params, 5.0, x0, "dense", False, delay=0.4)
    assert _episode_cost(params, 5.0, x0, "dense", True, delay=0.4) == numpy_cost


@pytest.fixture(scope="module")
def newton_data(params):
    """A random Newton system: state, duals, Hessian weights, gradient and an active set."""
    n = 30
    rng = np.random.default_rng(3)
    prob = CondensedProblem(n, params)
    x0 = rng.uniform([-10, -5, -3], [10, 5, 2])
    u = rng.uniform(params.u_min, params.u_max, n)
    z = prob.M @ u + prob.C @ x0
    q = prob.w * np.tanh(z / 0.1)  # any gradient weights |q| <= w
    dmat = rng.uniform(1e-3, 2.0, 3 * n)
    free = rng.uniform(size=n) > 0.3
    return prob, x0, u, z, q, dmat, free


def test_rollout_and_adjoint_are_the_condensed_products(params, newton_data):
    prob, x0, u, z, q, _, _ = newton_data
    a, b = discrete_matrices(params)
    sc = np.array([1 / params.e_nmax, 1 / params.u_min, 1 / (params.tau * params.j_max)])
    zz, rr = np.empty_like(z), np.empty_like(z)
    # The helpers are plain Python functions outside a compiled kernel (register_jitable).
    f = kernels._rollout(a, b, x0, u, sc, prob.w, params.eps, zz, rr)
    np.testing.assert_allclose(zz, z, rtol=1e-13, atol=1e-13)
    assert f == pytest.approx(prob.cost(u, x0), rel=1e-13)
    grad = np.empty(prob.n)
    kernels._adjoint(a, b, q, sc, grad)
    np.testing.assert_allclose(grad, prob.M.T @ q, rtol=1e-12, atol=1e-13)


def test_riccati_step_solves_the_reduced_dense_newton_system(params, newton_data):
    prob, _, _, _, q, dmat, free = newton_data
    a, b = discrete_matrices(params)
    sc = np.array([1 / params.e_nmax, 1 / params.u_min, 1 / (params.tau * params.j_max)])
    grad = prob.M.T @ q
    h = prob.M.T @ (dmat[:, None] * prob.M)
    h_ff = h[np.ix_(free, free)]
    ridge = 1e-12 + 1e-12 * np.diag(h_ff).max()
    assert kernels._ridge(a, b, sc, dmat, free) == pytest.approx(ridge, rel=1e-12)
    expected = -np.linalg.solve(h_ff + ridge * np.eye(free.sum()), grad[free])
    d = -grad
    assert kernels._riccati_direction(a, b, sc, dmat, q, free, d)
    np.testing.assert_allclose(d[free], expected, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(d[~free], -grad[~free])
    # The same step through the numpy dense code of CondensedProblem.
    np.testing.assert_allclose(d[free], prob._newton_direction(dmat, free, grad), rtol=1e-9)


@pytest.mark.parametrize("method", ["riccati", "dense"])
def test_uncompiled_kernels_run_the_same_iterations(params, method):
    x0 = np.array([5.0, 5.0, 0.0])
    fast = NewtonSolver(20, params, method, compiled=True)
    plain = NewtonSolver(20, params, method, compiled=False)
    u_a, y_a, info_a = fast.solve(x0, eps=1e-3)
    u_b, y_b, info_b = plain.solve(x0, eps=1e-3)
    assert info_a.iterations == info_b.iterations and info_a.status == info_b.status
    np.testing.assert_allclose(u_a, u_b, rtol=0, atol=1e-13)
    np.testing.assert_allclose(y_a, y_b, rtol=0, atol=1e-13)


def test_dense_kernel_as_python_is_the_numpy_code(params):
    x0 = np.array([-5.0, 2.5, 1.0])
    solver = NewtonSolver(20, params, "dense", compiled=True)
    solver._kernel = kernels.dense_solve.py_func  # the kernel's source, run by the interpreter
    u_a, _, info_a = solver.solve(x0, eps=1e-4)
    u_b, _, info_b = solver.problem.solve(x0, eps=1e-4)
    assert info_a == info_b
    np.testing.assert_array_equal(u_a, u_b)


@pytest.mark.parametrize("x0", STATES)
def test_ipo_riccati_plan_equals_dense(params, x0):
    x0 = np.array(x0, dtype=float)
    a = IPO(params, newton_method="riccati").plan(x0)
    b = IPO(params, newton_method="dense", compiled=False).plan(x0)
    assert a.success and b.success
    assert _rel(a.cost, b.cost) <= 1e-12


def test_auto_mode_compiles_between_episodes_without_changing_results(params, monkeypatch):
    monkeypatch.setattr(shooting, "_AUTO_COMPILE_AFTER_S", 1e-3)
    # as in a process that has not loaded the kernel yet (this one may have, in other tests)
    monkeypatch.setattr(shooting, "_kernel_loaded", lambda method: False)
    x0 = [-2.5, 2.5, -3.0]
    reference = MPC(params, 5.0, compiled=False)
    auto = MPC(params, 5.0)
    assert not auto._primary.compiled  # a fresh controller runs the numpy code
    costs = []
    for _ in range(2):
        costs.append(com_episode(auto, x0, params=params).summary["cost"])
        assert costs[-1] == com_episode(reference, x0, params=params).summary["cost"]
    assert auto._primary.compiled and "Dispatcher" in type(auto._primary.newton._kernel).__name__


def test_auto_mode_starts_compiled_where_the_kernel_is_loaded(params):
    # a batch worker after its warm-up (sumo_acc.batch._warm): no numpy solve is left to pay
    NewtonSolver(5, params, "dense", compiled=True)
    assert shooting._kernel_loaded("dense")
    x0 = [-2.5, 2.5, -3.0]
    auto = MPC(params, 5.0)
    assert auto._primary.compiled and auto._primary.auto
    reference = MPC(params, 5.0, compiled=False)
    ref = com_episode(reference, x0, params=params)
    got = com_episode(auto, x0, params=params)
    assert got.summary["cost"] == ref.summary["cost"]
    assert [r["u"] for r in got.rows] == [r["u"] for r in ref.rows]


@pytest.mark.parametrize("method", ["riccati", "dense"])
def test_compiled_controllers_pickle(params, method):
    # Batch runners may ship controllers to worker processes.
    x = np.array([5.0, 5.0, 0.0])
    mpc = MPC(params, 1.0, newton_method=method)
    copy = pickle.loads(pickle.dumps(mpc))
    assert copy.act(Observation.exact(x)) == mpc.act(Observation.exact(x))


def test_unknown_newton_method(params):
    with pytest.raises(UserInputError, match="Newton method 'qr'"):
        MPC(params, 1.0, newton_method="qr")


def test_importing_the_controllers_does_not_import_numba():
    code = "import sys, sumo_acc.controllers; assert 'numba' not in sys.modules, 'numba imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


# --- The buffered state of an actuation delay (docs/mpc.md section "Actuation delay") --------


@pytest.fixture(scope="module", params=[0.0, 0.2, 0.25])
def delayed_data(request, params):
    """A random Newton system of the buffered state (delay 0: the plain 3-state COM)."""
    from sumo_acc.controllers._condensed import delayed_matrices

    n, delay = 30, request.param
    rng = np.random.default_rng(4)
    prob = CondensedProblem(n, params, delay)
    a, b = delayed_matrices(params, delay) if delay else discrete_matrices(params)
    x0 = rng.uniform(-3, 2, prob.nx)
    x0[:2] = rng.uniform([-10, -5], [10, 5])
    u = rng.uniform(params.u_min, params.u_max, n)
    z = prob.M @ u + prob.C @ x0
    q = prob.w * np.tanh(z / 0.1)
    dmat = rng.uniform(1e-3, 2.0, 3 * n)
    free = rng.uniform(size=n) > 0.3
    return prob, a, b, x0, u, z, q, dmat, free


def test_buffered_sweeps_are_the_condensed_products(params, delayed_data):
    prob, a, b, x0, u, z, q, dmat, free = delayed_data
    sc = np.array([1 / params.e_nmax, 1 / params.u_min, 1 / (params.tau * params.j_max)])
    zz, rr = np.empty_like(z), np.empty_like(z)
    f = kernels._rollout_nd(a, b, x0, u, sc, prob.w, params.eps, zz, rr)
    np.testing.assert_allclose(zz, z, rtol=1e-13, atol=1e-13)
    assert f == pytest.approx(prob.cost(u, x0), rel=1e-13)
    grad = np.empty(prob.n)
    kernels._adjoint_nd(a, b, q, sc, grad)
    np.testing.assert_allclose(grad, prob.M.T @ q, rtol=1e-12, atol=1e-13)
    grad = prob.M.T @ q
    h_ff = (prob.M.T @ (dmat[:, None] * prob.M))[np.ix_(free, free)]
    ridge = 1e-12 + 1e-12 * np.diag(h_ff).max()
    assert kernels._ridge_nd(a, b, sc, dmat, free) == pytest.approx(ridge, rel=1e-12)
    d = -grad
    assert kernels._riccati_direction_nd(a, b, sc, dmat, q, free, d)
    np.testing.assert_allclose(d[free], prob._newton_direction(dmat, free, grad), rtol=1e-9)


def test_buffered_kernel_on_the_plain_com_is_the_three_state_kernel(params):
    x0 = np.array([5.0, 5.0, 0.0])
    plain = NewtonSolver(50, params, "riccati")
    nd = NewtonSolver(50, params, "riccati")
    nd._kernel = kernels.riccati_nd_solve
    u_a, _, info_a = plain.solve(x0, tol=1e-9, max_iter=500)
    u_b, _, info_b = nd.solve(x0, tol=1e-9, max_iter=500)
    assert info_a.success and info_b.success
    np.testing.assert_allclose(u_a, u_b, rtol=0, atol=1e-7)
    assert info_a.cost == pytest.approx(info_b.cost, rel=1e-12)


@pytest.mark.parametrize(
    ("delay", "x0"),
    [
        (0.1, [-5.0, 2.5, 2.0]),
        (0.25, [-5.0, 2.5, 2.0]),
        (0.4, [-5.0, 2.5, 2.0]),
        # the buffered recursion stops short here and the dense method finishes the solve
        (0.2, [-2.5, -2.5, 2.0]),
    ],
)
def test_delayed_ipo_riccati_plan_equals_dense(params, delay, x0):
    x0 = np.array(x0)
    a = IPO(params, delay=delay).plan(x0)
    b = IPO(params, delay=delay, newton_method="dense").plan(x0)
    assert a.success and b.success
    assert a.cost == pytest.approx(b.cost, rel=1e-12)


# --- The MPC's whole-step kernel (docs/mpc.md section "Implementations") ---------------------


@pytest.mark.parametrize(("delay", "preview"), [(0.0, False), (0.25, False), (0.0, True)])
def test_whole_step_kernel_is_the_numpy_solve_and_shift(params, delay, preview):
    # NewtonShooting.step, compiled dense (one kernel call: C x0, the iterations, the shifted
    # warm start), against the numpy reference's solve then shifted, bitwise, along a closed
    # loop on the model with disturbances (so the warm-started solves take several iterations)
    n = params.steps(2.5)
    fast = NewtonShooting(n, params, 1e-7, method="dense", compiled=True, delay=delay)
    ref = NewtonShooting(n, params, 1e-7, method="dense", compiled=False, delay=delay)
    rng = np.random.default_rng(5)
    offset = ref.problem.lead_matrix @ rng.uniform(-1, 1, n) if preview else None
    x = np.zeros(ref.problem.nx)
    x[:3] = [-5.0, 2.5, 2.0]
    warm = None
    iterations = []
    for _ in range(8):
        sol, nxt = fast.step(x, warm, offset)
        expected = ref.solve(x, warm, offset)
        assert sol._replace(wall_s=0.0, u=None, dual=None) == expected._replace(
            wall_s=0.0, u=None, dual=None
        )
        np.testing.assert_array_equal(sol.u, expected.u)
        np.testing.assert_array_equal(sol.dual, expected.dual)
        shifted = ref.shifted(expected)
        assert nxt is not None
        np.testing.assert_array_equal(nxt.u, shifted.u)
        np.testing.assert_array_equal(nxt.dual, shifted.dual)
        iterations.append(sol.iterations)
        x = ref.problem.predict(sol.u, x)[1]
        x[:3] += rng.normal(0.0, [0.5, 0.3, 0.2])
        warm = nxt
    assert max(iterations[1:]) >= 2  # the warm-started steps did iterate


def test_whole_step_kernel_as_python_is_the_compiled_kernel(params):
    rng = np.random.default_rng(6)
    solver = NewtonSolver(20, params, "dense", compiled=True)
    x0 = np.array([-5.0, 2.5, 1.0])
    u0 = rng.uniform(params.u_min, params.u_max, 20)
    compiled = solver.step(x0, u0, None, 1e-9, 100)
    solver._step_kernel = kernels.dense_step.py_func  # the kernel's source, run by the interpreter
    plain = solver.step(x0, u0, None, 1e-9, 100)
    assert compiled[2] == plain[2] and compiled[2].iterations > 2 and compiled[5] == plain[5]
    for a, b in zip(compiled[:2] + compiled[3:5], plain[:2] + plain[3:5], strict=True):
        np.testing.assert_array_equal(a, b)


def test_delay_aware_mpc_compiled_is_bitwise_numpy(params):
    # the buffered state (nx > 3) through MPC.act's whole-step path, on a delayed plant
    plant = plant_config("com", delay=0.2)
    got = com_episode(
        MPC(params, 2.5, delay=0.2, compiled=True), [-5, 2.5, 2], plant, params=params
    )
    ref = com_episode(
        MPC(params, 2.5, delay=0.2, compiled=False), [-5, 2.5, 2], plant, params=params
    )
    assert got.summary["solver_failures"] == 0
    assert [r["u"] for r in got.rows] == [r["u"] for r in ref.rows]
    assert got.summary["cost"] == ref.summary["cost"]
