"""COM scenario keys of the safety study: lead_brake and stop_at_collision (docs/safety.md 5)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sumo_acc.batch.case import brake_key
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers.linear import LinearACC, LinearACCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.safety import lead_offsets

P = ACCParams()
COM = SCENARIO_KINDS["com"]


def _expand(**table: object) -> list:
    return COM.expand({"name": "s", "x0": [0.0, 0.0, 0.0], **table}, "b.toml", Path("."), P)


def test_lead_brake_stops_the_lead_exactly_and_names_its_column() -> None:
    (case,) = _expand(v0=20.0, lead_brake=[2.0, 6.0])
    accel = np.array(case.lead_accel)
    assert np.all(accel[:20] == 0.0) and accel[20] == -6.0
    _, dv = lead_offsets(20.0, accel, P.dt)
    assert dv.min() == pytest.approx(-20.0, abs=1e-12)  # standstill, never reversing
    assert case.config()["scenario_brake"] == brake_key((2.0, 6.0)) == "2/6"


@pytest.mark.parametrize(
    "bad",
    [{"lead_brake": [2.0]}, {"lead_brake": [2.0, -1.0]}, {"lead_brake": [1, 2], "lead_accel": 0.0}],
)
def test_bad_lead_brake_is_a_one_line_error(bad: dict) -> None:
    with pytest.raises(UserInputError, match="b.toml"):
        _expand(**bad)


def test_stop_at_collision_ends_the_episode_with_the_impact_speed() -> None:
    (case,) = _expand(v0=20.0, lead_brake=[0.0, 8.0], stop_at_collision=True)
    ctrl = LinearACC(P, LinearACCConfig())
    res = COM.episode(case, ctrl, COMConfig(), P, 0)
    assert res.summary["status"] == "collision" and res.summary["impact_speed"] > 0
    (free,) = _expand(v0=20.0, lead_brake=[0.0, 8.0])
    assert (
        COM.episode(free, LinearACC(P, LinearACCConfig()), COMConfig(), P, 0).summary["status"]
        == "ok"
    )
