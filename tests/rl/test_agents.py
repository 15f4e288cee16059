"""The agents registry (sumo_acc/rl/agents.py) matches the agents/ folder and its metadata."""

from __future__ import annotations

import json

import pytest

from sumo_acc.batch import load_batch
from sumo_acc.controllers.drl import DEFAULT_AGENT, default_agent_path
from sumo_acc.paths import data_dir
from sumo_acc.report.results import BATCHES
from sumo_acc.rl import agents


def test_default_agent_is_registered_and_shipped():
    assert agents.entry(agents.DEFAULT_AGENT) is not None
    assert DEFAULT_AGENT == agents.agent_file(agents.DEFAULT_AGENT).name
    assert default_agent_path().is_file()


def test_every_shipped_agent_is_registered_with_its_metadata():
    shipped = {p.stem for p in data_dir("agents").glob("*.zip")}
    assert shipped == set(agents.available())
    for name in shipped:
        meta = json.loads(agents.agent_file(name).with_suffix(".json").read_text())
        assert meta["agent"] == f"{name}.zip"
        assert 0 < meta["steps"] <= meta["hyper_parameters"]["total_steps"]
        # reproducible: the command, seed and speed of the training run are recorded
        assert meta["command"] and meta["seed"] == meta["hyper_parameters"]["seed"]
        assert meta["steps_per_s"] > 0 and meta["wall_s"] > 0


def test_name_of_config_values():
    assert agents.name_of(None) == agents.DEFAULT_AGENT
    assert agents.name_of(float("nan")) == agents.DEFAULT_AGENT
    assert agents.name_of(agents.agent_file("ddpg_x")) == "ddpg_x"


@pytest.mark.parametrize("section", ["4.2", "4.3", "4.5"])
def test_the_papers_drl_experiments_run_every_registered_agent(section):
    """Grid, delay and drive-cycle batches sweep the agents of the registry, in its order.

    (Section 4.4's batch also feeds ``sumo-acc hfm-speeds``, whose files are named by controller
    kind: it runs the default agent only.)
    """
    spec = load_batch(data_dir("experiments") / f"{BATCHES[section]}.toml")
    swept = [agents.name_of(c.config.agent) for c in spec.controllers if c.kind == "drl"]
    assert swept == list(agents.available())
