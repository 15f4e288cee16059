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

from sumo_acc import controllers, plants
from sumo_acc.params import ACCParams
from sumo_acc.registry import given_fields

if TYPE_CHECKING:
    from sumo_acc.batch.runner import Outcome, WorkerPool
    from sumo_acc.batch.spec import BatchSpec, Episode


class Run(NamedTuple):
    """One finished episode of a batch built in code."""

    episode: Episode
    outcome: Outcome
    controller: int  # position of its [[controllers]] entry in the batch (one per unswept table)


def _plain(value: Any) -> Any:
    return str(value) if isinstance(value, Path) else value


def controller_table(config: Any, name: str | None = None) -> dict[str, Any]:
    """A ``[[controllers]]`` table for a controller config: its kind and the fields it sets.

    A horizon is always written (labels say ``mpc h=5`` whether the default was given or not).
    """
    table: dict[str, Any] = {"kind": controllers.CONTROLLERS.kind_of(config)}
    if name is not None:
        table["name"] = name
    if hasattr(config, "horizon"):
        table["horizon"] = config.horizon
    table.update({k: _plain(v) for k, v in given_fields(config).items()})
    return table


def plant_table(config: Any) -> dict[str, Any]:
    """A ``[[plants]]`` table for a plant config: its kind and the fields it sets."""
    return {
        "kind": plants.PLANTS.kind_of(config),
        **{k: _plain(v) for k, v in given_fields(config).items()},
    }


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


def build_first(config: Any, params: ACCParams) -> float:
    """Build (and cache) the controller the batch engine will use for ``config``; its build [s].

    Checking a batch builds its controllers, so a command that reports the build time builds
    first, here (an agent path keyed as the batch records it: resolved).
    """
    from sumo_acc.batch.cache import cached_controller

    if getattr(config, "agent", None) is not None:
        config = dataclasses.replace(config, agent=Path(config.agent).resolve())
    return cached_controller(config, params)[1]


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
