"""Safety and comfort metrics against closed-form answers (docs/safety.md)."""

import math

import numpy as np
import pytest

from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.experiment import com_episode
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMPlant
from sumo_acc.safety import SafetyParams, iso_excess, safety_metrics, time_to_collision
from sumo_acc.scene import PointLeadScene

DT = 0.1


def test_ttc_is_gap_over_closing_speed_and_infinite_when_opening():
    gap = np.array([30.0, 20.0, 10.0, 10.0])
    v_rel = np.array([5.0, 4.0, 0.0, -1.0])
    np.testing.assert_array_equal(time_to_collision(gap, v_rel), [6.0, 5.0, math.inf, math.inf])


def test_closing_at_constant_speed():
    # ego at 20 m/s closes on a 15 m/s lead from 40 m: gap(t) = 40 - 5 t
    t = np.arange(0, 6, DT)
    gap = 40.0 - 5.0 * t
    v_ego, v_lead = np.full_like(t, 20.0), np.full_like(t, 15.0)
    m = safety_metrics(gap, v_ego, v_lead, np.zeros_like(t), DT)
    assert m["gap_min"] == pytest.approx(gap[-1])
    assert m["ttc_min"] == pytest.approx(gap[-1] / 5.0)
    # TTC < 3 s  <=>  gap < 15 m  <=>  t > 5 s
    assert m["ttc_below_s"] == pytest.approx(np.count_nonzero(gap < 15.0) * DT)
    assert m["thw_min"] == pytest.approx(gap[-1] / 20.0)
    sp = SafetyParams()
    below = gap < sp.d_min + sp.t_min * 20.0
    assert m["safety_violations"] == np.count_nonzero(below)
    assert m["safety_margin_min"] == pytest.approx(gap[-1] - (sp.d_min + sp.t_min * 20.0))
    assert m["decel_peak"] == 0.0 and m["jerk_peak"] == 0.0


@pytest.mark.parametrize(
    ("v", "decel", "limit"), [(25.0, 4.0, 3.5), (3.0, 4.0, 5.0), (12.5, 4.0, 4.25)]
)
def test_iso_deceleration_limit_interpolates_in_speed(v, decel, limit):
    n = 40
    d_excess, j_excess = iso_excess(np.full(n, v), np.full(n, -decel), DT)
    assert d_excess == pytest.approx(decel - limit)
    assert j_excess == pytest.approx(0.0 - np.interp(v, (5, 20), (5.0, 2.5)))


def test_iso_jerk_is_the_one_second_drop_of_acceleration():
    a = -3.0 * DT * np.arange(30)  # deceleration rising at 3 m/s^3
    _, j_excess = iso_excess(np.full(30, 25.0), a, DT)
    assert j_excess == pytest.approx(3.0 - 2.5)
    assert all(math.isnan(x) for x in iso_excess(np.full(5, 25.0), np.zeros(5), DT))


def test_bad_threshold():
    with pytest.raises(UserInputError, match="t_min"):
        SafetyParams(t_min=-1.0)


def test_episode_summary_carries_the_metrics_of_its_log():
    res = com_episode(MPCConfig(), [-5.0, -5.0, 0.0])
    tr, s = res.trajectory, res.summary
    assert s["gap_min"] == pytest.approx(tr["gap"].min())
    assert s["decel_peak"] == pytest.approx(max(0.0, -tr["a"].min()))
    assert s["jerk_peak"] == pytest.approx(np.abs(np.diff(tr["a"])).max() / DT)
    assert math.isnan(s["impact_speed"])


class _Coast:
    name = "coast"

    def reset(self):
        pass

    def act(self, state):
        return 0.0

    def diagnostics(self):
        return {}


def test_collision_reports_the_closing_speed_at_impact():
    p = ACCParams()
    scene = PointLeadScene(lambda t: -6.0 if t < 3.0 else 0.0, detect_collisions=True)
    with ControlLoop(scene, COMPlant(p), p) as loop:
        s = run_episode(_Coast(), loop, [0.0, 0.0, 0.0], v0=20.0).summary
    assert s["status"] == "collision"
    # gap(t) = 22.5 m - 3 t^2 while the lead brakes at 6 m/s^2 and the ego coasts at 20 m/s; the
    # collision shows at the end of the first step with gap <= 0, closing at 6 t by then
    k = math.ceil(math.sqrt((p.d0 + p.t_g * 20.0) / 3.0) / p.dt)
    assert s["collision_time"] == pytest.approx(k * p.dt)
    assert s["impact_speed"] == pytest.approx(6.0 * k * p.dt, abs=1e-9)
