"""ACC modes in SUMO (docs/observation.md section 4): the set speed, an approach, a leader leaving.

Real SUMO through libsumo, the route files routes/acc_approach.rou.xml and acc_leave.rou.xml.
"""

from __future__ import annotations

import numpy as np
import pytest

from sumo_acc.controllers import SumoBuiltinACC
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.controllers.modes import MODE_CRUISE, MODE_FOLLOW
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.traffic import load_scenario, sumo_episode

from .conftest import ROUTES

P = ACCParams()
APPROACH = ROUTES / "acc_approach.rou.xml"
LEAVE = ROUTES / "acc_leave.rou.xml"


def test_route_params_are_read_and_absent_means_the_virtual_leader():
    sc = load_scenario(APPROACH)
    assert sc.set_speed == 30.0 and sc.lead_leaves_at is None
    assert load_scenario(LEAVE).lead_leaves_at == 10.0
    plain = load_scenario(ROUTES / "constant.rou.xml")
    assert plain.set_speed is None and plain.lead_leaves_at is None


def test_bad_set_speed_names_the_file_and_line(tmp_path):
    text = APPROACH.read_text().replace('key="setSpeed" value="30"', 'key="setSpeed" value="-1"')
    bad = tmp_path / "bad.rou.xml"
    bad.write_text(text.replace("../networks/", f"{ROUTES.parent / 'networks'}/"))
    with pytest.raises(UserInputError, match=r"bad\.rou\.xml:\d+: setSpeed must be"):
        load_scenario(bad)


@pytest.mark.parametrize("ctrl", [LinearACC(P), SumoBuiltinACC(P)], ids=["linear", "sumo-acc"])
def test_approach_cruises_until_the_lead_is_in_range(ctrl):
    res = sumo_episode(ctrl, APPROACH)
    t = res.trajectory
    assert res.summary["status"] == "ok"
    seen = t.leader_present.values.astype(bool)
    first = int(np.argmax(seen))
    assert not seen[:first].any() and seen[first:].all()
    assert (t.acc_mode.values[:first] == MODE_CRUISE).all()
    assert t.gap.values[first] <= 150.0
    # cruising at the set speed until then, following the 20 m/s lead at the end
    assert np.allclose(t.v_ego.values[:first], 30.0, atol=1e-3)
    assert abs(t.v_ego.values[-1] - 20.0) < 1.0
    if isinstance(ctrl, LinearACC):
        assert res.summary["mode_switches"] == 1 and t.acc_mode.values[-1] == MODE_FOLLOW


def test_leader_leaving_the_lane_hands_over_to_the_car_ahead():
    res = sumo_episode(LinearACC(P), LEAVE)
    t = res.trajectory
    k = round(10.0 / P.dt)
    # SUMO's leader column names the vehicle: the lead until it changes lane
    assert set(t["leader"].values[:k]) == {"lead"} and "lead" not in set(
        t["leader"].values[k + 1 :]
    )
    assert (t.leader_present.values[:k] == 1.0).all()
    # the lead is gone after its lane change: the gap jumps, cruise takes over, then the car
    # ahead (25 m/s, below the set speed) is followed
    assert t.gap.values[k + 20] > 2.0 * t.gap.values[k - 1]
    assert MODE_CRUISE in set(t.acc_mode.values[k:])
    assert t.acc_mode.values[-1] == MODE_FOLLOW
    assert abs(t.v_lead.values[-1] - 25.0) < 1e-6
    u = t.u.values[k - 1 :]
    assert np.diff(u).max() <= 2.5 * P.dt + 1e-12  # ramped, never a jump up
