"""What a validated batch is: its components, its episodes and each episode's result columns.

Columns (docs/batch.md, "Columns"): every row carries the fixed columns (batch, episode id,
scenario, ``controller_kind``, ``plant_kind``, seed, ...) and one column per config field of every
registered controller and plant, named by the field (``horizon``, ``agent``, ``delay``, ``mass``);
a field the row's component does not have is ``None`` (null in Parquet), the only missing-value
marker. The registries guarantee that a field name means one thing within a role
(:meth:`~sumo_acc.registry.Registry.fields`); :func:`config_columns` checks that no name is shared
between roles or with a fixed column. The labels (``controller``, ``plant``) are display text,
generated from the config; rows are selected by the other columns, never by a label.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_acc.batch.case import ScenarioCase
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.params import ACCParams
from sumo_acc.paths import project_root
from sumo_acc.plants import PLANTS

FIXED_COLUMNS = (
    "batch",
    "episode_id",
    "index",
    "controller",
    "controller_kind",
    "plant",
    "plant_kind",
    "seed",
    "episode_s",
)


def portable(path: str | Path | None) -> str | None:
    """A path as recorded: relative to the project folder when inside it, else absolute."""
    if not path:
        return None
    p = Path(path)
    try:
        return p.resolve().relative_to(project_root()).as_posix()
    except ValueError:
        return str(p)


def _plain(value: Any) -> Any:
    """A config value as a result cell: paths portable, tuples as lists."""
    if isinstance(value, Path):
        return portable(value)
    if isinstance(value, tuple):
        return list(value)
    return value


def _asdict(config: Any) -> dict[str, Any]:
    """A config's fields by name (shallow: paths and tuples stay as they are)."""
    return {f.name: getattr(config, f.name) for f in dataclasses.fields(config)}


@functools.cache
def config_columns() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The controller and plant field columns; raises if a name would hold two meanings."""
    ctrl, plant = tuple(CONTROLLERS.fields()), tuple(PLANTS.fields())
    case = tuple(ScenarioCase.columns())
    taken = set(FIXED_COLUMNS) | set(case)
    for role, names in (("controller", ctrl), ("plant", plant)):
        clash = taken & set(names)
        if clash:
            raise TypeError(f"{role} config field(s) {sorted(clash)} clash with other columns")
        taken |= set(names)
    return ctrl, plant


def _fields(names: tuple[str, ...], config: Any) -> dict[str, Any]:
    """``config``'s value of each column in ``names``; None for the fields it does not have."""
    mine = _asdict(config)
    return {n: _plain(mine[n]) if n in mine else None for n in names}


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, Path):
        return value.stem
    return str(value)


def label_of(name: str, config: Any, given: tuple[str, ...]) -> str:
    """Display text from a config: its name, then ``key=value`` for each field the file set.

    A field's ``metadata["abbrev"]`` shortens its key (MPC's horizon: ``mpc h=5``).
    """
    meta = {f.name: f.metadata for f in dataclasses.fields(config)}
    parts = [f"{meta[k].get('abbrev', k)}={_fmt(getattr(config, k))}" for k in given]
    return " ".join([name, *parts])


@dataclass(frozen=True)
class ComponentEntry:
    """One controller or plant of the batch (one point of a sweep)."""

    kind: str  # its registered name
    config: Any  # its registered config class's instance
    label: str  # display text, e.g. "mpc h=5" (never used to select rows)
    given: tuple[str, ...] = ()  # config fields the batch file set

    @property
    def spec(self) -> Any:
        """The config (the name the runner has used for it)."""
        return self.config

    def identity(self) -> dict[str, Any]:
        """Kind and every field, as plain values (for episode ids)."""
        return {"kind": self.kind, **{k: _plain(v) for k, v in _asdict(self.config).items()}}


ControllerEntry = ComponentEntry
PlantEntry = ComponentEntry


def _bound(ctrl: ComponentEntry, plant: ComponentEntry) -> ComponentEntry:
    """``ctrl`` with a model delay of "auto" set to the plant's delay (docs/mpc.md)."""
    from sumo_acc.controllers import with_plant_delay

    config = with_plant_delay(ctrl.config, getattr(plant.config, "delay", None))
    return ctrl if config is ctrl.config else dataclasses.replace(ctrl, config=config)


@dataclass(frozen=True)
class Episode:
    """One episode of a batch: a case, a controller, a plant, a seed."""

    index: int  # position in the batch's cross product [-]
    batch: str
    case: ScenarioCase
    controller: ComponentEntry
    plant: ComponentEntry
    seed: int
    params: ACCParams
    trajectory: bool  # keep the per-step log

    @functools.cached_property
    def id(self) -> str:
        """A stable id from the episode's configuration (not its position): resume key.

        Computed once per instance (a run asks for it several times per episode; the fields are
        frozen) and pickled with the episode, so a worker does not compute it again.
        """
        case = dataclasses.asdict(self.case)
        case["route"] = portable(case["route"])
        cfg = {
            "batch": self.batch,
            "case": case,
            "controller": self.controller.identity(),
            "plant": self.plant.identity(),
            "seed": self.seed,
            "params": dataclasses.asdict(self.params),
        }
        text = json.dumps(cfg, sort_keys=True, default=str)
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def config(self) -> dict[str, Any]:
        """Flat configuration columns of the episode's result row (see the module docstring)."""
        return {
            "batch": self.batch,
            "episode_id": self.id,
            "index": self.index,
            **self.case.config(),
            "route": portable(self.case.route),
            **component_columns(self.controller, self.plant),
            "seed": self.seed,
            "episode_s": self.params.episode_s,
        }

    def keys(self) -> dict[str, Any]:
        """The columns that join a vehicle row to its episode row (docs/batch.md "Platoons")."""
        return {"batch": self.batch, "episode_id": self.id, "index": self.index}


def component_columns(controller: ComponentEntry, plant: ComponentEntry) -> dict[str, Any]:
    """A controller's and a plant's columns: label, kind and one column per config field."""
    ctrl_cols, plant_cols = config_columns()
    return {
        "controller": controller.label,
        "controller_kind": controller.kind,
        **_fields(ctrl_cols, controller.config),
        "plant": plant.label,
        "plant_kind": plant.kind,
        **_fields(plant_cols, plant.config),
    }


Scenario = tuple[str, str, tuple[ScenarioCase, ...]]  # (name, kind, cases)


@dataclass(frozen=True)
class BatchSpec:
    """A validated batch file."""

    name: str
    source: Path  # the file it came from
    description: str
    seeds: tuple[int, ...]
    trajectories: bool
    params: ACCParams
    scenarios: tuple[Scenario, ...]
    controllers: tuple[ComponentEntry, ...]
    plants: tuple[ComponentEntry, ...]
    quick: Mapping[str, Any] = field(default_factory=dict, compare=False)
    is_quick: bool = False  # this is the [quick] version (a smoke test, not the experiment)

    def episodes(self) -> list[Episode]:
        """The cross product scenarios x controllers x plants x seeds, in a fixed order."""
        cases = [c for _, _, cs in self.scenarios for c in cs]
        combos = itertools.product(cases, self.controllers, self.plants, self.seeds)
        return [
            Episode(
                i, self.name, case, _bound(ctrl, plant), plant, seed, self.params, self.trajectories
            )
            for i, (case, ctrl, plant, seed) in enumerate(combos)
        ]

    def reduced(self) -> BatchSpec:
        """The ``[quick]`` version: fewer initial states, shorter episodes (as the file says)."""
        from sumo_acc.batch.reduction import reduced

        return reduced(self)
