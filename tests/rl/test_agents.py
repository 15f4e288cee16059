"""The agents registry (sumo_acc/rl/agents.py) matches the agents/ folder and its metadata."""

from __future__ import annotations

import json

import pytest

from sumo_acc.batch import load_batch
from sumo_acc.controllers.drl import DEFAULT_AGENT, default_agent_path
from sumo_acc.paths import data_dir
from sumo_acc.report.results import AGENT_BATCHES, BATCHES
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


def _agents_of(batch: str) -> list[str]:
    spec = load_batch(data_dir("experiments") / f"{batch}.toml")
    return [agents.name_of(c.config.agent) for c in spec.controllers if c.kind == "drl"]


@pytest.mark.parametrize("section", list(BATCHES))
def test_the_papers_sections_run_the_papers_one_agent(section):
    """The paper's tables compare one DRL agent: its sections run the default one only."""
    assert _agents_of(BATCHES[section]) == [agents.DEFAULT_AGENT]


@pytest.mark.parametrize(("section", "batch"), list(AGENT_BATCHES.items()))
def test_the_agents_batches_run_every_other_registered_agent(section, batch):
    """With the paper section they extend, they run the registry's agents in its order.

    On that section's own scenarios, plants and parameters: the agents are compared on the
    paper's experiment.
    """
    assert [agents.DEFAULT_AGENT, *_agents_of(batch)] == list(agents.available())
    ours = load_batch(data_dir("experiments") / f"{batch}.toml")
    paper = load_batch(data_dir("experiments") / f"{BATCHES[section]}.toml")
    assert (ours.scenarios, ours.plants, ours.params) == (
        paper.scenarios,
        paper.plants,
        paper.params,
    )
    assert ours.reduced().scenarios == paper.reduced().scenarios
