"""The COM scenario key acc_modes (docs/observation.md section 4): parsing, column, episode."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from sumo_acc.batch.case import modes_key
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.controllers.linear import LinearACC
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig

P = ACCParams()
COM = SCENARIO_KINDS["com"]


def _expand(**table: object) -> list:
    return COM.expand({"name": "s", "x0": [0.0, 0.0, 0.0], **table}, "b.toml", Path("."), P)


def test_acc_modes_reach_the_episode_and_name_their_column() -> None:
    modes = {"set_speed": 30.0, "sensor_range": 120.0, "leader_leaves_at": 5.0}
    (case,) = _expand(v0=20.0, acc_modes=modes)
    assert case.acc_modes == (30.0, 120.0, 5.0, False)
    assert case.config()["acc_modes"] == modes_key(case.acc_modes) == "set=30/range=120/leave=5"
    res = COM.episode(case, LinearACC(P), COMConfig(), P, 0)
    assert res.summary["no_leader_s"] == pytest.approx(P.episode_s - 5.0)
    assert res.summary["mode_switches"] == 1
    (plain,) = _expand(v0=20.0)
    assert plain.acc_modes is None and plain.config()["acc_modes"] is None
    (virtual,) = _expand(v0=20.0, acc_modes={"set_speed": 30.0, "virtual_leader": True})
    v_set, rng, leave, flag = virtual.acc_modes
    assert (v_set, rng, flag) == (30.0, 150.0, True) and math.isnan(leave)
    run = COM.episode(virtual, LinearACC(P), COMConfig(), P, 0)
    assert "mode_switches" not in run.summary


@pytest.mark.parametrize(
    "bad",
    [
        {"acc_modes": {"sensor_range": 100.0}},
        {"acc_modes": {"set_speed": 30.0, "range": 100.0}},
        {"acc_modes": {"set_speed": -1.0}},
        {"acc_modes": {"set_speed": 30.0, "virtual_leader": "yes"}},
        {"acc_modes": {"set_speed": 30.0}, "lead_brake": [2.0, 3.0]},
    ],
)
def test_bad_acc_modes_is_a_one_line_error_naming_the_file(bad: dict) -> None:
    with pytest.raises(UserInputError, match="b.toml"):
        _expand(v0=20.0, **bad)
