"""N controlled vehicles from a route file in SUMO: convention, equality with one ego, leaders."""

import numpy as np
import pytest

from sumo_acc.controllers.drl import DRLController
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.traffic import sumo_episode
from sumo_acc.traffic.platoon import load_platoon, sumo_platoon_episode

from .conftest import ROUTES, route_text, write_route


def test_route_file_convention():
    """ego first, then the controller-param vehicles front to back; the lead is not controlled."""
    platoon = load_platoon(ROUTES / "platoon5.rou.xml")
    assert platoon.vehicles == ("ego", "car2", "car3", "car4", "car5")
    assert platoon.controllers == ("mpc", "drl", "drl", "linear", "sumo-acc")
    assert platoon.x0.shape == (5, 3) and list(platoon.x0[0]) == [5.0, 5.0, 0.0]
    assert load_platoon(ROUTES / "constant.rou.xml").vehicles == ("ego",)


@pytest.mark.parametrize("plant", [COMConfig(), COMConfig(delay=0.3)])
def test_one_controlled_vehicle_is_the_sumo_episode(plant):
    """A scenario file without followers runs as sumo_episode does, to the bit."""
    p = ACCParams()
    one = sumo_platoon_episode(ROUTES / "constant.rou.xml", [LinearACC(p)], plant)
    ref = sumo_episode(LinearACC(p), ROUTES / "constant.rou.xml", plant)
    traj = one.trajectory("ego")
    for col in ("e", "e_v", "a", "u", "cost", "gap", "v_lead", "v_ego", "s_ego"):
        np.testing.assert_array_equal(traj[col].to_numpy(), ref.trajectory[col].to_numpy(), col)
    assert one.summaries["ego"]["cost"] == ref.summary["cost"]


def test_mixed_platoon_each_follows_the_car_ahead():
    res = sumo_platoon_episode(ROUTES / "platoon5.rou.xml")
    assert res.summary["status"] == "ok" and res.summary["completed"]
    c = res.columns
    # SUMO reports car i - 1 as car i's leader: its speed and acceleration are the plant's
    np.testing.assert_allclose(c["v_lead"][1:], c["v_ego"][:-1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c["a_lead"][1:], c["a"][:-1], rtol=0, atol=1e-9)
    assert all(s["leader_changes"] == 0 for s in res.summaries.values())
    np.testing.assert_allclose(c["e"][1:, 0], 0.0, atol=1e-9)  # followers start at equilibrium
    assert res.summary["vehicles"] == 5 and set(res.summaries) == set(res.vehicles)


def test_drl_cars_share_one_actor():
    from sumo_acc.traffic.platoon import route_controllers

    p = ACCParams()
    ctrls = route_controllers(load_platoon(ROUTES / "platoon5.rou.xml"), "mpc", p)
    assert ctrls[1] is ctrls[2] and isinstance(ctrls[1], DRLController)
    assert ctrls[0] is not ctrls[3]


def test_a_follower_off_the_ego_lane_is_refused(tmp_path):
    text = route_text("platoon5").replace(
        'id="car3" type="egoCar" route="highway" depart="0" departLane="0"',
        'id="car3" type="egoCar" route="highway" depart="0" departLane="1"',
    )
    with pytest.raises(UserInputError, match="'car3' must depart at 0 on the ego's route"):
        load_platoon(write_route(tmp_path, text))


def test_hfm_energy_per_car(tmp_path):
    """A car whose plant param is the HFM reports its fuel and energy; the COM cars do not.

    Its energy equals the one-ego SUMO episode's for the same car on the HFM (N = 1 is the
    single-ego loop to the bit, so the N-car summary carries the plant's own figures).
    """
    from sumo_acc.plants.prius.params import HFMConfig

    short = '<param key="duration" value="5"/>'
    text = route_text("platoon5").replace('<param key="duration" value="20"/>', short)
    text = text.replace(
        '<param key="controller" value="linear"/>',
        '<param key="controller" value="linear"/>\n        <param key="plant" value="hfm"/>',
    )
    p = ACCParams()
    res = sumo_platoon_episode(
        load_platoon(write_route(tmp_path, text)), [LinearACC(p) for _ in range(5)]
    )
    energy = {v: s.get("fuel_energy_J") for v, s in res.summaries.items()}
    assert energy["car4"] > 0 and res.summaries["car4"]["energy_balance_error"] < 1e-6
    assert all(energy[v] is None for v in ("ego", "car2", "car3", "car5"))
    one_ego = route_text("constant").replace('<param key="duration" value="20"/>', short)
    route = write_route(tmp_path, one_ego, "one.rou.xml")
    one = sumo_platoon_episode(route, [LinearACC(p)], HFMConfig())
    ref = sumo_episode(LinearACC(p), route, HFMConfig())
    assert one.summaries["ego"]["fuel_energy_J"] == ref.summary["fuel_energy_J"] > 0
