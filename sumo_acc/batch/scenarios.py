"""Scenario kinds a batch file can name, and how one episode of each kind runs.

A scenario kind is an entry of :data:`SCENARIO_KINDS` (a :class:`ScenarioKind`): the keys it
accepts in a batch file, a function expanding one ``[[scenarios]]`` table into
:class:`ScenarioCase` s (one per initial state and ego speed), and the episode function. Each
kind lives in its own module, with its frozen table config and its checks:

``com``
    A point lead on an empty road (:mod:`sumo_acc.batch.com_kind`, docs/experiments.md sections
    4.1-4.4): a grid or states, ego speeds, the lead's acceleration, braking, OU noise or the
    ACC modes.
``sumo``
    A SUMO route file (:mod:`sumo_acc.batch.sumo_kind`, docs/traffic.md), run through the same
    control loop as every other episode.
``highway``
    A highway-env scene (docs/highway.md): ``x0``, ``v0`` as above, plus lanes, traffic and the
    lead's profile; its functions live in ``sumo_acc.highway.kind`` (imported when first used).
``platoon``
    N controlled cars: a COM platoon behind a scripted lead or a SUMO platoon route file, each
    car with its own controller and plant; one row per vehicle plus the episode's own
    (``sumo_acc.batch.platoon_kind``, docs/batch.md "Platoons").

Every kind's table is read by the one loader, :func:`sumo_acc.batch.case.scenario_config`; its
keys are its config's fields. Adding a kind: a module with its config, expansion and episode
function, and one entry in :data:`SCENARIO_KINDS`. The names below are re-exported from the
modules they live in.
"""

from __future__ import annotations

import importlib
from typing import Any

from sumo_acc.batch import com_kind, sumo_kind
from sumo_acc.batch.case import (
    EpisodeFn,
    ExpandFn,
    ScenarioCase,
    ScenarioKind,
    brake_key,
    initial_states,
    modes_key,
    resolve_path,
    scenario_config,
)
from sumo_acc.batch.com_kind import (
    ACCModesConfig,
    ComScenario,
    com_episode_fn,
    point_lead_episode,
)
from sumo_acc.batch.sumo_kind import SumoScenario, sumo_episode_fn

__all__ = [
    "SCENARIO_KINDS",
    "ACCModesConfig",
    "ComScenario",
    "EpisodeFn",
    "ExpandFn",
    "ScenarioCase",
    "ScenarioKind",
    "SumoScenario",
    "brake_key",
    "com_episode_fn",
    "initial_states",
    "modes_key",
    "point_lead_episode",
    "resolve_path",
    "scenario_config",
    "sumo_episode_fn",
]


# the highway and platoon kinds are loaded on first use: a batch of other kinds never imports them
def _highway_kind() -> Any:
    return importlib.import_module("sumo_acc.highway.kind")


def _platoon_kind() -> Any:
    return importlib.import_module("sumo_acc.batch.platoon_kind")


# the keys of a kind = "platoon" table: sumo_acc.batch.platoon_kind.KEYS (tested equal)
_PLATOON_KEYS = frozenset(
    {"n", "route", "v0", "x0", "disturbance", "lead_cycle", "duration_s", "length"}
    | {"stop_at_collision", "sensor", "controllers", "plants"}
)


SCENARIO_KINDS: dict[str, ScenarioKind] = {
    "com": com_kind.KIND,
    "sumo": sumo_kind.KIND,
    "highway": ScenarioKind(
        keys=frozenset(
            {"x0", "v0", "lanes", "ego_lane", "vehicles", "density", "duration_s", "lead_model"}
            | {"lead_accel", "lead_cycle", "speed_limit", "sensor_range", "simulation_frequency"}
        ),
        expand=lambda *args: _highway_kind().expand(*args),
        episode=lambda *args: _highway_kind().episode(*args),
    ),
    "platoon": ScenarioKind(
        keys=_PLATOON_KEYS,
        expand=lambda *args: _platoon_kind().expand(*args),
        run=lambda episode: _platoon_kind().run(episode),
    ),
}
