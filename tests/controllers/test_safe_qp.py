"""The tailored interior point of the constrained MPC (docs/safety.md section 4, "The solver").

Checked against the mathematics (the KKT conditions at its answer, computed here from the
condensed problem's own gradient) and against IPOPT on the same problems, random and binding,
and in closed loop: every step feasible, the inactive case the nominal MPC to the bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from sumo_acc.controllers.mpc import MPC
from sumo_acc.controllers.safe_mpc import MARGIN_TOL, RHO, SafeMPC
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.safety import braking_profile
from sumo_acc.scene import PointLeadScene

P = ACCParams()
TOL_U = 1e-4  # inputs against IPOPT's (tol 1e-9 on a cost whose kinks are eps = 1e-8 wide) [m/s^2]
TOL_COST = 1e-6  # relative cost difference against IPOPT's [-]


def _problems(ctrl: SafeMPC, hard: bool, count: int, seed: int) -> list[tuple]:
    """Steps where the nominal plan breaks the constraint: (xi0, c, nominal plan, its duals)."""
    rng = np.random.default_rng(seed)
    out: list[tuple] = []
    for _ in range(5000):
        ctrl.reset()
        e, ev, a = rng.uniform(-14, 3), rng.uniform(-5, 1), rng.uniform(-2, 1)
        v = rng.uniform(5, 25)
        x = np.array([e, ev, a])
        obs = Observation(x, x, 0.0, v, v + ev, 0.0)
        xi0 = ctrl._model_state(obs.state)
        c = ctrl.margin_offset(obs, xi0)
        nominal = ctrl._primary.solve(xi0, None)
        if ctrl.gap.margins(nominal.u, c).min() >= -MARGIN_TOL or ctrl.gap.feasible(c) != hard:
            continue
        out.append((xi0, c, nominal.u, nominal.dual))
        if len(out) == count:
            return out
    raise AssertionError("too few problems drawn")


@pytest.mark.parametrize("hard", [True, False], ids=["feasible", "infeasible"])
@pytest.mark.parametrize("delay", [None, 0.25])
def test_kkt_conditions_hold_at_the_interior_points_answer(hard: bool, delay: float | None) -> None:
    """Stationarity, primal and dual feasibility and complementarity, from the problem's data."""
    ctrl = SafeMPC(P, horizon=2.0, lead_model="braking", b_lead=4.0, delay=delay)
    cond, gap = ctrl._condensed, ctrl.gap
    for xi0, c, start, y0 in _problems(ctrl, hard, 4, seed=3):
        r = ctrl._ip.solve(xi0, c, hard, start, y0=y0)
        assert r.success, r.status
        margin = gap.margins(r.u, c) + r.slack
        lam_lo, lam_hi = np.maximum(r.lam_box, 0.0), np.maximum(-r.lam_box, 0.0)
        # the solver's scaling (IPOPT's): the penalty's multipliers (rho = 1e4) scale rounding
        scale = max(1.0, float(np.abs(np.r_[r.lam_gap, r.lam_box]).max()) / 100.0)
        stat = cond.gradient(r.u, xi0) - gap.H.T @ r.lam_gap - r.lam_box
        assert np.abs(stat).max() / scale < 1e-8
        assert margin.min() >= -1e-9 and (r.u >= cond.lb).all() and (r.u <= cond.ub).all()
        assert r.lam_gap.min() >= 0
        assert np.abs(r.lam_gap * margin).max() / scale < 1e-8
        assert np.abs(lam_lo * (r.u - cond.lb)).max() / scale < 1e-8
        assert np.abs(lam_hi * (cond.ub - r.u)).max() / scale < 1e-8
        if hard:
            assert not r.slack.any()
        else:  # stationarity in the slack: the gap's multiplier never exceeds the penalty
            assert r.slack.min() >= 0 and r.slack.max() > 0
            assert r.lam_gap.max() <= RHO * (1 + 1e-9)


@pytest.mark.parametrize(
    ("lead_model", "b_lead", "hard", "delay"),
    [
        ("braking", 3.0, True, None),
        ("braking", 6.0, False, None),
        ("constant", 6.0, True, None),
        ("measured", 6.0, True, 0.25),
        ("braking", 6.0, False, 0.25),
    ],
)
def test_interior_point_equals_ipopt(lead_model: str, b_lead: float, hard: bool, delay) -> None:
    """The plan and cost of IPOPT on random active (feasible) and binding (infeasible) steps."""
    ctrl = SafeMPC(P, horizon=3.0, lead_model=lead_model, b_lead=b_lead, delay=delay)
    for xi0, c, start, y0 in _problems(ctrl, hard, 3, seed=7):
        r = ctrl._ip.solve(xi0, c, hard, start, y0=y0)
        ref, slack = ctrl._qp.solve(xi0, c, hard, start, np.zeros(ctrl.n))
        assert r.success and ref.success
        np.testing.assert_allclose(r.u, ref.u, atol=TOL_U)
        np.testing.assert_allclose(r.slack, slack, atol=TOL_U)
        assert abs(r.cost - ref.cost) <= TOL_COST * ref.cost


def _episode(ctrl, brake: tuple[float, float], n: int = 40):
    v0 = 20.0
    lead = braking_profile(v0, brake[1], brake[0], P.dt, n)
    checks: list[float] = []

    class Checked:
        """Records, at every step where the constraint was solved, its worst margin."""

        name = ctrl.name

        def reset(self) -> None:
            ctrl.reset()

        def act(self, obs: Observation) -> float:
            before = ctrl.counters.active_steps - ctrl.counters.infeasible_steps
            xi0 = ctrl._model_state(obs.state)
            c = ctrl.margin_offset(obs, xi0)
            u = ctrl.act(obs)
            if ctrl.counters.active_steps - ctrl.counters.infeasible_steps > before:
                checks.append(float(ctrl.gap.margins(ctrl.last.u, c).min()))
            return u

        def diagnostics(self) -> dict:
            return ctrl.diagnostics()

    with ControlLoop(PointLeadScene(lead, detect_collisions=True), COMPlant(P), P) as loop:
        res = run_episode(Checked(), loop, np.array([0.0, 0.0, 0.0]), v0, n_steps=n)
    return res, checks


@pytest.mark.parametrize("brake", [(0.5, 3.0), (0.5, 6.0)])
def test_every_feasible_step_meets_the_constraint_and_matches_ipopt(brake) -> None:
    """Closed loop on a braking lead: each solved step feasible; the episode IPOPT's."""
    ip = SafeMPC(P, horizon=2.0, lead_model="braking", b_lead=6.0)
    res, margins = _episode(ip, brake)
    assert margins and min(margins) >= -MARGIN_TOL
    assert ip.counters.qp_fallbacks == 0
    ref = SafeMPC(P, horizon=2.0, lead_model="braking", b_lead=6.0, qp_solver="ipopt")
    res_ref, _ = _episode(ref, brake)
    assert res.summary["cost"] == pytest.approx(res_ref.summary["cost"], rel=1e-6)
    assert res.summary["safety_violations"] == res_ref.summary["safety_violations"]


def test_unconstrained_episode_is_the_nominal_mpc_bitwise() -> None:
    """The constraint never binds: every command and state is the nominal MPC's, to the bit."""
    lead = np.zeros(60)
    safe = SafeMPC(P, horizon=2.0, lead_model="constant")
    rows = []
    for ctrl in (safe, MPC(P, horizon=2.0)):
        with ControlLoop(PointLeadScene(lead), COMPlant(P), P) as loop:
            res = run_episode(ctrl, loop, np.array([8.0, 1.0, 0.0]), 20.0, n_steps=60)
        rows.append([[r[k] for k in ("e", "e_v", "a", "u")] for r in res.rows])
    assert safe.counters.active_steps == 0
    assert np.array_equal(np.array(rows[0]), np.array(rows[1]))
