"""The CACC-MPC: the lead preview in the condensed problem, KKT, fallback, the plan's motion."""

import numpy as np
import pytest

from sumo_acc.controllers.cacc_mpc import CACCMPCConfig
from sumo_acc.controllers.cacc_mpc_solver import CACCMPC
from sumo_acc.controllers.mpc import MPC
from sumo_acc.errors import UserInputError
from sumo_acc.model import com_step, cost_terms
from sumo_acc.observation import Observation, V2VMessage
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.com import COMPlant


def test_cost_with_preview_is_the_simulated_cost(params):
    """The augmented offset [C, D] [x0; W] gives the cost of the COM driven by u and a_lead."""
    ctrl = CACCMPC(params, CACCMPCConfig(horizon=2.0))
    rng = np.random.default_rng(1)
    n = ctrl.n
    x0, u, w = rng.normal(size=3), rng.uniform(-2, 2, n), rng.normal(size=n)
    total, x = 0.0, x0
    for k in range(n):
        total += sum(cost_terms(x[0], u[k], x[2], params))
        x = np.asarray(com_step(x, u[k], params, a_lead=w[k]))
    assert ctrl.problem.cost(u, np.concatenate([x0, w])) == pytest.approx(total, rel=1e-12)


def test_solution_is_kkt_and_without_message_is_the_mpc(params):
    ctrl = CACCMPC(params, CACCMPCConfig(horizon=3.0))
    x = np.array([3.0, -1.0, 0.2])
    u0 = ctrl.act(Observation(x, x, 0.0))
    assert ctrl.diagnostics()["fallback_steps"] == 1
    mpc = MPC(params, horizon=3.0, newton_method="dense", compiled=False)
    assert u0 == pytest.approx(mpc.act(Observation(x, x, 0.0)), abs=1e-6)
    # with a preview: projected gradient below the tolerance (first-order KKT)
    msg = V2VMessage(0.0, -1.0, -1.5, np.full(30, -1.5))
    ctrl.act(Observation(x, x, 0.1, v2v=msg))
    xa = np.concatenate([x, ctrl.last_preview])
    u = ctrl.last_u
    g = ctrl.problem.gradient(u, xa)
    pg = u - np.clip(u - g, params.u_min, params.u_max)
    assert np.abs(pg).max() < 1e-6
    assert ctrl.last_preview.min() < -1.0  # the braking predecessor is seen


def test_preview_is_the_predecessor_plants_motion(params):
    """The plan's mean accelerations are the COM predecessor's speed changes over each step."""
    ctrl = CACCMPC(params, CACCMPCConfig(horizon=2.0, plan_trust=2.0))
    plan = np.linspace(-2.0, 1.0, 40)
    plant = COMPlant(params)
    ego = plant.reset(EgoState(0.0, 20.0, 0.3))
    speeds = [ego.v]
    for u in plan:
        speeds.append(plant.step(float(u)).v)
    mean = np.diff(speeds) / params.dt
    age = 3  # the message was sent 3 steps ago: the preview starts at its step 3
    msg = V2VMessage(1.0, 0.3, plan[0], plan)
    w = ctrl.preview(msg, 1.0 + age * params.dt)
    np.testing.assert_allclose(w, mean[age : age + ctrl.n], atol=1e-12)
    planless = ctrl.preview(V2VMessage(1.0, -0.7, -0.7), 1.0)
    assert np.all(planless[:10] == -0.7) and np.all(planless[10:] == 0.0)  # hold 1 s
    assert not ctrl.preview(msg, 2.0).any()  # older than max_age: no preview
    trusting = CACCMPC(params, CACCMPCConfig(horizon=2.0, plan_trust=0.5))
    part = trusting.preview(msg, 1.0 + age * params.dt)
    np.testing.assert_allclose(part[:5], mean[age : age + 5], atol=1e-12)
    assert not part[5:].any()  # beyond plan_trust: the paper's a_lead = 0


def _platoon_ratio(params, trust: float, n: int = 5) -> tuple[float, int]:
    """The largest string ratio of N CACC-MPC cars behind the study's 2 m/s dip, saturations."""
    from dataclasses import replace

    from sumo_acc.batch.platoon_kind import saturated
    from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
    from sumo_acc.platoon.disturbance import LeadDisturbance
    from sumo_acc.sensor import SensorConfig

    p = replace(params, episode_s=30.0)
    lead = LeadDisturbance("dip", depth=2.0, start=5.0, length=6.0)
    cfg = CACCMPCConfig(horizon=5.0, plan_trust=trust)
    ctrls = [CACCMPC(p, cfg) for _ in range(n)]
    scene = ComPlatoonScene(n, lead.accelerations(20.0, p.dt, p.n_steps))
    with PlatoonLoop(scene, ctrls, [COMPlant(p) for _ in range(n)], p, SensorConfig()) as loop:
        res = run_platoon(loop, (0.0, 0.0, 0.0), 20.0)
    sat = sum(saturated(u, p) for u in res.columns["u"])
    return res.summary["string_ratio_max"], sat


def test_following_the_whole_stale_plan_amplifies_down_the_string(params):
    """The mechanism of docs/platoons.md 6.2 "Plan trust": the plan's far end is stale.

    Each car replans every step as news from further up arrives, so what it broadcast for
    seconds ahead is not what it will do; a follower that acts on the whole plan amplifies
    the spacing error (ratio > 1), one that follows only its first second does not. Both runs
    stay unsaturated, so the difference is the preview, not the input bounds.
    """
    whole, sat_whole = _platoon_ratio(params, trust=5.0)
    first, sat_first = _platoon_ratio(params, trust=CACCMPCConfig().plan_trust)
    assert sat_whole == sat_first == 0
    assert whole > 1.0 >= first


def test_config_errors():
    with pytest.raises(UserInputError, match="CACCMPCConfig.horizon must be > 0"):
        CACCMPCConfig(horizon=0.0)
    with pytest.raises(UserInputError, match="CACCMPCConfig.max_age"):
        CACCMPCConfig(max_age=-1.0)
