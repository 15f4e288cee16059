"""The com and sumo kinds' tables are typed configs read by the one loader (sumo_acc.configs)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_acc.batch.case import scenario_config
from sumo_acc.batch.com_kind import ComScenario
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.batch.sumo_kind import SumoScenario
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.paths import data_dir

ROUTE = str(data_dir("routes") / "constant.rou.xml")


@pytest.mark.parametrize(
    ("kind", "table", "words"),
    [
        (
            "com",
            {"x0": [0.0, 0.0, 0.0], "stop_at_collision": 1},
            ["stop_at_collision", "true or false"],
        ),
        (
            "com",
            {"x0": [0.0, 0.0, 0.0], "lead_ou": {"std": 1.0, "tua": 2.0}},
            ["lead_ou", "tua", "std, tau"],
        ),
        ("com", {"x0": [0.0, 0.0, 0.0], "lead_brake": [1.0]}, ["lead_brake", "list of 2"]),
        ("com", {"grid": 3}, ["grid", "a string"]),
        (
            "sumo",
            {"route": ROUTE, "sumo_backend": "fast"},
            ["sumo_backend", "'auto', 'libsumo', 'traci'"],
        ),
        ("sumo", {"route": ROUTE, "quiet": "yes"}, ["quiet", "true or false"]),
        ("sumo", {"route": [ROUTE], "duration_s": "long"}, ["duration_s", "a number"]),
    ],
)
def test_wrong_types_are_one_line_errors_naming_the_key(kind, table, words, params) -> None:
    with pytest.raises(UserInputError) as err:
        SCENARIO_KINDS[kind].expand(
            {"name": "s", "kind": kind, **table}, "f.toml: s", Path("."), params
        )
    msg = str(err.value)
    assert msg.startswith("f.toml: s") and "\n" not in msg
    for word in words:
        assert word in msg, msg


@pytest.mark.parametrize("kind", ["com", "sumo"])
def test_one_value_is_a_list_of_one(kind, params) -> None:
    base = {"name": "s", "kind": kind} | ({"route": ROUTE} if kind == "sumo" else {})
    one = {**base, "x0": [1.0, 0.0, 0.0], "v0": 15.0}
    listed = {**base, "x0": [[1.0, 0.0, 0.0]], "v0": [15.0]} | (
        {"route": [ROUTE]} if kind == "sumo" else {}
    )
    expand = SCENARIO_KINDS[kind].expand
    assert expand(one, "w", Path("."), params) == expand(listed, "w", Path("."), params)


def test_configs_are_frozen_and_typed() -> None:
    cfg = scenario_config(ComScenario, {"name": "s", "x0": [[1, 0, 0]], "v0": [20]}, "w", {})
    assert cfg.x0 == ((1.0, 0.0, 0.0),) and isinstance(cfg.v0[0], float)
    with pytest.raises(AttributeError):
        cfg.v0 = (1.0,)  # type: ignore[misc]
    assert SumoScenario().sumo_backend == "auto"


@pytest.fixture
def params() -> ACCParams:
    return ACCParams()
