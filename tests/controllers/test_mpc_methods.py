"""The MPC's refined Riccati method ("dense-riccati"): its step, its iterations, and the sections
whose experiment files choose it (docs/mpc.md, "The refined Riccati step", "Choosing a method")."""

import dataclasses

import numpy as np
import pytest

from sumo_acc.batch.parsing import load_batch
from sumo_acc.batch.runner import execute
from sumo_acc.controllers import _newton_kernels as kernels
from sumo_acc.controllers import controller_config, make_controller
from sumo_acc.controllers._condensed import CondensedProblem, discrete_matrices
from sumo_acc.controllers._newton import NewtonSolver
from sumo_acc.errors import UserInputError
from sumo_acc.paths import data_dir

# the sections whose MPC runs a Riccati method, and which (benchmarks/riccati_sections.py)
SWITCHED = {
    "sec4_1_single.toml": "dense-riccati",
    "sec4_2_grids.toml": "dense-riccati",
    "sec4_4_hfm_speeds.toml": "riccati",
    "sec4_5_hfm_cycles.toml": "riccati",
}
CRITERION = 1e-9  # relative closed-loop cost against the dense method (issue 16)


def _mpc_episodes(file, reduced=False):
    spec = load_batch(data_dir("experiments") / file)
    spec = spec.reduced() if reduced else spec
    return [e for e in spec.episodes() if e.controller.kind == "mpc"]


def _with_method(ep, method):
    config = dataclasses.replace(ep.controller.config, newton_method=method)
    return dataclasses.replace(ep, controller=dataclasses.replace(ep.controller, config=config))


def _cost(ep):
    return execute(ep, keep_result=True, raise_errors=True).record["cost"]


@pytest.fixture(scope="module")
def system(params):
    """A random reduced Newton system: the problem, gradient, Hessian weights, free inputs."""
    n = 40
    rng = np.random.default_rng(7)
    prob = CondensedProblem(n, params)
    grad = rng.normal(size=n)
    dmat = rng.uniform(1e-3, 2.0, 3 * n)
    free = rng.uniform(size=n) > 0.3
    return prob, grad, dmat, free


def _scales(params):
    return np.array([1 / params.e_nmax, 1 / params.u_min, 1 / (params.tau * params.j_max)])


def test_riccati_sweeps_solve_any_right_hand_side(params, system):
    prob, grad, dmat, free = system
    a, b = discrete_matrices(params)
    sc = _scales(params)
    ridge = kernels._ridge(a, b, sc, dmat, free)
    h_ff = (prob.M.T @ (dmat[:, None] * prob.M))[np.ix_(free, free)]
    expected = -np.linalg.solve(h_ff + ridge * np.eye(free.sum()), grad[free])
    d = np.zeros(prob.n)
    assert kernels._riccati_sweeps(a, b, sc, dmat, dmat[:0], grad, ridge, free, d)
    np.testing.assert_allclose(d[free], expected, rtol=1e-10, atol=1e-14)
    assert not d[~free].any()  # the active inputs are held


def test_refined_step_is_the_cholesky_step_to_rounding(params, system):
    prob, grad, dmat, free = system
    a, b = discrete_matrices(params)
    idx = np.flatnonzero(free).astype(np.int64)
    d = -grad
    ric = (a, b, _scales(params))
    lib = kernels._scalars()
    kernels._refined_riccati_into(
        kernels.BLAS_LAPACK[0], lib, prob.M, ric, dmat, idx, idx.size, grad, d
    )
    cholesky = prob._newton_direction(dmat, free, grad)
    np.testing.assert_allclose(d[free], cholesky, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(d[~free], -grad[~free])


def test_uncompiled_dense_riccati_runs_the_same_iterations(params):
    x0 = np.array([-5.0, 2.5, 1.0])
    fast = NewtonSolver(20, params, "dense-riccati", compiled=True)
    plain = NewtonSolver(20, params, "dense-riccati", compiled=False)
    (u_a, _, info_a), (u_b, _, info_b) = (s.solve(x0, eps=1e-4) for s in (fast, plain))
    assert info_a.iterations == info_b.iterations > 3 and info_a.status == info_b.status
    np.testing.assert_allclose(u_a, u_b, rtol=0, atol=1e-13)


def test_dense_riccati_needs_a_delay_free_model(params):
    with pytest.raises(UserInputError, match="dense-riccati"):
        make_controller(controller_config("mpc", newton_method="dense-riccati", model_delay=0.2))


def test_unknown_method_in_the_config_is_a_user_error():
    with pytest.raises(UserInputError, match="newton_method"):
        controller_config("mpc", newton_method="qr")


@pytest.mark.parametrize("file", sorted(SWITCHED))
def test_switched_sections_record_the_method(file):
    episodes = _mpc_episodes(file)
    assert episodes
    for ep in episodes:
        assert ep.controller.config.newton_method == SWITCHED[file]
        assert ep.config()["newton_method"] == SWITCHED[file]  # the results' column
        assert make_controller(ep.controller.config)._primary.method == SWITCHED[file]


def test_the_delayed_plant_section_keeps_the_dense_method():
    # section 4.3: Riccati methods move some episode costs beyond 1e-9 (docs/mpc.md)
    episodes = _mpc_episodes("sec4_3_delay.toml")
    assert episodes and all(ep.config()["newton_method"] == "dense" for ep in episodes)


@pytest.mark.parametrize("file", sorted(SWITCHED))
def test_switched_sections_equal_the_dense_method(file):
    # The first HFM cycle in its quick reduction (60 s), three COM episodes whole.
    cycles = "hfm_cycles" in file
    episodes = _mpc_episodes(file, reduced=cycles)
    for ep in episodes[:1] if cycles else episodes[:: max(1, len(episodes) // 3)][:3]:
        dense = _cost(_with_method(ep, "dense"))
        assert abs(_cost(ep) - dense) <= CRITERION * abs(dense), ep.case


def test_dense_riccati_takes_a_preview_offset(params):
    # a known lead acceleration enters as the offset E W (docs/mpc.md "Lead-acceleration preview")
    x0 = np.array([0.5, 0.2, 0.0])
    dense = NewtonSolver(30, params, "dense", compiled=True)
    offset = dense.problem.lead_matrix @ np.full(30, -1.5)
    u_d, _, info_d = dense.solve(x0, offset=offset)
    refined = NewtonSolver(30, params, "dense-riccati", compiled=True)
    u_r, _, info_r = refined.solve(x0, offset=offset)
    assert info_d.success and info_r.success
    np.testing.assert_allclose(u_r, u_d, rtol=0, atol=1e-9)
    assert np.abs(u_d - dense.solve(x0)[0]).max() > 1e-3  # the offset matters
