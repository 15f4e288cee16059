"""Platoon route files: per-car controller and plant params, the lead's disturbance, in SUMO."""

import numpy as np
import pytest

from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.paths import project_root
from sumo_acc.plants.com import COMConfig, COMPlant
from sumo_acc.traffic.platoon import (
    load_platoon,
    route_controllers,
    route_plants,
    sumo_platoon_episode,
)

ROUTES = project_root() / "routes"


def _write(tmp_path, text):
    net = project_root() / "networks" / "highway.net.xml"
    path = tmp_path / "p.rou.xml"
    path.write_text(text.replace('value="../networks/highway.net.xml"', f'value="{net}"'))
    return path


def test_each_car_gets_its_params():
    platoon = load_platoon(ROUTES / "platoon5_dip.rou.xml")
    p = platoon.scenario
    ctrls = route_controllers(platoon, "mpc", _params(p))
    plants = route_plants(platoon, COMConfig(), _params(p))
    lin = ctrls[2]
    assert isinstance(lin, LinearACC) and (lin.config.k_e, lin.config.k_v) == (0.2, 1.0)
    assert isinstance(plants[3], COMPlant) and plants[3].delay == 0.2
    assert plants[0].delay == 0.0


def _params(sc):
    from sumo_acc.traffic.runner import scenario_params

    return scenario_params(sc)


@pytest.mark.parametrize("name", ["platoon5_dip", "platoon20_brake"])
def test_shipped_platoons_run_behind_their_disturbance(name):
    platoon = load_platoon(ROUTES / f"{name}.rou.xml")
    res = sumo_platoon_episode(platoon)
    assert res.summary["completed"] and not res.summary["collision"]
    steps = res.summary["steps"]
    lead = platoon.disturbance.speeds(20.0, 0.1, steps)[:steps]
    # the ego's leader is the SUMO lead replaying the disturbance's speeds
    np.testing.assert_allclose(res.columns["v_lead"][0], lead, atol=1e-9)
    assert res.summary["disturbance"] == platoon.disturbance.describe()
    assert len(res.vehicles) == {"platoon5_dip": 5, "platoon20_brake": 20}[name]


def test_bad_params_are_one_line_errors(tmp_path):
    text = (ROUTES / "platoon5_dip.rou.xml").read_text()
    bad = text.replace('key="controller.k_e" value="0.2"', 'key="controller.k_x" value="0.2"')
    with pytest.raises(UserInputError, match=r"p.rou.xml:\d+: controller linear: unknown key"):
        load_platoon(_write(tmp_path, bad))
    bad = text.replace('key="controller.k_e" value="0.2"', 'key="controller.k_e" value="-1"')
    with pytest.raises(UserInputError, match=r"k_e must be > 0"):
        load_platoon(_write(tmp_path, bad))
    bad = text.replace('value="dip depth=4', 'value="dip depth=40')
    with pytest.raises(UserInputError, match="drives the lead backwards"):
        load_platoon(_write(tmp_path, bad))


def test_a_human_between_controlled_cars_is_refused(tmp_path):
    text = (ROUTES / "platoon5_dip.rou.xml").read_text()
    human = text[text.index('    <vehicle id="human6"') :].split("\n")[0]
    moved = human.replace('departPos="200"', 'departPos="240"')
    with pytest.raises(UserInputError, match="'human6' starts between controlled cars"):
        load_platoon(_write(tmp_path, text.replace(human, moved)))
