"""The shipped DRL agents, in one place: name, recipe and where the budget is read (docs/rl.md).

Every table row of a DRL agent is named from here (:func:`describe`): its recipe (the paper's
batch-norm recipe, the shipped recipe, the robust one) and its training budget, read from the
agent's metadata (``agents/NAME.json``, written by ``scripts/ship_agent.py``). Adding an agent
is one :data:`AGENTS` entry; the experiments that compare agents sweep over :func:`available`
(docs/rl.md, "Agents"). Light on purpose (json and paths only): the report and the parsers
import it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from sumo_acc.paths import data_dir


@dataclass(frozen=True)
class AgentEntry:
    """One shipped agent: ``agents/<name>.zip`` and the recipe it was trained with."""

    name: str  # file stem in agents/
    recipe: str  # how tables name the recipe


AGENTS: tuple[AgentEntry, ...] = (
    AgentEntry("ddpg_com", "shipped recipe"),
    AgentEntry("ddpg_g995", "shipped recipe, gamma 0.995"),
    AgentEntry("ddpg_paper", "paper recipe (batch norm: joint-batch TD, renorm, 256-unit critic)"),
    AgentEntry("ddpg_robust", "robust (anchored, 0.05 s Smith predictor)"),
    AgentEntry("ddpg_ft", "ddpg_com fine-tuned, grid-box selection"),
    AgentEntry("ddpg_nom", "ddpg_com fine-tuned from wide states, greedy soup of 3 seeds"),
)
DEFAULT_AGENT = "ddpg_com"  # what ``--controller drl`` without ``--agent`` loads


def entry(name: str) -> AgentEntry | None:
    """The registered agent of that name, or None."""
    return next((a for a in AGENTS if a.name == name), None)


def agent_file(name: str) -> Path:
    """The zip of a registered (or any) agent name in the repository's agents/ folder."""
    return data_dir("agents") / f"{name}.zip"


def available() -> tuple[str, ...]:
    """The registered agents whose zip is present, in registry order."""
    return tuple(a.name for a in AGENTS if agent_file(a.name).is_file())


def name_of(agent: Any) -> str:
    """The agent name of an ``agent`` config value: the file stem, the default for none."""
    if agent is None or (isinstance(agent, float) and agent != agent):  # None or NaN
        return DEFAULT_AGENT
    return Path(str(agent)).stem


@lru_cache(maxsize=64)
def metadata(name: str) -> dict[str, Any]:
    """The agent's metadata JSON ({} if it has none)."""
    path = agent_file(name).with_suffix(".json")
    return json.loads(path.read_text()) if path.is_file() else {}


def budget(name: str) -> str:
    """``"best at 32.5k of 60k steps"`` from the metadata ('' without it) [transitions]."""
    meta = metadata(name)
    total = meta.get("hyper_parameters", {}).get("total_steps")
    best = meta.get("steps")
    if total is None or best is None:
        return ""
    return f"best at {best / 1000:g}k of {total / 1000:g}k steps"


def describe(name: str) -> str:
    """How a table names the agent, e.g. ``DRL ddpg_com (shipped recipe, best at ...)``."""
    known = entry(name)
    parts = [p for p in (known.recipe if known else "unregistered", budget(name)) if p]
    return f"DRL {name} ({', '.join(parts)})"
