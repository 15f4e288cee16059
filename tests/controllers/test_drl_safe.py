"""The DRL safety filter (docs/safety.md section 7): exact when inactive, feasible and minimal."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from sumo_acc.controllers import make_controller
from sumo_acc.controllers.drl import DRLController
from sumo_acc.controllers.drl_safe import DRLSafe, DRLSafeConfig
from sumo_acc.controllers.safe_mpc import MARGIN_TOL
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.safety import braking_profile
from sumo_acc.scene import PointLeadScene

P = ACCParams()
H = 2.0  # short horizons keep the tests fast [s]


def _obs(e: float, ev: float, v: float, a: float = 0.0, a_lead: float = 0.0) -> Observation:
    x = np.array([e, ev, a])
    return Observation(x, x, 0.0, v, v + ev, a_lead)


def _filter(**kw: object) -> DRLSafe:
    config = DRLSafeConfig(horizon=H, **kw)  # type: ignore[arg-type]
    return DRLSafe(DRLController(None, P), P, config)


def _qp_first_input(f: DRLSafe, u_drl: float, c: np.ndarray) -> float:
    """min (u_0 - u_drl)^2 s.t. H U + c >= 0 and the input bounds, over all n inputs (IPOPT)."""
    n = f.n
    u = ca.SX.sym("u", n)
    nlp = {"x": u, "f": (u[0] - u_drl) ** 2, "g": ca.mtimes(ca.DM(f.gap.H), u) + c}
    opts = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-12}
    solver = ca.nlpsol("filter_qp", "ipopt", nlp, opts)
    sol = solver(x0=np.full(n, P.u_min), lbx=P.u_min, ubx=P.u_max, lbg=0.0, ubg=np.inf)
    assert solver.stats()["success"]
    return float(np.asarray(sol["x"]).reshape(-1)[0])


def _binding_obs(f: DRLSafe) -> tuple[Observation, np.ndarray]:
    """A closing state whose constraint admits first inputs up to a bound in (u_min, 0)."""
    for e in np.arange(-8.0, 6.0, 0.25):
        obs = _obs(float(e), -2.0, 15.0, 0.5, a_lead=-2.0)
        c = f.margin_offset(obs)
        if P.u_min + 0.5 < f.bound.project(P.u_max, c, MARGIN_TOL).bound < 0.0:
            return obs, c
    raise AssertionError("no binding state in the scan")


@pytest.mark.parametrize("lead_model", ["constant", "measured", "braking"])
def test_inactive_constraint_returns_the_drl_command_exactly(lead_model: str) -> None:
    """Steady following far from the safety gap: every step is the agent's own command."""
    safe = make_controller(DRLSafeConfig(horizon=H, lead_model=lead_model, b_lead=2.0), P)
    drl = DRLController(None, P)
    runs = []
    for ctrl in (safe, drl):
        with ControlLoop(PointLeadScene(None), COMPlant(P), P) as loop:
            runs.append(run_episode(ctrl, loop, np.array([4.0, 1.0, 0.0]), 20.0))
    np.testing.assert_array_equal(*(np.array([r["u"] for r in run.rows]) for run in runs))
    assert safe.diagnostics()["filter_interventions"] == 0


@pytest.mark.parametrize("delay", [None, 0.15, 0.3])
@pytest.mark.parametrize("lead_model", ["braking", "measured"])
def test_active_filter_is_feasible_and_the_qp_optimum(delay: float | None, lead_model: str) -> None:
    """The corrected command keeps every margin with the all-brake continuation, binds one
    margin (KKT: u_drl - u = lambda a_k with lambda >= 0) and equals the full QP's first input."""
    f = _filter(lead_model=lead_model, b_lead=4.0, model_delay=delay)
    _, c = _binding_obs(f)
    for u_drl in (P.u_max, 0.5, -1.0, -2.9):
        proj = f.bound.project(u_drl, c, MARGIN_TOL)
        assert proj.feasible
        plan = np.concatenate([[proj.u], f.gap.lb[1:]])
        margins = f.gap.margins(plan, c)
        assert margins.min() >= -1e-9
        assert proj.u == pytest.approx(_qp_first_input(f, u_drl, c), abs=1e-6)
        if proj.u < u_drl:  # active: one reached margin is zero, its multiplier >= 0
            k = int(np.argmin(np.where(f.bound.reach, margins, np.inf)))
            assert margins[k] == pytest.approx(0.0, abs=1e-9)
            assert (u_drl - proj.u) / f.bound.a[k] >= 0.0
        else:
            assert proj.u == u_drl


def test_an_active_step_is_counted_and_minimal_for_the_agent() -> None:
    """Behind a lead braking at 6 m/s^2 the filter corrects the agent, never by more than needed."""
    f = _filter(lead_model="braking", b_lead=6.0)
    lead = braking_profile(20.0, 6.0, 0.5, P.dt, P.n_steps)
    with ControlLoop(PointLeadScene(lead), COMPlant(P), P) as loop:
        run_episode(f, loop, np.array([0.0, 0.0, 0.0]), 20.0)
    d = f.diagnostics()
    assert d["filter_interventions"] > 0
    assert 0 < d["filter_correction_max"] <= P.u_max - P.u_min


def test_infeasible_step_brakes_at_u_min() -> None:
    """Already inside the safety gap and closing: no plan keeps it, the filter brakes fully."""
    f = _filter(lead_model="braking", b_lead=6.0)
    obs = _obs(-20.0, -8.0, 20.0)
    assert f.act(obs) == P.u_min
    assert f.counters.infeasible_steps == 1


@pytest.mark.parametrize(
    ("kw", "word"),
    [({"b_lead": 0.0}, "b_lead"), ({"horizon": -1.0}, "horizon"), ({"d_min": -1.0}, "d_min")],
)
def test_bad_config_is_a_user_input_error(kw: dict[str, float], word: str) -> None:
    with pytest.raises(UserInputError, match=word):
        DRLSafeConfig(**kw)  # type: ignore[arg-type]
