"""The N-vehicle loop: N = 1 is the one-ego loop, platoon invariants, batching, V2V, faults."""

import numpy as np
import pytest

from sumo_acc.controllers.drl import DRLController
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.controllers.mpc import MPC
from sumo_acc.errors import UserInputError
from sumo_acc.loop import ControlLoop, run_episode
from sumo_acc.plants.com import COMPlant
from sumo_acc.platoon import ComPlatoonScene, PlatoonLoop, run_platoon
from sumo_acc.scene import PointLeadScene
from sumo_acc.sensor import SensorConfig
from sumo_acc.string_stability import simulate_platoon

LEAD = np.concatenate([np.zeros(20), np.full(30, -1.0), np.full(30, 0.8), np.zeros(120)])
MAKERS = {
    "mpc": lambda p: MPC(p, horizon=2.0),
    "drl": lambda p: DRLController(params=p),
    "linear": lambda p: LinearACC(p),
}


def _platoon(params, controllers, x0=(0.0, 0.0, 0.0), delay=0.0, sensor=None, **scene):
    n = len(controllers)
    plants = [COMPlant(params, delay) for _ in range(n)]
    kw = {} if sensor is None else {"sensor": sensor}
    with PlatoonLoop(ComPlatoonScene(n, LEAD, **scene), controllers, plants, params, **kw) as lp:
        return run_platoon(lp, x0, 15.0)


@pytest.mark.parametrize("kind", sorted(MAKERS))
@pytest.mark.parametrize("delay", [0.0, 0.2])
def test_one_vehicle_is_the_one_ego_loop(params, kind, delay):
    """Trajectory and summary of N = 1 equal run_episode's to the bit."""
    x0 = [5.0, 5.0, 0.0]
    with ControlLoop(PointLeadScene(LEAD), COMPlant(params, delay), params) as loop:
        one = run_episode(MAKERS[kind](params), loop, x0, 15.0)
    res = _platoon(params, [MAKERS[kind](params)], x0, delay)
    assert one.trajectory.equals(res.trajectory("car1"))
    timing = ("wall_s", "solve_s_median", "solve_s_p99", "solve_s_max", "solve_s_total")
    for key, value in one.summary.items():
        if key not in timing:
            np.testing.assert_equal(res.summaries["car1"][key], value, err_msg=key)


def test_first_car_ignores_its_followers(params):
    """Car 1 of a 4-car platoon drives exactly as a platoon of one; leaders are car i - 1."""
    x0 = np.array([[2.0, 1.0, 0.0], [-1.0, 0.5, 0.2], [0.0, -0.5, 0.0], [3.0, 0.0, -0.1]])
    four = _platoon(params, [LinearACC(params) for _ in range(4)], x0)
    one = _platoon(params, [LinearACC(params)], x0[:1])
    assert four.trajectory("car1").equals(one.trajectory("car1"))
    c = four.columns
    np.testing.assert_allclose(c["e"][:, 0], x0[:, 0], atol=1e-12)  # placed where x0 says
    np.testing.assert_allclose(c["e_v"][:, 0], x0[:, 1], atol=1e-12)
    np.testing.assert_array_equal(c["v_lead"][1:], c["v_ego"][:-1])
    np.testing.assert_array_equal(c["a_lead"][1:], c["a"][:-1])
    assert four.summary["cost"] == pytest.approx(sum(s["cost"] for s in four.summaries.values()))


def test_equals_the_string_stability_simulation(params):
    """The COM platoon under the linear ACC is simulate_platoon's independent loop."""
    n, length = 5, 5.0
    s, v = np.empty(len(LEAD) + 1), np.empty(len(LEAD) + 1)
    s[0], v[0] = params.d0 + params.t_g * 15.0, 15.0
    for k, a in enumerate(LEAD):  # the point lead's exact integration
        s[k + 1] = s[k] + v[k] * params.dt + 0.5 * a * params.dt**2
        v[k + 1] = v[k] + a * params.dt
    run = simulate_platoon(s[:-1] + length, v[:-1], n, params, length=length)
    res = _platoon(params, [LinearACC(params) for _ in range(n)], length=length)
    np.testing.assert_allclose(res.columns["v_ego"], run.v[1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.columns["e"], run.e[1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.columns["u"], run.u[1:], rtol=0, atol=1e-9)


def test_batched_drl_equals_one_instance_per_car(params):
    shared = DRLController(params=params)
    batched = _platoon(params, [shared] * 6)
    single = _platoon(params, [DRLController(params=params) for _ in range(6)])
    np.testing.assert_allclose(batched.columns["u"], single.columns["u"], rtol=0, atol=1e-9)
    assert batched.summary["vehicles"] == 6 and len(batched.summaries) == 6


def test_a_stateful_controller_shared_by_cars_is_refused(params):
    mpc = MPC(params, horizon=1.0)
    with pytest.raises(UserInputError, match="own instance"):
        PlatoonLoop(ComPlatoonScene(2), [mpc, mpc], [COMPlant(params), COMPlant(params)])
    with pytest.raises(UserInputError, match="2 controlled vehicles"):
        PlatoonLoop(ComPlatoonScene(2), [mpc], [COMPlant(params)])


class Coast:
    name = "coast"

    def reset(self):
        self.seen = []

    def act(self, obs):
        self.seen.append(obs)
        return 0.0

    def diagnostics(self):
        return {}


def test_collision_names_the_pair_and_stops(params):
    brake = np.full(200, -3.0)
    ctrls = [LinearACC(params), Coast(), LinearACC(params)]
    with PlatoonLoop(
        ComPlatoonScene(3, brake, detect_collisions=True),
        ctrls,
        [COMPlant(params) for _ in ctrls],
        params,
    ) as loop:
        res = run_platoon(loop, np.zeros(3), 15.0)
    assert res.summary["status"] == "collision" and not res.summary["completed"]
    assert res.summary["collision_vehicles"] == ["car2", "car1"]
    assert [s["collision"] for s in res.summaries.values()] == [True, True, False]
    assert res.summaries["car2"]["impact_speed"] > 0  # car 2 ran into car 1
    assert np.isnan(res.summaries["car1"]["impact_speed"])
    assert np.all(res.columns["gap"][1] > 0)  # contact came in the last step logged


def test_v2v_carries_the_predecessor_late(params):
    """Car 2 receives car 1's acceleration, command and MPC plan v2v_delay late."""
    mpc, coast = MPC(params, horizon=1.0), Coast()
    res = _platoon(params, [mpc, coast], sensor=SensorConfig(v2v_delay=0.3))
    c = res.columns
    for k, obs in enumerate(coast.seen):
        msg = obs.v2v
        if k < 3:
            assert msg is None
            continue
        assert msg.t == pytest.approx((k - 3) * params.dt)
        assert (msg.a, msg.u) == (c["a"][0, k - 3], c["u"][0, k - 3])
        assert msg.plan.shape == (10,) and msg.plan[0] == msg.u


def test_sensor_drops_and_noise_per_vehicle(params):
    cfg = SensorConfig(noise_gap=0.2, drop_rate=0.2)
    res = _platoon(params, [LinearACC(params) for _ in range(3)], sensor=cfg)
    again = _platoon(params, [LinearACC(params) for _ in range(3)], sensor=cfg)
    dropped = [s["dropped_samples"] for s in res.summaries.values()]
    assert all(10 < d < 80 for d in dropped) and len(set(dropped)) > 1
    np.testing.assert_array_equal(res.columns["u"], again.columns["u"])  # seeded
