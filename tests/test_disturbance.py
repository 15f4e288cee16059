"""The seeded OU lead acceleration (docs/mpc.md section "Robust MPC") and its batch option."""

from pathlib import Path

import numpy as np
import pytest

from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers.linear import LinearACC, LinearACCConfig
from sumo_acc.disturbance import OUConfig, lead_rng, ou_lead_profile, ou_paths
from sumo_acc.errors import UserInputError
from sumo_acc.plants.com import COMConfig


@pytest.mark.parametrize("std,tau", [(0.5, 2.0), (1.2, 0.5)])
def test_ou_stationary_std_and_correlation(std, tau):
    cfg, dt, lag = OUConfig(std, tau), 0.1, 5
    paths = ou_paths(cfg, 400, dt, np.random.default_rng(1), np.zeros(4000))
    tail = paths[:, 200:]  # 200 steps = 10 s >= 5 tau: stationary
    n = tail.size
    se = std * np.sqrt(2.0 / n) * 10  # loose: the samples along a path are correlated
    assert abs(tail.std() - std) < se + 0.02 * std
    rho = np.mean(tail[:, lag:] * tail[:, :-lag]) / tail.var()
    assert rho == pytest.approx(np.exp(-lag * dt / tau), abs=0.02)
    one = ou_paths(cfg, 300, dt, np.random.default_rng(2), None)
    assert one.shape == (1, 300) and np.isfinite(one).all()


def test_ou_from_given_accelerations_starts_there():
    a0 = np.array([-1.0, 0.0, 2.0])
    paths = ou_paths(OUConfig(0.0, 1.0), 20, 0.1, np.random.default_rng(0), a0)
    np.testing.assert_allclose(paths[:, 0], a0)
    np.testing.assert_allclose(paths[:, 5], a0 * np.exp(-0.5))  # std 0: the mean's decay


def test_ou_lead_profile_is_seeded_and_never_reverses():
    cfg = OUConfig(2.0, 3.0)
    a = ou_lead_profile(cfg, 600, 0.1, seed=7, v0=3.0)
    assert np.array_equal(a, ou_lead_profile(cfg, 600, 0.1, seed=7, v0=3.0))
    assert not np.array_equal(a, ou_lead_profile(cfg, 600, 0.1, seed=8, v0=3.0))
    assert np.min(3.0 + np.cumsum(a) * 0.1) >= -1e-12
    assert (a < 0).any() and (a > 0).any()
    assert not np.array_equal(lead_rng(1).random(3), np.random.default_rng(1).random(3))


@pytest.mark.parametrize("bad", [{"std": -1.0}, {"tau": 0.0}, {"std": "big"}])
def test_bad_ou_settings_are_refused(bad):
    with pytest.raises(UserInputError, match="lead OU"):
        OUConfig(**bad)


def test_com_kind_draws_the_ou_lead_from_the_episode_seed(params):
    kind = SCENARIO_KINDS["com"]
    table = {"name": "ou", "x0": [0.0, 0.0, 0.0], "v0": 20.0, "lead_ou": {"std": 0.8, "tau": 1.5}}
    (case,) = kind.expand(table, "ou", Path("."), params)
    assert case.config()["lead_accel"] == "ou(std=0.8,tau=1.5)"
    ctrl = LinearACC(params, LinearACCConfig())
    runs = [kind.episode(case, ctrl, COMConfig(), params, s).summary["cost"] for s in (1, 1, 2)]
    assert runs[0] == runs[1] != runs[2]
    with pytest.raises(UserInputError, match="at most one"):
        kind.expand({**table, "lead_accel": 0.1}, "ou", Path("."), params)
    with pytest.raises(UserInputError, match="ou: lead OU std"):
        kind.expand({**table, "lead_ou": {"std": -2}}, "ou", Path("."), params)
