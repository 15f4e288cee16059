"""ACC modes (docs/observation.md section 4): cruise, approach, leader leaving, for every law."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sumo_acc.batch.com_kind import point_lead_episode
from sumo_acc.controllers.drl import DRLController
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.controllers.modes import MODE_CRUISE, MODE_FOLLOW, CruiseLaw, ModeSwitch
from sumo_acc.controllers.mpc import MPC
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.safety import iso_excess

P = ACCParams()
BUILDERS = {
    "linear": lambda: LinearACC(P),
    "mpc": lambda: MPC(P),
    "drl": lambda: DRLController(params=P),
}
RANGE = 150.0  # sensor range [m]
V_SET = 30.0  # [m/s]


def _run(ctrl, x0, v0, modes):
    return point_lead_episode(ctrl, np.array(x0), COMConfig(), v0, P, None, False, modes)


def _approach(ctrl):
    """Cruise at the set speed; a lead 10 m/s slower starts 200 m ahead, beyond the range."""
    gap0 = 200.0
    return _run(ctrl, [gap0 - P.d0 - P.t_g * V_SET, -10.0, 0.0], V_SET, (V_SET, RANGE, math.nan, 0))


def _window(res, k, half_s=2.0):
    """ISO 15622 excess (deceleration, jerk) over the samples within ``half_s`` of step k."""
    t = res.trajectory
    n = round(half_s / P.dt)
    lo, hi = max(0, k - n), k + n
    return iso_excess(t.v_ego.values[lo:hi], t.a.values[lo:hi], P.dt)


@pytest.mark.parametrize("name", BUILDERS)
def test_approach_switches_from_cruise_to_follow_once_in_range(name):
    res = _approach(BUILDERS[name]())
    t = res.trajectory
    leader = t.leader_present.values.astype(bool)
    mode = t.acc_mode.values
    first_seen = int(np.argmax(leader))
    # no leader until the gap closes to the range (the lead starts 50 m beyond it, 10 m/s slower)
    assert not leader[:first_seen].any() and leader[first_seen:].all()
    assert t.gap.values[first_seen] <= RANGE < t.gap.values[first_seen - 1] + 1e-9
    assert (mode[:first_seen] == MODE_CRUISE).all()
    switch = int(np.argmax(mode == MODE_FOLLOW))
    assert switch >= first_seen and (mode[switch:] == MODE_FOLLOW).all()
    assert res.summary["mode_switches"] == 1
    assert res.summary["no_leader_s"] == pytest.approx(first_seen * P.dt)
    if name != "drl":  # the comfort claim is the MPC's and the linear ACC's
        decel, jerk = _window(res, switch)
        assert decel <= 0.0 and jerk <= 0.0
    # cruising, the ego held its set speed
    assert np.allclose(t.v_ego.values[:first_seen], V_SET, atol=1e-6)


@pytest.mark.parametrize("name", BUILDERS)
def test_leader_leaving_switches_to_cruise_at_that_step_and_ramps(name):
    leave = 8.0
    res = _run(BUILDERS[name](), [0.0, 0.0, 0.0], 20.0, (V_SET, RANGE, leave, 0))
    t = res.trajectory
    k = round(leave / P.dt)
    assert (t.leader_present.values[:k] == 1).all() and (t.leader_present.values[k:] == 0).all()
    assert (t.acc_mode.values[k:] == MODE_CRUISE).all()
    u = t.u.values
    # the command rises no faster than the ramp after the switch, and the ego speeds up to v_set
    assert np.diff(u[k - 1 :]).max() <= CruiseLaw().rise * P.dt + 1e-12
    assert t.v_ego.values[-1] > 20.0 + 0.5 * (V_SET - 20.0)
    decel, jerk = _window(res, k)
    assert decel <= 0.0 and jerk <= 0.0
    # the 1 s average rise of the acceleration is within the ISO jerk figure as well
    a = t.a.values[k - 1 :]
    n = round(1.0 / P.dt)
    assert (a[n:] - a[:-n]).max() <= CruiseLaw().rise + 1e-9


@pytest.mark.parametrize("name", BUILDERS)
def test_a_leader_always_present_below_the_set_speed_gives_todays_episode(name):
    """With modes on but the follow law always the lower, the episode is today's bit for bit."""
    x0 = [5.0, 5.0, 0.0]
    today = _run(BUILDERS[name](), x0, 20.0, None)
    modes = _run(BUILDERS[name](), x0, 20.0, (60.0, 1e4, math.nan, 0))
    assert (modes.trajectory.acc_mode == MODE_FOLLOW).all()
    assert modes.summary["cost"] == today.summary["cost"]
    for col in ("e", "e_v", "a", "u"):
        assert np.array_equal(modes.trajectory[col].values, today.trajectory[col].values)


@pytest.mark.parametrize("name", BUILDERS)
def test_virtual_leader_option_is_the_plain_controller_on_the_virtual_target(name):
    """``virtual_leader``: no set speed in the observation, the controller follows the target."""
    res = _approach_virtual(BUILDERS[name]())
    assert "acc_mode" not in res.trajectory and "mode_switches" not in res.summary
    first = res.rows[0]
    assert first["gap"] == RANGE and first["v_lead"] == V_SET


def _approach_virtual(ctrl):
    gap0 = 200.0
    x0 = [gap0 - P.d0 - P.t_g * V_SET, -10.0, 0.0]
    return _run(ctrl, x0, V_SET, (V_SET, RANGE, math.nan, True))


def test_switch_ramps_rises_only_and_min_selects():
    sw = ModeSwitch(P)
    obs = Observation(np.zeros(3), np.zeros(3), 0.0, 20.0, 20.0, 0.0, v_set=V_SET)
    assert sw.select(obs, -1.0, 2.0) == -1.0 and sw.mode == MODE_FOLLOW
    # the leader leaves: the cruise command 2.0 is reached by the ramp, not at once
    gone = obs._replace(leader=False)
    steps = [sw.select(gone, None, 2.0) for _ in range(20)]
    assert sw.mode == MODE_CRUISE and sw.switches == 1
    assert np.allclose(np.diff([-1.0, *steps])[:12], CruiseLaw().rise * P.dt)
    assert steps[-1] == 2.0
    # a leader appears and asks to brake: no ramp on a decrease
    assert sw.select(obs, -3.0, 2.0) == -3.0 and sw.switches == 2


def test_cruise_law_is_saturated_proportional_speed_control():
    law = CruiseLaw()
    obs = Observation(np.zeros(3), np.zeros(3), 0.0, 29.0, math.nan, 0.0, v_set=V_SET)
    assert law.command(obs, P) == pytest.approx(law.k_v * 1.0)
    assert law.command(obs._replace(v_ego=0.0), P) == P.u_max
    assert law.command(obs._replace(v_ego=40.0), P) == P.u_min
