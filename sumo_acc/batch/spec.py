"""Batch definitions: a TOML file naming scenarios x controllers x plants x seeds.

Everything in the file is checked when it is loaded, before any episode runs: unknown tables and
keys, wrong types and bad values raise a one-line :class:`~sumo_acc.errors.UserInputError` naming
the file, the table and the key. The file format::

    [batch]
    name = "sec4_2_grids"           # results go to OUT/<name>/ (letters, digits, - and _)
    description = "..."              # optional
    seeds = [0]                      # optional, default [0]
    trajectories = true              # optional: keep the per-step logs (default true)

    [params]                         # optional: any field of ACCParams, e.g.
    episode_s = 20.0                 # episode length [s]

    [[scenarios]]                    # one or more; see sumo_acc.batch.scenarios for the kinds
    name = "normal"
    kind = "com"
    grid = "normal"

    [[controllers]]                  # one or more: kind plus any ControllerSpec field;
    kind = "mpc"                     # a list of values is a sweep
    horizon = [2.5, 5.0]

    [[plants]]                       # optional (default: the COM): kind plus any PlantSpec field
    kind = "com"
    delay = [0.1, 0.2]

    [quick]                          # optional: how `sumo-acc reproduce --quick` reduces it
    max_states = 3                   # at most this many initial states per scenario and speed
    max_speeds = 2                   # at most this many ego speeds per scenario (first, last)
    episode_s = 5.0                  # a shorter episode
    duration_s = 60.0                # SUMO scenarios (drive cycles) cut to this length [s]

Controller and plant kinds are looked up by name in ``CONTROLLERS`` and ``PLANTS`` when the
batch runs (:meth:`BatchSpec.unavailable` lists the ones not registered), so a new controller or
plant needs no change here.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import re
import tomllib
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_acc.batch.cache import cached_controller
from sumo_acc.batch.scenarios import SCENARIO_KINDS, ScenarioCase, resolve_path
from sumo_acc.configs import convert, field_types, from_mapping
from sumo_acc.controllers import CONTROLLERS, ControllerSpec, with_plant_delay
from sumo_acc.errors import UserInputError
from sumo_acc.params import MAX_SEED, ACCParams, is_multiple
from sumo_acc.paths import project_root
from sumo_acc.plants import PLANTS, PlantSpec, make_plant

_TOP = {"batch", "params", "scenarios", "controllers", "plants", "quick"}
_BATCH_KEYS = {"name", "description", "seeds", "trajectories"}
_QUICK_KEYS = {"max_states", "max_speeds", "episode_s", "duration_s"}
_SHORT = {"horizon": "h", "n_steps": "n", "delay": "delay"}
_NAME_RE = re.compile(r"^[A-Za-z0-9_.-]+$")


def portable(path: str | Path) -> str:
    """A path as recorded: relative to the project folder when inside it, else absolute."""
    if not path:
        return ""
    p = Path(path)
    try:
        return p.resolve().relative_to(project_root()).as_posix()
    except ValueError:
        return str(p)


@dataclass(frozen=True)
class ControllerEntry:
    """One controller of the batch (one point of a sweep)."""

    spec: ControllerSpec
    label: str  # how tables name it, e.g. "mpc h=5"
    given: tuple[str, ...]  # ControllerSpec fields the file set


@dataclass(frozen=True)
class PlantEntry:
    """One plant of the batch."""

    spec: PlantSpec
    label: str  # e.g. "com delay=0.2"


@dataclass(frozen=True)
class Episode:
    """One episode of a batch: a case, a controller, a plant, a seed."""

    index: int  # position in the batch's cross product [-]
    batch: str
    case: ScenarioCase
    controller: ControllerEntry
    plant: PlantEntry
    seed: int
    params: ACCParams
    trajectory: bool  # keep the per-step log

    @property
    def id(self) -> str:
        """A stable id from the episode's configuration (not its position): resume key."""
        case = dataclasses.asdict(self.case)
        case["route"] = portable(case["route"])
        cfg = {
            "batch": self.batch,
            "case": case,
            "controller": {
                k: portable(v) if isinstance(v, Path) else v
                for k, v in dataclasses.asdict(self.controller.spec).items()
            },
            "plant": dataclasses.asdict(self.plant.spec),
            "seed": self.seed,
            "params": dataclasses.asdict(self.params),
        }
        text = json.dumps(cfg, sort_keys=True, default=str)
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def config(self) -> dict[str, Any]:
        """Flat configuration columns of the episode's result row."""
        spec = self.controller.spec
        out: dict[str, Any] = {
            "batch": self.batch,
            "episode_id": self.id,
            "index": self.index,
            **self.case.config(),
            "controller": self.controller.label,
            "controller_kind": spec.kind,
            "horizon": spec.horizon if "horizon" in self.controller.given else math.nan,
            "route": portable(self.case.route),
            "agent": portable(spec.agent) if spec.agent is not None else "",
            "n_steps": spec.n_steps if spec.n_steps is not None else -1,
            "plant": self.plant.label,
            "plant_kind": self.plant.spec.kind,
            "delay": math.nan if self.plant.spec.delay is None else self.plant.spec.delay,
            "seed": self.seed,
            "episode_s": self.params.episode_s,
        }
        return out


def _bound(ctrl: ControllerEntry, plant: PlantEntry) -> ControllerEntry:
    """``ctrl`` with a controller delay of "auto" set to the plant's (docs/mpc.md)."""
    spec = with_plant_delay(ctrl.spec, plant.spec.delay)
    return ctrl if spec is ctrl.spec else dataclasses.replace(ctrl, spec=spec)


@dataclass(frozen=True)
class BatchSpec:
    """A validated batch file."""

    name: str
    source: Path  # the file it came from
    description: str
    seeds: tuple[int, ...]
    trajectories: bool
    params: ACCParams
    scenarios: tuple[tuple[str, str, tuple[ScenarioCase, ...]], ...]  # (name, kind, cases)
    controllers: tuple[ControllerEntry, ...]
    plants: tuple[PlantEntry, ...]
    quick: Mapping[str, Any] = field(default_factory=dict, compare=False)
    is_quick: bool = False  # this is the [quick] version (a smoke test, not the experiment)
    # controllers that could not be built (only when loaded with strict=False): label -> why
    unbuildable: Mapping[str, str] = field(default_factory=dict, compare=False)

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

    def unavailable(self) -> list[str]:
        """Parts of the batch whose kind is not registered (yet), one message each."""
        out = []
        for name, kind, _ in self.scenarios:
            why = SCENARIO_KINDS[kind].available()
            if why:
                out.append(f"scenario {name!r} (kind {kind!r}): {why}")
        for c in self.controllers:
            if c.label in self.unbuildable:
                out.append(f"controller {c.label!r}: {self.unbuildable[c.label]}")
            elif c.spec.kind not in CONTROLLERS:
                out.append(
                    f"controller {c.label!r}: kind {c.spec.kind!r} is not registered "
                    f"(have {', '.join(sorted(CONTROLLERS))})"
                )
        for p in self.plants:
            if p.spec.kind not in PLANTS:
                out.append(
                    f"plant {p.label!r}: kind {p.spec.kind!r} is not registered "
                    f"(have {', '.join(sorted(PLANTS))})"
                )
        return out

    def available_only(self) -> BatchSpec | None:
        """This batch without its unregistered parts, or None when nothing is left to run."""
        scen = tuple(s for s in self.scenarios if SCENARIO_KINDS[s[1]].available() is None)
        ctrl = tuple(
            c
            for c in self.controllers
            if c.spec.kind in CONTROLLERS and c.label not in self.unbuildable
        )
        plants = tuple(p for p in self.plants if p.spec.kind in PLANTS)
        if not (scen and ctrl and plants):
            return None
        return dataclasses.replace(self, scenarios=scen, controllers=ctrl, plants=plants)

    def reduced(self) -> BatchSpec:
        """The ``[quick]`` version: fewer initial states, shorter episodes (as the file says)."""
        spec = dataclasses.replace(self, is_quick=True)
        if "episode_s" in self.quick:
            params = dataclasses.replace(self.params, episode_s=self.quick["episode_s"])
            spec = dataclasses.replace(spec, params=params)
        if "max_states" in self.quick:
            m = self.quick["max_states"]
            scen = []
            for name, kind, cases in spec.scenarios:
                scen.append((name, kind, _subsample(cases, m)))
            spec = dataclasses.replace(spec, scenarios=tuple(scen))
        if "max_speeds" in self.quick:
            m = self.quick["max_speeds"]
            spec = dataclasses.replace(
                spec,
                scenarios=tuple(
                    (name, kind, _fewer_speeds(cases, m)) for name, kind, cases in spec.scenarios
                ),
            )
        if "duration_s" in self.quick:
            cap = float(self.quick["duration_s"])
            spec = dataclasses.replace(
                spec,
                scenarios=tuple(
                    (
                        name,
                        kind,
                        tuple(
                            dataclasses.replace(c, duration_s=min(c.duration_s or cap, cap))
                            if kind == "sumo"
                            else c
                            for c in cases
                        ),
                    )
                    for name, kind, cases in spec.scenarios
                ),
            )
        return spec


def _spread(n: int, m: int) -> list[int]:
    """At most ``m`` indices of ``range(n)``, evenly spaced, first and last included."""
    if n <= m:
        return list(range(n))
    return sorted({round(i * (n - 1) / max(m - 1, 1)) for i in range(m)})


def _fewer_speeds(cases: tuple[ScenarioCase, ...], m: int) -> tuple[ScenarioCase, ...]:
    speeds = sorted({c.v0 for c in cases})
    keep = {speeds[i] for i in _spread(len(speeds), m)}
    return tuple(c for c in cases if c.v0 in keep)


def _subsample(cases: tuple[ScenarioCase, ...], m: int) -> tuple[ScenarioCase, ...]:
    """At most ``m`` cases per (route, v0) group, evenly spaced over its states."""
    groups: dict[tuple[str, float], list[ScenarioCase]] = {}
    for c in cases:
        groups.setdefault((c.route, c.v0), []).append(c)
    out: list[ScenarioCase] = []
    for group in groups.values():
        out += [group[i] for i in _spread(len(group), m)]
    return tuple(out)


# ---------------------------------------------------------------- parsing


def _check_keys(table: Any, allowed: set[str] | frozenset[str], where: str) -> None:
    if not isinstance(table, dict):
        raise UserInputError(f"{where} must be a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise UserInputError(
                f"{where}: unknown key {key!r}; allowed: {', '.join(sorted(allowed))}"
            )


def _tables(doc: Mapping[str, Any], key: str, src: str, required: bool) -> list[dict[str, Any]]:
    value = doc.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise UserInputError(f"{src}: {key} must be an array of tables ([[{key}]])")
    if required and not value:
        raise UserInputError(f"{src}: at least one [[{key}]] table is required")
    return value


def _kind(table: Mapping[str, Any], where: str) -> str:
    kind = table.get("kind")
    if not isinstance(kind, str) or not kind:
        raise UserInputError(f"{where}: kind (a name) is required")
    return kind


def _sweep_values(value: Any, what: str, tp: Any) -> list[Any]:
    """The values of one key: a list is a sweep (a list of lists for a list-valued field)."""
    listed = typing.get_origin(tp) is tuple
    sweep = isinstance(value, list) and (not listed or all(isinstance(v, list) for v in value))
    values = value if sweep else [value]
    if not values:
        raise UserInputError(f"{what} must not be an empty list")
    if _is_path(tp):  # checked and resolved against the batch file's folder by the caller
        return [convert(v, str | None, what) for v in values]
    return [convert(v, tp, what) for v in values]


def _is_path(tp: Any) -> bool:
    return tp is Path or Path in typing.get_args(tp)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, Path):
        return v.stem
    return str(v)


def _parse_entries(
    tables: list[dict[str, Any]], section: str, cls: type, src: str, base: Path
) -> list[tuple[Any, str, tuple[str, ...], str]]:
    types = field_types(cls)
    allowed = set(types) | {"name"}
    out = []
    for i, table in enumerate(tables):
        where = f"{src}: [[{section}]] #{i + 1}"
        _check_keys(table, allowed, where)
        kind = _kind(table, where)
        label = table.get("name", kind)
        if not isinstance(label, str) or not label:
            raise UserInputError(f"{where}: name must be a non-empty string")
        given = tuple(k for k in table if k not in ("kind", "name"))
        sweeps = {k: _sweep_values(table[k], f"{where}: {k}", types[k]) for k in given}
        for combo in itertools.product(*sweeps.values()) if sweeps else [()]:
            values = dict(zip(sweeps, combo, strict=True))
            for k, v in list(values.items()):
                if _is_path(types[k]) and v is not None:
                    values[k] = resolve_path(v, where, k, base)
            lab = " ".join([label] + [f"{_SHORT.get(k, k)}={_fmt(v)}" for k, v in values.items()])
            out.append((cls(kind=kind, **values), lab, given, where))
    return out


def parse_batch(doc: Mapping[str, Any], source: Path, strict: bool = True) -> BatchSpec:
    """Validate a parsed TOML document; see the module docstring for the format.

    Each registered controller is built once to let it check its own values. With
    ``strict=False`` a controller that cannot be built (e.g. a DRL agent not shipped yet) is
    listed in :meth:`BatchSpec.unavailable` instead of failing the whole file.
    """
    src = str(source)
    _check_keys(doc, _TOP, src)
    if "batch" not in doc:
        raise UserInputError(f"{src}: a [batch] table with a name is required")
    batch = doc["batch"]
    _check_keys(batch, _BATCH_KEYS, f"{src}: [batch]")
    name = batch.get("name")
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise UserInputError(
            f"{src}: [batch] name must be letters, digits, '.', '-' or '_', got {name!r}"
        )
    description = batch.get("description", "")
    if not isinstance(description, str):
        raise UserInputError(f"{src}: [batch] description must be a string")
    seeds = batch.get("seeds", [0])
    if (
        not isinstance(seeds, list)
        or not seeds
        or not all(
            isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= MAX_SEED for s in seeds
        )
    ):
        raise UserInputError(
            f"{src}: [batch] seeds must be a non-empty list of integers in [0, {MAX_SEED}]"
            " (SUMO's seed is a C int)"
        )
    if len(set(seeds)) != len(seeds):
        raise UserInputError(f"{src}: [batch] seeds has duplicates: {seeds}")
    traj = batch.get("trajectories", True)
    if not isinstance(traj, bool):
        raise UserInputError(f"{src}: [batch] trajectories must be true or false")

    raw_params = doc.get("params", {})
    if not isinstance(raw_params, dict):
        raise UserInputError(f"{src}: [params] must be a table, got {type(raw_params).__name__}")
    params = from_mapping(ACCParams, raw_params, f"{src}: [params]")

    quick = doc.get("quick", {})
    _check_keys(quick, _QUICK_KEYS, f"{src}: [quick]")
    for key in ("max_states", "max_speeds"):
        if key in quick and not (
            isinstance(quick[key], int) and not isinstance(quick[key], bool) and quick[key] >= 1
        ):
            raise UserInputError(f"{src}: [quick] {key} must be an integer >= 1")
    if "duration_s" in quick:
        d = quick["duration_s"]
        if (
            isinstance(d, bool)
            or not isinstance(d, (int, float))
            or not (math.isfinite(d) and d > 0 and is_multiple(float(d), params.dt))
        ):
            raise UserInputError(
                f"{src}: [quick] duration_s must be a positive multiple of dt, got {d!r}"
            )
    if "episode_s" in quick:
        try:
            dataclasses.replace(params, episode_s=float(quick["episode_s"]))
        except (UserInputError, TypeError, ValueError):
            raise UserInputError(
                f"{src}: [quick] episode_s must be a positive multiple of dt, "
                f"got {quick['episode_s']!r}"
            ) from None

    base = source.parent
    scenarios = []
    seen: set[str] = set()
    for i, table in enumerate(_tables(doc, "scenarios", src, required=True)):
        where = f"{src}: [[scenarios]] #{i + 1}"
        if not isinstance(table.get("name"), str) or not table["name"]:
            raise UserInputError(f"{where}: name (a string) is required")
        if table["name"] in seen:
            raise UserInputError(f"{where}: name {table['name']!r} is used twice")
        seen.add(table["name"])
        kind = _kind(table, where)
        if kind not in SCENARIO_KINDS:
            raise UserInputError(
                f"{where}: kind {kind!r} is not known; choose one of {', '.join(SCENARIO_KINDS)}"
            )
        sk = SCENARIO_KINDS[kind]
        _check_keys(table, sk.keys | {"name", "kind"}, where)
        scenarios.append((table["name"], kind, tuple(sk.expand(table, where, base, params))))

    controllers = []
    unbuildable: dict[str, str] = {}
    for spec, label, given, where in _parse_entries(
        _tables(doc, "controllers", src, required=True), "controllers", ControllerSpec, src, base
    ):
        if "horizon" in given:
            try:
                params.steps(spec.horizon, "horizon")
            except UserInputError as exc:
                raise UserInputError(f"{where}: {exc}") from None
        if spec.n_steps is not None and spec.n_steps < 1:
            raise UserInputError(f"{where}: n_steps must be >= 1, got {spec.n_steps}")
        if spec.kind in CONTROLLERS:  # build it now: the controller checks its own values
            try:
                cached_controller(spec, params)
            except UserInputError as exc:
                if strict:
                    raise UserInputError(f"{where}: {exc}") from None
                unbuildable[label] = f"cannot be built: {exc}"
        controllers.append(ControllerEntry(spec, label, given))
    plant_tables = _tables(doc, "plants", src, required=False) or [{"kind": "com"}]
    plants = []
    for spec, label, _given, where in _parse_entries(plant_tables, "plants", PlantSpec, src, base):
        if spec.kind in PLANTS:  # build it once: the plant validates its own values
            try:
                make_plant(spec, params)
            except UserInputError as exc:
                raise UserInputError(f"{where}: {exc}") from None
        plants.append(PlantEntry(spec, label))
    labels = [c.label for c in controllers]
    if len(set(labels)) != len(labels):
        raise UserInputError(f"{src}: two [[controllers]] have the same name; set name = ...")
    return BatchSpec(
        name=name,
        source=source,
        description=description,
        seeds=tuple(seeds),
        trajectories=traj,
        params=params,
        scenarios=tuple(scenarios),
        controllers=tuple(controllers),
        plants=tuple(plants),
        quick=dict(quick),
        unbuildable=unbuildable,
    )


def load_batch(path: str | Path, strict: bool = True) -> BatchSpec:
    """Read and validate a batch file, or raise a one-line error naming the file and key.

    ``strict=False``: see :func:`parse_batch`.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UserInputError(f"cannot read batch file {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise UserInputError(f"cannot read batch file {path}: not UTF-8 text") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{path}: not valid TOML: {exc}") from None
    return parse_batch(doc, path.resolve(), strict=strict)
