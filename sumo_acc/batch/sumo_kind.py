"""The batch scenario kind ``sumo``: an episode on a SUMO route file (docs/traffic.md).

A ``kind = "sumo"`` table is a :class:`SumoScenario`: ``route`` (one path or a list; relative
paths are looked up beside the batch file, then in the project folder), with ``x0`` and ``v0``
as for the ``com`` kind (defaults: the route file's own). It runs through
``sumo_acc.traffic.sumo_episode`` (imported only when needed), i.e. the SUMO scene inside the
same :class:`~sumo_acc.loop.ControlLoop` as every other episode. The episode lasts as long as the
scenario says (a drive cycle sets its own length), or ``duration_s`` [s] if that is shorter.
``sumo_options``: a table of SUMO's own options passed through (``fcd-output = "fcd.xml"``;
docs/traffic.md, "SUMO options").
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from sumo_acc.batch.case import (
    ScenarioCase,
    ScenarioKind,
    initial_states,
    resolve_path,
    scenario_config,
)
from sumo_acc.controllers import Controller
from sumo_acc.errors import UserInputError
from sumo_acc.loop import EpisodeResult
from sumo_acc.params import MAX_SPEED, PARAM_RANGES, ACCParams
from sumo_acc.validation import number, numbers


def _traffic() -> Any:
    """The SUMO traffic package (imported only when a SUMO scenario is parsed or run)."""
    return importlib.import_module("sumo_acc.traffic")


def _sumo_cases(
    path: Path,
    where: str,
    states: list[tuple[float, float, float]] | None,
    speeds: list[float] | None,
    duration: float | None,
    params: ACCParams,
) -> list[tuple[tuple[float, float, float], int, float]]:
    """(x0, state index, v0) of one route file, each checked against the route's start."""
    traffic = _traffic()
    try:
        scenario = traffic.load_scenario(path)
    except UserInputError as exc:
        raise UserInputError(f"{where}: route {path.name}: {exc}") from None
    short = duration is not None and duration < scenario.duration
    run = dataclasses.replace(scenario, duration=duration) if short else scenario
    out = []
    for i, x0 in enumerate(states or [tuple(scenario.x0)]):
        for v0 in speeds or [float(traffic.initial_speed(scenario, x0))]:
            try:  # the route's start checks, before any episode runs
                run.check(params, x0, v0)
            except UserInputError as exc:
                raise UserInputError(f"{where}: route {path.name}: {exc}") from None
            out.append((x0, i, v0))
    return out


@dataclass(frozen=True)
class SumoScenario:
    """A ``kind = "sumo"`` table (the module docstring); its keys are these fields.

    ``route``, ``x0`` and ``v0`` may be given as one value or a list; absent ``x0`` / ``v0``
    are the route file's own.
    """

    route: tuple[str, ...] = ()  # route files (.rou.xml), resolved against the batch file
    x0: tuple[tuple[float, float, float], ...] | None = None  # states [m, m/s, m/s^2]
    v0: tuple[float, ...] | None = None  # ego initial speeds [m/s]
    duration_s: float | None = None  # at most this long [s]
    sumo_options: Any = None  # SUMO's own options, a table (checked against SUMO's)
    sumo_backend: Literal["auto", "libsumo", "traci"] = "auto"
    quiet: bool = False  # SUMO's warnings off
    gui: bool = False  # live in sumo-gui (traci; needs a display)


def _sumo_config(table: Mapping[str, Any], where: str) -> SumoScenario:
    if "route" not in table:
        raise UserInputError(f"{where}: route (a .rou.xml file) is required for kind 'sumo'")
    shapes = {
        "route": lambda v: tuple(v) if isinstance(v, list) else (v,),
        "x0": lambda v: tuple(initial_states(v, where)),
        "v0": lambda v: tuple(numbers(v, where, "v0", minimum=0.0, maximum=MAX_SPEED)),
    }
    cfg = scenario_config(SumoScenario, table, where, shapes)
    if not cfg.route:
        raise UserInputError(f"{where}: route must not be an empty list")
    return cfg


def _expand_sumo(
    table: Mapping[str, Any], where: str, base: Path, params: ACCParams
) -> list[ScenarioCase]:
    """Route files x ego speeds x states; each route file is read and checked now.

    ``x0`` and ``v0`` default to the route file's own (its ``x0`` param and the ego's
    ``departSpeed``, or with a lead cycle the cycle's first speed minus e_v0).
    """
    cfg = _sumo_config(table, where)
    paths = [resolve_path(r, where, "route", base) for r in cfg.route]
    states = list(cfg.x0) if cfg.x0 is not None else None
    speeds = list(cfg.v0) if cfg.v0 is not None else None
    duration = None
    if cfg.duration_s is not None:
        longest = PARAM_RANGES["episode_s"][1]
        duration = number(cfg.duration_s, where, "duration_s", params.dt, longest)
        params.steps(duration, f"{where}: duration_s")
    options = _sumo_options(cfg, where)
    run = _sumo_run(cfg, where)
    return [
        ScenarioCase(
            table["name"],
            "sumo",
            x0,
            v0,
            i,
            route=str(path),
            duration_s=duration,
            sumo_options=options,
            **run,
        )
        for path in paths
        for x0, i, v0 in _sumo_cases(path, where, states, speeds, duration, params)
    ]


def _sumo_run(cfg: SumoScenario, where: str) -> dict[str, Any]:
    """How SUMO runs: ``sumo_backend``, ``quiet`` and ``gui`` (checked as the CLI checks them)."""
    if cfg.gui:
        if cfg.sumo_backend == "libsumo":
            raise UserInputError(f"{where}: gui runs sumo-gui through traci, not libsumo")
        from sumo_acc.traffic.session import check_display

        check_display(f"{where}: gui")
    return {"sumo_backend": cfg.sumo_backend, "sumo_quiet": cfg.quiet, "sumo_gui": cfg.gui}


def _sumo_options(cfg: SumoScenario, where: str) -> tuple[tuple[str, str], ...]:
    """The ``sumo_options`` table (SUMO option -> value), checked against SUMO's options."""
    value = {} if cfg.sumo_options is None else cfg.sumo_options
    if not isinstance(value, Mapping):
        raise UserInputError(f"{where}: sumo_options must be a table of SUMO option = value")
    if not value:
        return ()
    from sumo_acc.traffic.options import check_options

    return tuple(check_options(value, f"{where}: sumo_options").items())


def sumo_episode_fn(
    case: ScenarioCase, controller: Controller, plant: Any, params: ACCParams, seed: int
) -> EpisodeResult:
    """A SUMO episode through the SUMO helper's ``sumo_episode`` (the common control loop).

    Length: the scenario's (a drive cycle sets its own), cut to ``duration_s`` if the case has one.
    """
    traffic = _traffic()
    scenario = traffic.load_scenario(Path(case.route))
    if case.duration_s is not None and case.duration_s < scenario.duration:
        scenario = dataclasses.replace(scenario, duration=case.duration_s)
    setup = traffic.SumoSetup(case.sumo_backend, case.sumo_gui, case.sumo_options, case.sumo_quiet)
    return traffic.sumo_episode(
        controller, scenario, plant, np.array(case.x0), case.v0, params, seed, sumo=setup
    )


KIND = ScenarioKind(
    keys=frozenset(f.name for f in dataclasses.fields(SumoScenario)),
    expand=_expand_sumo,
    episode=sumo_episode_fn,
)
