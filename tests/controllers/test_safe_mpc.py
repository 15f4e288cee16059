"""The hard-constrained MPC and IPO (docs/safety.md section 4) against direct simulation."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_acc.controllers.mpc import MPC
from sumo_acc.controllers.safe_mpc import MARGIN_TOL, SafeIPO, SafeMPC
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.safety import SafetyParams, braking_profile, lead_model_accel, safety_gap
from sumo_acc.scene import PointLeadScene

P = ACCParams()
H = 2.0  # short horizons keep the tests fast [s]


def _obs(e: float, ev: float, v: float, a: float = 0.0, a_lead: float = 0.0) -> Observation:
    x = np.array([e, ev, a])
    return Observation(x, x, 0.0, v, v + ev, a_lead)


@pytest.mark.parametrize("delay", [None, 0.25])
def test_margins_equal_a_simulation_and_braking_never_shrinks_them(delay: float | None) -> None:
    """m = H U + c is the simulated gap margin; every entry of H is <= 0 (the feasibility test)."""
    ctrl = SafeMPC(P, horizon=H, lead_model="braking", b_lead=6.0, delay=delay)
    assert ctrl.gap.monotone
    obs = _obs(-3.0, -2.0, 15.0, 0.5)
    xi0 = ctrl._model_state(obs.state)
    c = ctrl.margin_offset(obs, xi0)
    u = np.random.default_rng(1).uniform(P.u_min, P.u_max, ctrl.n)
    lead = lead_model_accel("braking", obs.v_lead, 0.0, 6.0, P.dt, ctrl.n)
    plant = COMPlant(P, delay=delay or 0.0)
    scene = PointLeadScene(lead)
    with ControlLoop(scene, plant, P) as loop:
        loop.reset(obs.state, obs.v_ego, 0, 0)
        margins = []
        for k in range(ctrl.n):
            loop.step(float(u[k]))
            assert loop.lead is not None
            margins.append(loop.lead.gap - float(safety_gap(np.array(loop.ego.v), ctrl.sp)))
    np.testing.assert_allclose(ctrl.gap.margins(u, c), margins, atol=1e-9)


def test_inactive_constraint_is_the_nominal_mpc() -> None:
    obs = _obs(5.0, 2.0, 20.0)
    safe, nominal = SafeMPC(P, horizon=H, lead_model="constant"), MPC(P, horizon=H)
    assert safe.act(obs) == nominal.act(obs)
    assert safe.counters.active_steps == 0


def test_feasible_active_step_meets_the_constraint_without_slack() -> None:
    ctrl = SafeMPC(P, horizon=H, lead_model="braking", b_lead=3.0)
    obs = _obs(-2.0, -1.0, 10.0)  # nominal plan breaks the margin, braking can keep it
    xi0 = ctrl._model_state(obs.state)
    c = ctrl.margin_offset(obs, xi0)
    nominal = MPC(P, horizon=H)
    nominal.act(obs)
    assert nominal.last is not None and ctrl.gap.margins(nominal.last.u, c).min() < 0
    assert ctrl.gap.feasible(c)
    ctrl.act(obs)
    sol = ctrl.last
    assert sol is not None and sol.success
    assert ctrl.gap.margins(sol.u, c).min() >= -MARGIN_TOL
    assert ctrl.counters.active_steps == 1 and ctrl.counters.infeasible_steps == 0
    # optimality within the feasible set: no cheaper than the unconstrained plan, and no
    # dearer than the feasible all-brake plan
    cost = ctrl._condensed.cost
    assert cost(nominal.last.u, xi0) <= sol.cost + 1e-9
    assert sol.cost <= cost(ctrl.gap.lb, xi0) + 1e-9


def test_infeasible_step_is_counted_with_a_positive_slack() -> None:
    ctrl = SafeMPC(P, horizon=H, lead_model="braking", b_lead=8.0)
    obs = _obs(-15.0, -5.0, 20.0)  # gap 7.5 m, closing at 5 m/s, the lead braking at 8
    xi0 = ctrl._model_state(obs.state)
    assert not ctrl.gap.feasible(ctrl.margin_offset(obs, xi0))
    u = ctrl.act(obs)
    assert ctrl.counters.infeasible_steps == 1 and ctrl.counters.slack_max > 0
    assert u == pytest.approx(P.u_min, abs=1e-6)  # least violation: brake as hard as possible


def test_constrained_ipo_is_exact_and_safe_against_the_known_lead() -> None:
    n = 60
    v0, brake = 15.0, (1.0, 3.0)
    ipo = SafeIPO(P, n_steps=n, lead_brake=brake, sp=SafetyParams())
    profile = braking_profile(v0, brake[1], brake[0], P.dt, n)
    with ControlLoop(PointLeadScene(profile, detect_collisions=True), COMPlant(P), P) as loop:
        res = run_episode(ipo, loop, np.array([0.0, 0.0, 0.0]), v0, n_steps=n)
    assert ipo.result is not None and ipo.result.success
    assert res.summary["cost"] == pytest.approx(ipo.result.cost, rel=1e-9)
    assert res.summary["safety_violations"] == 0
    assert ipo.counters.infeasible_steps == 0
