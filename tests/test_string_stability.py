"""String stability: empirical ratios, transfer functions, the analytic condition, a simulation."""

import numpy as np
import pytest

from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.string_stability import (
    acc_string_stable,
    acc_transfer,
    discrete_acc_transfer,
    frequency_grid,
    peak_errors,
    peak_gain,
    ploeg_transfer,
    simulate_platoon,
    sinusoid_amplitude,
    sinusoid_lead,
    spacing_error_ratios,
    speed_deviation_ratios,
    speed_error_ratios,
    string_stability,
)

W = frequency_grid(100.0)
STABLE_TOL = 1e-9  # |G(0)| = 1 exactly; the grid's lowest point sits below it by rounding


def _sup(g: np.ndarray) -> float:
    return peak_gain(W, g)[0]


# --- empirical measures -------------------------------------------------------------------


@pytest.mark.parametrize("r", [0.5, 1.0, 1.3])
def test_geometric_platoon_gives_its_ratio(r):
    t = np.linspace(0.0, 10.0, 501)
    shape = np.sin(t) * np.exp(-0.1 * t)
    e = np.vstack([np.full_like(t, np.nan)] + [r**i * shape for i in range(1, 6)])
    np.testing.assert_allclose(spacing_error_ratios(t, e), r, rtol=1e-12)
    v = 20.0 + np.vstack([r**i * shape for i in range(6)]).cumsum(axis=0)
    # v_i - v_{i-1} = r^i shape: the speed-error ratio is r as well
    np.testing.assert_allclose(speed_error_ratios(v), r, rtol=1e-12)
    res = string_stability(t, e, v)
    assert res.stable == (r <= 1.0)
    assert res.largest == pytest.approx(r)
    np.testing.assert_allclose(peak_errors(e), r ** np.arange(1, 6) * np.abs(shape).max())


def test_worst_car_is_the_one_that_amplifies():
    t = np.linspace(0.0, 10.0, 201)
    gains = [np.nan, 1.0, 0.9, 0.8, 1.2, 1.0]  # car 4 amplifies car 3's error
    e = np.vstack(
        [np.full_like(t, np.nan)] + [np.prod(gains[1 : i + 1]) * np.sin(t) for i in range(1, 6)]
    )
    v = 20.0 + np.zeros((6, t.size))
    res = string_stability(t, e, v)
    assert res.worst_car == 4 and not res.stable


def test_bad_platoon_inputs_are_named(params):
    with pytest.raises(UserInputError, match="n_cars"):
        simulate_platoon(np.zeros(3), np.ones(3), 0, params)
    with pytest.raises(UserInputError, match="equal length"):
        simulate_platoon(np.zeros(3), np.ones(4), 2, params)


def test_bad_shapes_are_named():
    with pytest.raises(UserInputError, match="e must have shape"):
        spacing_error_ratios(np.arange(3.0), np.zeros(3))
    with pytest.raises(UserInputError, match="samples"):
        spacing_error_ratios(np.arange(3.0), np.zeros((4, 5)))


# --- the analytic condition of docs/platoons.md section 2.1 --------------------------------


def test_analytic_condition_matches_the_computed_peak():
    rng = np.random.default_rng(1)
    verdicts = []
    for _ in range(120):
        config = LinearACCConfig(
            k_e=rng.uniform(0.05, 2.0), k_v=rng.uniform(0.0, 3.0), k_a=rng.uniform(-1.0, 0.5)
        )
        t_g, tau = rng.uniform(0.2, 2.0), rng.uniform(0.05, 0.6)
        peak = _sup(acc_transfer(W, config, t_g, tau))
        verdicts.append(acc_string_stable(config, t_g, tau))
        assert verdicts[-1] == (peak <= 1.0 + STABLE_TOL)
    assert 0 < sum(verdicts) < len(verdicts)  # both outcomes were exercised


@pytest.mark.parametrize("lam", [0.05, 0.4, 2.0])
@pytest.mark.parametrize("tau", [0.1, 0.4])
def test_rajamani_time_gap_needs_twice_the_lag(lam, tau):
    for t_g, stable in ((2.05 * tau, True), (1.95 * tau, False)):
        config = LinearACCConfig.rajamani(t_g, lam)
        assert acc_string_stable(config, t_g, tau) is stable
        assert (_sup(acc_transfer(W, config, t_g, tau)) <= 1 + STABLE_TOL) is stable


def test_default_gains_are_string_stable_on_the_paper_problem(params):
    assert _sup(acc_transfer(W, LinearACCConfig(), params.t_g, params.tau)) <= 1 + STABLE_TOL
    wd = frequency_grid(np.pi / params.dt)
    assert _sup(discrete_acc_transfer(wd, LinearACCConfig(), params)) <= 1 + STABLE_TOL


# --- discrete vs continuous, delays, CACC -------------------------------------------------


@pytest.mark.parametrize(
    "n_delay, ff_gain, n_comm", [(0, 0.0, 0), (100, 0.0, 0), (0, 1.0, 0), (50, 1.0, 100)]
)
def test_sampled_loop_tends_to_the_continuous_one(n_delay, ff_gain, n_comm):
    fine = ACCParams(dt=0.001)
    config = LinearACCConfig(k_e=0.2, k_v=0.7, k_a=-0.35)
    w = np.array([0.05, 0.3, 1.0, 3.0])
    gd = discrete_acc_transfer(w, config, fine, n_delay, ff_gain, n_comm)
    gc = acc_transfer(w, config, fine.t_g, fine.tau, n_delay * fine.dt, ff_gain, n_comm * fine.dt)
    np.testing.assert_allclose(gd, gc, rtol=5e-3, atol=5e-4)


def test_actuation_delay_breaks_string_stability(params):
    config = LinearACCConfig()
    gains = [_sup(acc_transfer(W, config, params.t_g, params.tau, delay=d)) for d in (0, 0.6, 0.9)]
    assert gains[0] <= 1 + STABLE_TOL < gains[1] < gains[2]


def test_ploeg_ideal_cacc_is_the_time_gap_filter():
    h = 0.5
    np.testing.assert_allclose(ploeg_transfer(W, h, 0.1), 1 / (1 + 1j * W * h), rtol=1e-10)


def test_ploeg_cacc_needs_a_larger_time_gap_with_communication_delay():
    peaks = [_sup(ploeg_transfer(W, h, 0.1, comm_delay=0.2)) for h in (0.3, 0.5, 0.7, 1.5)]
    assert all(a > b for a, b in zip(peaks, peaks[1:-1], strict=False))
    assert peaks[0] > 1 + STABLE_TOL and peaks[-1] <= 1 + STABLE_TOL


def test_acceleration_feed_forward_stabilises_the_string():
    h, tau = 0.5, 0.1
    config = LinearACCConfig(k_e=0.2, k_v=0.7, k_a=-0.7 * h)  # Ploeg's PD gains on e and de/dt
    assert not acc_string_stable(config, h, tau)
    cacc = _sup(acc_transfer(W, config, h, tau, ff_gain=1.0, comm_delay=0.1))
    assert cacc <= 1 + STABLE_TOL


# --- simulation of N = 5 COM cars ----------------------------------------------------------


@pytest.mark.parametrize("w, rel", [(0.1, 0.01), (0.5, 0.02), (1.5, 0.07)])
@pytest.mark.parametrize("n_delay", [0, 2])
def test_simulated_platoon_amplitude_ratio_is_the_transfer_gain(w, rel, n_delay):
    params = ACCParams(episode_s=250.0)
    config = LinearACCConfig()
    t = np.arange(params.n_steps) * params.dt
    lead_s, lead_v = sinusoid_lead(t, 20.0, 0.2, w)
    run = simulate_platoon(lead_s, lead_v, 5, params, config, delay=n_delay * params.dt)
    assert run.saturated == 0
    late = t >= 150.0  # transients (slowest mode 1/lambda = 10 s) long gone
    amp = sinusoid_amplitude(t[late], run.v[:, late], w)
    measured = amp[1:] / amp[:-1]
    gd = abs(discrete_acc_transfer(np.array([w]), config, params, n_delay)[0])
    theta = n_delay * params.dt
    gc = abs(acc_transfer(np.array([w]), config, params.t_g, params.tau, theta)[0])
    # holding the command acts like half a step of extra delay (docs/platoons.md section 2.2)
    g_half = abs(acc_transfer(np.array([w]), config, params.t_g, params.tau, theta + params.dt / 2))
    # followers of followers see a COM car's samples: exactly the sampled loop's gain
    np.testing.assert_allclose(measured[1:], gd, rtol=1e-5)
    np.testing.assert_allclose(measured, gc, rtol=rel)
    np.testing.assert_allclose(measured, g_half[0], rtol=2e-3)


def test_unstable_gains_amplify_a_speed_dip_down_the_platoon():
    params = ACCParams(episode_s=120.0)
    t = np.arange(params.n_steps) * params.dt
    dip = np.where((t > 5) & (t < 15), 0.5 * (1 - np.cos(2 * np.pi * (t - 5) / 10)), 0.0)
    lead_v = 20.0 - dip
    lead_s = np.concatenate([[0.0], np.cumsum(0.5 * (lead_v[1:] + lead_v[:-1]) * params.dt)])
    for config, stable in ((LinearACCConfig(), True), (LinearACCConfig.milanes_shladover(), False)):
        run = simulate_platoon(lead_s, lead_v, 5, params, config)
        assert run.saturated == 0
        res = string_stability(run.t, run.e, run.v)
        assert acc_string_stable(config, params.t_g, params.tau) is stable
        assert bool(speed_deviation_ratios(run.v).max() <= 1.0) is stable
        assert res.stable is stable


@pytest.mark.parametrize("w", [0.1, 0.5])
def test_measured_gain_of_the_linear_acc_is_its_transfer_function(w: float) -> None:
    """The sinusoid fit of simulated speeds recovers |G_d(jw)| of the sampled loop."""
    from sumo_acc.controllers.linear import LinearACC
    from sumo_acc.string_stability import measured_gain

    params = ACCParams()
    config = LinearACCConfig(k_e=0.3, k_v=0.6, k_a=0.0)  # |G_d| > 1 at 0.1 rad/s, < 1 at 0.5
    gains, saturated = measured_gain([LinearACC(params, config) for _ in range(2)], w, params)
    expected = abs(discrete_acc_transfer(np.array([w]), config, params)[0])
    assert saturated == 0
    assert gains == pytest.approx([expected, expected], rel=1e-3)


def test_simulate_platoon_with_given_controllers_is_the_default_run() -> None:
    from sumo_acc.controllers.linear import LinearACC

    params = ACCParams()
    t = np.arange(200) * params.dt
    s, v = sinusoid_lead(t, 20.0, 1.0, 0.5)
    default = simulate_platoon(s, v, 3, params)
    given = simulate_platoon(s, v, 3, params, controllers=[LinearACC(params) for _ in range(3)])
    np.testing.assert_array_equal(default.v, given.v)
    np.testing.assert_array_equal(default.u, given.u)
    assert given.saturated == default.saturated
    with pytest.raises(UserInputError, match="controllers has 2 entries, n_cars is 3"):
        simulate_platoon(s, v, 3, params, controllers=[LinearACC(params)] * 2)


def test_local_gains_of_the_linear_acc_are_its_gains() -> None:
    from sumo_acc.controllers.linear import LinearACC
    from sumo_acc.string_stability import local_gains

    config = LinearACCConfig(k_e=0.3, k_v=0.6, k_a=-0.2)
    u0, gains = local_gains(LinearACC(ACCParams(), config), (1.0, 0.5, 0.2))
    assert u0 == pytest.approx(0.3 * 1.0 + 0.6 * 0.5 - 0.2 * 0.2, abs=1e-12)
    assert gains.gains == pytest.approx(config.gains, abs=1e-9)


def test_drl_small_signal_response_is_its_local_linear_law() -> None:
    """The shipped actor's measured |G| at a 2 cm/s lead sinusoid is that of its Jacobian law."""
    from sumo_acc.controllers import controller_config, make_controller
    from sumo_acc.string_stability import local_gains, measured_gain

    params = ACCParams()
    drl = make_controller(controller_config("drl"), params)
    u0, law = local_gains(drl)
    assert abs(u0) < 1e-6  # the actor's equilibrium command is 0
    for w in (0.1, 0.5):
        gains, saturated = measured_gain([drl], w, params, amplitude=0.02)
        expected = abs(discrete_acc_transfer(np.array([w]), law, params)[0])
        assert saturated == 0 and gains[0] == pytest.approx(expected, rel=2e-3)
