"""The batch scenario kind ``highway``: a highway-env scene per case (docs/highway.md section 6).

A ``[[scenarios]]`` table with ``kind = "highway"`` takes ``x0`` (one state [e, e_v, a] or a
list; default [0, 0, 0]) and ``v0`` (one speed [m/s] or a list; default: 20 m/s, or a lead
cycle's first speed - e_v0) as the other kinds do, plus the :class:`HighwayScenario` fields
listed in :data:`HIGHWAY_KEYS`; without ``duration_s`` (and no lead cycle) an episode lasts the
batch's ``[params] episode_s``, so ``[quick] episode_s`` shortens it. Traffic is seeded by the
batch's ``seeds`` (each episode's seed seeds highway-env's ``reset``). Nothing here imports
highway-env: the episode function does.
"""

from __future__ import annotations

import dataclasses
import importlib.util
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.batch.case import ScenarioCase, initial_states
from sumo_acc.controllers.base import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.highway.config import HighwayScenario
from sumo_acc.loop import EpisodeResult
from sumo_acc.params import MAX_SPEED, ACCParams
from sumo_acc.validation import numbers

_FIELDS = tuple(f.name for f in fields(HighwayScenario))
HIGHWAY_KEYS = frozenset({"x0", "v0", *_FIELDS})  # keys of a kind = "highway" table


@dataclass(frozen=True)
class HighwayCase(ScenarioCase):
    """A case of kind ``highway``: the common fields plus the scene's settings."""

    highway: HighwayScenario = HighwayScenario()

    def config(self) -> dict[str, Any]:
        """The common columns plus one ``highway_<field>`` column per scenario setting."""
        out = super().config()
        for name in _FIELDS:
            value = getattr(self.highway, name)
            if isinstance(value, tuple):
                value = f"profile[{len(value)}]"
            out[f"highway_{name}"] = "" if value is None else value
        return out


def available() -> str | None:
    """None when highway-env is installed, else how to install it."""
    if importlib.util.find_spec("highway_env") is None:
        return "highway-env is not installed: pip install 'sumo-acc[highway]'"
    return None


def _scenario(table: Mapping[str, Any], where: str) -> HighwayScenario:
    given = {k: table[k] for k in _FIELDS if k in table}
    if isinstance(given.get("lead_accel"), list):
        given["lead_accel"] = tuple(given["lead_accel"])
    try:
        return HighwayScenario(**given)
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None


def expand(
    table: Mapping[str, Any], where: str, base: Path, params: ACCParams
) -> list[ScenarioCase]:
    """States x ego speeds of one table; every case is checked against the scenario now."""
    missing = available()
    if missing:
        raise UserInputError(f"{where}: {missing}")
    sc = _scenario(table, where)
    p = dataclasses.replace(params, episode_s=_duration(_timed(sc, params), params, where))
    try:
        sc.substeps(p)
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None
    states = initial_states(table["x0"], where) if "x0" in table else [(0.0, 0.0, 0.0)]
    given = (
        numbers(table["v0"], where, "v0", minimum=0.0, maximum=MAX_SPEED) if "v0" in table else None
    )
    la = sc.lead_accel
    cases: list[ScenarioCase] = []
    for i, x0 in enumerate(states):
        for v0 in given or [sc.initial_speed(p, x0)]:
            try:
                sc.check(p, x0, v0)
            except UserInputError as exc:
                raise UserInputError(f"{where}: {exc}") from None
            case = HighwayCase(
                table["name"], "highway", x0, v0, i, lead_accel=la, duration_s=sc.duration_s
            )
            cases.append(dataclasses.replace(case, highway=sc))
    return cases


def _timed(sc: HighwayScenario, params: ACCParams) -> HighwayScenario:
    """Without ``duration_s`` or a cycle, the batch's ``episode_s`` (``[quick]`` shortens it)."""
    if sc.duration_s is None and sc.lead_cycle is None:
        return dataclasses.replace(sc, duration_s=params.episode_s)
    return sc


def _duration(sc: HighwayScenario, params: ACCParams, where: str) -> float:
    try:
        return sc.duration(params)
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None


def episode(
    case: ScenarioCase, controller: Controller, plant: Any, params: ACCParams, seed: int
) -> EpisodeResult:
    """One highway-env episode of ``case``; ``seed`` seeds the traffic."""
    from sumo_acc.highway.runner import highway_episode

    if not isinstance(case, HighwayCase):
        raise TypeError(f"kind 'highway' runs HighwayCase cases, got {type(case).__name__}")
    sc = _timed(case.highway, params)
    if case.duration_s is not None and case.duration_s != sc.duration_s:
        sc = dataclasses.replace(sc, duration_s=case.duration_s)
    return highway_episode(controller, sc, plant, np.array(case.x0), case.v0, params, seed)
