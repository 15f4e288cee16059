"""Batches built in code: the mapping a batch file would hold, run by the batch engine.

The commands ``episode``, ``sumo``, ``table`` and ``hfm-speeds`` describe their runs as such a
mapping and check it with :func:`sumo_acc.batch.spec.parse_batch`, the path a TOML file takes,
so a command line and a batch file mean the same episodes (docs/runner.md). Light imports: the
batch engine is imported when a batch runs.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from sumo_acc.controllers import ControllerSpec
from sumo_acc.params import ACCParams
from sumo_acc.plants import PlantSpec

if TYPE_CHECKING:
    from sumo_acc.batch.runner import Outcome, WorkerPool
    from sumo_acc.batch.spec import BatchSpec, Episode

_DEFAULTS = ControllerSpec("")


class Run(NamedTuple):
    """One finished episode of a batch built in code."""

    episode: Episode
    outcome: Outcome
    controller: int  # position of its [[controllers]] entry in the batch (one per unswept table)


def controller_table(spec: ControllerSpec, name: str | None = None) -> dict[str, Any]:
    """A ``[[controllers]]`` table for ``spec``: its kind and the fields it sets."""
    table: dict[str, Any] = {"kind": spec.kind}
    if name is not None:
        table["name"] = name
    if spec.kind == "mpc":
        table["horizon"] = spec.horizon
    for field in ("agent", "n_steps", "solver", "replan_tol"):
        value = getattr(spec, field)
        if value != getattr(_DEFAULTS, field):
            table[field] = str(value) if isinstance(value, Path) else value
    return table


def plant_table(spec: PlantSpec) -> dict[str, Any]:
    """A ``[[plants]]`` table for ``spec``."""
    table: dict[str, Any] = {"kind": spec.kind}
    if spec.delay is not None:
        table["delay"] = spec.delay
    return table


def batch_doc(
    name: str,
    scenarios: list[dict[str, Any]],
    controllers: list[dict[str, Any]],
    plants: list[dict[str, Any]],
    params: ACCParams | None = None,
    seeds: tuple[int, ...] = (0,),
    trajectories: bool = False,
) -> dict[str, Any]:
    """A batch mapping; ``params`` None keeps every ACCParams default (an empty ``[params]``)."""
    return {
        "batch": {"name": name, "seeds": list(seeds), "trajectories": trajectories},
        "params": {} if params is None else dataclasses.asdict(params),
        "scenarios": scenarios,
        "controllers": controllers,
        "plants": plants,
    }


def parse(doc: dict[str, Any]) -> BatchSpec:
    """Check ``doc`` as a batch file; relative paths in it are the current folder's."""
    from sumo_acc.batch.spec import parse_batch

    return parse_batch(doc, Path.cwd() / f"sumo-acc {doc['batch']['name']}")


def build_first(spec: ControllerSpec, params: ACCParams) -> float:
    """Build (and cache) the controller the batch engine will use for ``spec``; its build [s].

    Checking a batch builds its controllers, so a command that reports the build time builds
    first, here (an agent path keyed as the batch records it: resolved).
    """
    from sumo_acc.batch.cache import cached_controller

    agent = None if spec.agent is None else Path(spec.agent).resolve()
    return cached_controller(dataclasses.replace(spec, agent=agent), params)[1]


def run(
    doc: dict[str, Any], pool: WorkerPool | None = None, raise_errors: bool = False
) -> list[Run]:
    """Check and run ``doc`` with no results folder: each episode with its outcome, in order.

    In this process unless ``pool`` is given (see :func:`sumo_acc.batch.runner.run_in_memory`).
    """
    from sumo_acc.batch.runner import run_in_memory

    spec = parse(doc)
    episodes = spec.episodes()
    outcomes = run_in_memory(spec, pool, raise_errors)
    return [
        Run(ep, out, spec.controllers.index(ep.controller))
        for ep, out in zip(episodes, outcomes, strict=True)
    ]
