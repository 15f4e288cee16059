"""Result rows map to methods by their columns; a DRL row's agent names it (sumo_acc/rl/agents)."""

from __future__ import annotations

import math

import pandas as pd

from sumo_acc import paper
from sumo_acc.report.results import DRL, MPC5, Method, with_methods
from sumo_acc.rl import agents


def _rows() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "controller_kind": ["drl", "drl", "mpc", "ipo"],
            "horizon": [math.nan, math.nan, 5.0, math.nan],
            "agent": [None, str(agents.agent_file("ddpg_other")), None, None],
        }
    )


def test_drl_rows_are_told_apart_by_agent_and_the_default_is_drl():
    methods = list(with_methods(_rows())["method"])
    assert methods[0] == DRL and methods[0].agent == agents.DEFAULT_AGENT
    assert methods[1] == Method("drl", None, "ddpg_other") != DRL
    assert methods[2] == MPC5 and methods[2].agent is None
    assert methods[3] == Method("ipo")


def test_paper_keys_pair_the_papers_drl_with_the_default_agent():
    for key in paper.COM_GRID["normal"]:
        ours = Method.from_paper(key)
        assert ours.paper_key == key
        assert (ours == DRL) == (key[0] == "drl")


def test_labels_name_the_recipe_and_the_budget_from_the_metadata():
    for name in agents.available():
        meta = agents.metadata(name)
        label = Method("drl", None, name).label
        assert name in label and agents.entry(name).recipe in label
        total = meta["hyper_parameters"]["total_steps"]
        assert f"of {total / 1000:g}k steps" in label
    assert "unregistered" in Method("drl", None, "ddpg_other").label
    assert MPC5.label == "MPC h=5 s"
