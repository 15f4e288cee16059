"""The batch kind "highway": parsing, one-line errors, and a batch row = the direct episode."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_acc.batch import SCENARIO_KINDS, load_batch, run_batch
from sumo_acc.controllers import make_controller
from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.highway import HighwayScenario
from sumo_acc.highway import kind as hw_kind
from sumo_acc.highway.kind import HIGHWAY_KEYS, HighwayCase
from sumo_acc.highway.runner import highway_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig

BATCH = """
[batch]
name = "hw_small"
seeds = [0, 1]
[[scenarios]]
name = "dense"
kind = "highway"
x0 = [5.0, 0.0, 0.0]
v0 = 20.0
lanes = 3
vehicles = 8
density = 2.0
duration_s = 2.0
[[controllers]]
kind = "linear"
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "b.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_keys_are_the_scenario_fields() -> None:
    assert SCENARIO_KINDS["highway"].keys == HIGHWAY_KEYS
    assert hw_kind.available() is None


def test_batch_row_equals_direct_episode(tmp_path: Path) -> None:
    spec = load_batch(_write(tmp_path, BATCH))
    rep = run_batch(spec, tmp_path / "out", workers=0, progress=False)
    table = rep.table.sort_values("seed")
    assert list(table["status"]) == ["ok", "ok"] and list(table["steps"]) == [20, 20]
    assert list(table["highway_vehicles"]) == [8, 8]
    assert table["episode_id"].nunique() == 2
    sc = HighwayScenario(lanes=3, vehicles=8, density=2.0, duration_s=2.0)
    ctrl = make_controller(LinearACCConfig(), ACCParams())
    for row in table.itertuples():
        direct = highway_episode(ctrl, sc, COMConfig(), (5.0, 0.0, 0.0), 20.0, seed=row.seed)
        assert row.cost == pytest.approx(direct.summary["cost"], rel=1e-12)


def test_cases_carry_the_scenario(tmp_path: Path) -> None:
    text = BATCH.replace("v0 = 20.0", "v0 = [15.0, 20.0]")
    cases = load_batch(_write(tmp_path, text)).scenarios[0][2]
    assert [c.v0 for c in cases] == [15.0, 20.0]
    assert all(isinstance(c, HighwayCase) and c.highway.vehicles == 8 for c in cases)


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("lanes = 0", "lanes must be an integer in [1, 8], got 0"),
        ("density = -1.0", "density must be a number"),
        ("simulation_frequency = 15", "simulation_frequency 15 Hz must be a multiple"),
        ('lead_cycle = "nope"', "unknown drive cycle 'nope'"),
        ("colour = 1", "unknown key 'colour'"),
        ('lead_model = "idm"\nlead_accel = 1.0', "need lead_model = 'scripted'"),
        ("x0 = [-30.0, 0.0, 0.0]", "puts the lead behind the ego"),
    ],
)
def test_bad_values_are_one_line_errors(tmp_path: Path, line: str, message: str) -> None:
    keys = {ln.split("=")[0].strip() for ln in line.splitlines()}
    kept = [ln for ln in BATCH.splitlines() if ln.split("=")[0].strip() not in keys]
    at = kept.index('kind = "highway"') + 1
    text = "\n".join([*kept[:at], line, *kept[at:]])
    with pytest.raises(UserInputError) as err:
        load_batch(_write(tmp_path, text))
    text = str(err.value)
    assert message in text and "[[scenarios]] #1" in text and "\n" not in text


def test_episode_length_follows_params_and_quick(tmp_path: Path) -> None:
    """Without duration_s the batch's episode_s sets the length; [quick] episode_s shortens it."""
    text = BATCH.replace("duration_s = 2.0", "") + "[params]\nepisode_s = 2.0\n"
    text += "[quick]\nepisode_s = 1.0\n"
    spec = load_batch(_write(tmp_path, text))
    full = run_batch(spec, tmp_path / "full", workers=0, progress=False).table
    quick = run_batch(spec.reduced(), tmp_path / "quick", workers=0, progress=False).table
    assert set(full["steps"]) == {20} and set(quick["steps"]) == {10}
