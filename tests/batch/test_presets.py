"""Batches built in code take the batch file's path: same episodes, same results."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import pytest

from sumo_acc.batch import load_batch, presets
from sumo_acc.controllers.drl import DRLConfig
from sumo_acc.controllers.ipo_config import IPOConfig
from sumo_acc.controllers.linear import LinearACCConfig
from sumo_acc.controllers.mpc_config import MPCConfig
from sumo_acc.experiment import com_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants.com import COMConfig
from sumo_acc.plants.prius.params import HFMConfig

SPECS = [
    (MPCConfig(horizon=2.0), COMConfig(delay=0.2)),
    (IPOConfig(solver="ipopt"), COMConfig()),
    (DRLConfig(), HFMConfig()),
    (LinearACCConfig(), COMConfig(delay=0.1)),
]
IDS = ["mpc", "ipo-ipopt", "drl-hfm", "linear"]


def _doc(spec: Any, plant: Any) -> dict:
    scenario = {"name": "one", "kind": "com", "x0": [2.0, 1.0, 0.0], "v0": 15.0}
    tables = [presets.controller_table(spec)], [presets.plant_table(plant)]
    return presets.batch_doc("preset", [scenario], *tables, ACCParams(episode_s=5.0))


def _toml(doc: dict) -> str:
    """The mapping as a batch file's text (tables of scalars and lists only)."""

    def value(v):
        return repr(v).lower() if isinstance(v, bool) else repr(v).replace("'", '"')

    lines = []
    for key, table in doc.items():
        for t in table if isinstance(table, list) else [table]:
            lines.append(f"[[{key}]]" if isinstance(table, list) else f"[{key}]")
            lines += [f"{k} = {value(v)}" for k, v in t.items()]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("spec, plant", SPECS, ids=IDS)
def test_a_mapping_is_the_batch_file_it_writes(spec, plant, tmp_path: Path):
    doc = _doc(spec, plant)
    path = tmp_path / "preset.toml"
    path.write_text(_toml(doc), encoding="utf-8")
    assert tomllib.loads(path.read_text()) == doc
    from_code, from_file = presets.parse(doc), load_batch(path)
    assert [e.id for e in from_code.episodes()] == [e.id for e in from_file.episodes()]
    assert from_code.controllers[0].config == spec
    assert from_code.plants[0].config == plant


@pytest.mark.parametrize("spec, plant", SPECS, ids=IDS)
def test_in_process_run_equals_the_episode_function(spec, plant):
    [run] = presets.run(_doc(spec, plant), raise_errors=True)
    params = ACCParams(episode_s=5.0)
    ref = com_episode(spec, [2.0, 1.0, 0.0], plant, v0=15.0, params=params)
    assert run.outcome.result is not None and run.controller == 0
    assert run.outcome.record["cost"] == ref.summary["cost"]
    assert [r["cost"] for r in run.outcome.result.rows] == [r["cost"] for r in ref.rows]
    assert run.outcome.trajectory is None  # the mapping keeps no logs: nothing built for them


def test_an_episode_error_is_raised_in_process_and_recorded_otherwise():
    # IPO with a 5-step plan in a 10-step episode fails at step 5 (a real run-time failure)
    doc = _doc(IPOConfig(n_steps=5), COMConfig())
    doc["params"]["episode_s"] = 1.0
    [run] = presets.run(doc)
    assert run.outcome.record["status"] == "failed" and run.outcome.record["error"]
    with pytest.raises(Exception, match=run.outcome.record["error"].split(": ", 1)[1][:20]):
        presets.run(doc, raise_errors=True)
