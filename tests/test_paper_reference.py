"""The paper's deterministic COM results (sections 4.1-4.3) stay as they were stored.

`tests/data/paper_com_reference.json` holds episode results written by `sumo-acc reproduce` at
the revision it names (every 5th grid state, and the 0.4 s delay): refactors and faster solvers
must reproduce them to the digits the report prints.

The bounds are those of the solvers, not of rounding: MPC and IPO stop at a KKT tolerance, so a
change at the level of rounding (the plant's RK4 step evaluated as its exact linear map, a
solver compiled or restructured) moves a closed-loop episode cost by up to about 2e-8 relative
and the extreme values of e and jerk, which sit on the flat parts of the optimum, by up to about
3e-7 relative. The report prints costs to 4 significant digits and percentages to 2 decimals.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from sumo_acc.controllers import controller_config, make_controller
from sumo_acc.experiment import com_episode
from sumo_acc.params import ACCParams
from sumo_acc.plants import plant_config
from sumo_acc.rl.agents import agent_file

REFERENCE = json.loads((Path(__file__).parent / "data" / "paper_com_reference.json").read_text())
EPISODES = REFERENCE["episodes"]
# The DRL rows were made with this agent: pinned, so switching the default agent
# (sumo_acc/rl/agents.py) changes the report's DRL rows but not this reference.
REFERENCE_AGENT = agent_file("ddpg_com")
COST_REL = 1e-7  # episode cost, relative
STAT_TOL = 1e-6  # e and jerk extremes, relative and absolute [m, m/s^3]


def _key(ep: dict) -> tuple:
    return (ep["controller"], ep["horizon"])


@pytest.fixture(scope="module")
def controllers() -> dict:
    params = ACCParams()
    cache: dict = {}
    for ep in EPISODES:
        if _key(ep) not in cache:
            agent = REFERENCE_AGENT if ep["controller"] == "drl" else None
            spec = controller_config(ep["controller"], horizon=ep["horizon"], agent=agent)
            cache[_key(ep)] = make_controller(spec, params)
    return cache


@pytest.mark.parametrize("section", sorted({ep["section"] for ep in EPISODES}))
def test_com_results_unchanged(section: str, controllers: dict) -> None:
    rows = [ep for ep in EPISODES if ep["section"] == section]
    assert rows
    for ep in rows:
        res = com_episode(
            controllers[_key(ep)], ep["x0"], plant_config("com", delay=ep["delay"]), v0=ep["v0"]
        )
        got = res.summary
        assert got["steps"] == ep["steps"], ep
        assert math.isclose(got["cost"], ep["cost"], rel_tol=COST_REL), (ep, got)
        for field in ("e_min", "e_max", "jerk_min", "jerk_max"):
            assert math.isclose(got[field], ep[field], rel_tol=STAT_TOL, abs_tol=STAT_TOL), (
                field,
                ep,
                got,
            )
