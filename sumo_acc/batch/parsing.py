"""Batch files: a TOML file naming scenarios x controllers x plants x seeds, checked on load.

Everything in the file is checked when it is loaded, before any episode runs, and nothing is
built: unknown tables and keys, wrong types and bad values raise a one-line
:class:`~sumo_acc.errors.UserInputError` naming the file, the table and the key. A controller's or
plant's table is its registered config (:mod:`sumo_acc.registry`) plus ``kind`` and an optional
``name``; a list value is a sweep. The format is in docs/batch.md, section "The file".
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import re
import tomllib
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sumo_acc.batch.case import resolve_path
from sumo_acc.batch.model import BatchSpec, ComponentEntry, Scenario, label_of
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.configs import convert, field_types
from sumo_acc.configs import from_mapping as config_from_mapping
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.errors import UserInputError
from sumo_acc.params import MAX_SEED, ACCParams, is_multiple
from sumo_acc.plants import PLANTS
from sumo_acc.registry import RESERVED, Registry
from sumo_acc.validation import check_keys, int_at_least, seed_list

_TOP = {"batch", "params", "scenarios", "controllers", "plants", "quick"}
_BATCH_KEYS = {"name", "description", "seeds", "trajectories"}
_QUICK_KEYS = {"max_states", "max_speeds", "episode_s", "duration_s"}
_NAME_RE = re.compile(r"^[A-Za-z0-9_.-]+$")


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


def _is_path(tp: Any) -> bool:
    return tp is Path or Path in typing.get_args(tp)


def _sweep_values(value: Any, what: str, tp: Any) -> list[Any]:
    """The values of one key: a list is a sweep (a list of lists for a list-valued field)."""
    listed = typing.get_origin(tp) is tuple
    sweep = isinstance(value, list) and (not listed or all(isinstance(v, list) for v in value))
    values = value if sweep else [value]
    if not values:
        raise UserInputError(f"{what} must not be an empty list")
    if _is_path(tp):  # resolved against the batch file's folder by the caller
        return [convert(v, str | None, what) for v in values]
    return values


def _header(doc: Mapping[str, Any], src: str) -> tuple[str, str, tuple[int, ...], bool]:
    """The ``[batch]`` table: name, description, seeds, whether trajectories are kept."""
    if "batch" not in doc:
        raise UserInputError(f"{src}: a [batch] table with a name is required")
    batch = doc["batch"]
    where = f"{src}: [batch]"
    check_keys(batch, _BATCH_KEYS, where)
    name = batch.get("name")
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise UserInputError(f"{where} name must be letters, digits, '.', '-' or '_', got {name!r}")
    description = batch.get("description", "")
    if not isinstance(description, str):
        raise UserInputError(f"{where} description must be a string")
    seeds = seed_list(batch.get("seeds", [0]), where, MAX_SEED)
    traj = batch.get("trajectories", True)
    if not isinstance(traj, bool):
        raise UserInputError(f"{where} trajectories must be true or false")
    return name, description, seeds, traj


def _quick(doc: Mapping[str, Any], src: str, params: ACCParams) -> dict[str, Any]:
    """The ``[quick]`` table, each value checked (see :mod:`sumo_acc.batch.reduction`)."""
    quick = doc.get("quick", {})
    where = f"{src}: [quick]"
    check_keys(quick, _QUICK_KEYS, where)
    for key in ("max_states", "max_speeds"):
        if key in quick:
            int_at_least(quick[key], where, key, 1)
    if "duration_s" in quick:
        d = quick["duration_s"]
        if (
            isinstance(d, bool)
            or not isinstance(d, (int, float))
            or not (math.isfinite(d) and d > 0 and is_multiple(float(d), params.dt))
        ):
            raise UserInputError(f"{where} duration_s must be a positive multiple of dt, got {d!r}")
    if "episode_s" in quick:
        try:
            dataclasses.replace(params, episode_s=float(quick["episode_s"]))
        except (UserInputError, TypeError, ValueError):
            raise UserInputError(
                f"{where} episode_s must be a positive multiple of dt, got {quick['episode_s']!r}"
            ) from None
    return dict(quick)


def _scenarios(doc: Mapping[str, Any], src: str, base: Path, params: ACCParams) -> list[Scenario]:
    """Each ``[[scenarios]]`` table expanded by its kind into cases."""
    out: list[Scenario] = []
    for i, table in enumerate(_tables(doc, "scenarios", src, required=True)):
        where = f"{src}: [[scenarios]] #{i + 1}"
        name = table.get("name")
        if not isinstance(name, str) or not name:
            raise UserInputError(f"{where}: name (a string) is required")
        if any(name == s[0] for s in out):
            raise UserInputError(f"{where}: name {name!r} is used twice")
        kind = _kind(table, where)
        if kind not in SCENARIO_KINDS:
            raise UserInputError(
                f"{where}: kind {kind!r} is not known; choose one of {', '.join(SCENARIO_KINDS)}"
            )
        sk = SCENARIO_KINDS[kind]
        check_keys(table, sk.keys | RESERVED, where)
        out.append((name, kind, tuple(sk.expand(table, where, base, params))))
    return out


def _entries(
    registry: Registry, table: dict[str, Any], where: str, base: Path, params: ACCParams
) -> list[ComponentEntry]:
    """One table of a registered component, its sweeps expanded; each point checked, not built."""
    kind = _kind(table, where)
    types = field_types(registry.config_class(kind, where))
    check_keys(table, set(types) | RESERVED, where)
    label = table.get("name", kind)
    if not isinstance(label, str) or not label:
        raise UserInputError(f"{where}: name must be a non-empty string")
    given = tuple(k for k in table if k not in RESERVED)
    sweeps = {k: _sweep_values(table[k], f"{where}: {k}", types[k]) for k in given}
    out = []
    for combo in itertools.product(*sweeps.values()):
        values = dict(zip(sweeps, combo, strict=True))
        for k, v in values.items():
            if _is_path(types[k]) and v is not None:
                values[k] = resolve_path(v, where, k, base)
        config: Any = config_from_mapping(registry.config_class(kind), values, where)
        registry.check(config, params, where)
        out.append(ComponentEntry(kind, config, label_of(label, config, given), given))
    return out


def _components(
    registry: Registry,
    tables: list[dict[str, Any]],
    section: str,
    src: str,
    ctx: tuple[Path, ACCParams],
) -> tuple[ComponentEntry, ...]:
    """Every ``[[section]]`` table's entries; two entries may not share a label."""
    out: list[ComponentEntry] = []
    for i, table in enumerate(tables):
        out += _entries(registry, table, f"{src}: [[{section}]] #{i + 1}", *ctx)
    labels = [e.label for e in out]
    if len(set(labels)) != len(labels):
        raise UserInputError(f"{src}: two [[{section}]] have the same name; set name = ...")
    return tuple(out)


def parse_batch(doc: Mapping[str, Any], source: Path) -> BatchSpec:
    """Validate a parsed TOML document (docs/batch.md, "The file"); builds no component."""
    src = str(source)
    check_keys(doc, _TOP, src)
    name, description, seeds, traj = _header(doc, src)
    raw_params = doc.get("params", {})
    if not isinstance(raw_params, dict):
        raise UserInputError(f"{src}: [params] must be a table, got {type(raw_params).__name__}")
    params = config_from_mapping(ACCParams, raw_params, f"{src}: [params]")
    quick = _quick(doc, src, params)
    ctx = (source.parent, params)
    scenarios = tuple(_scenarios(doc, src, source.parent, params))
    controllers = _tables(doc, "controllers", src, required=True)
    plants = _tables(doc, "plants", src, required=False) or [{"kind": "com"}]
    return BatchSpec(
        name=name,
        source=source,
        description=description,
        seeds=seeds,
        trajectories=traj,
        params=params,
        scenarios=scenarios,
        controllers=_components(CONTROLLERS, controllers, "controllers", src, ctx),
        plants=_components(PLANTS, plants, "plants", src, ctx),
        quick=quick,
    )


def load_batch(path: str | Path) -> BatchSpec:
    """Read and validate a batch file, or raise a one-line error naming the file and key."""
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
    return parse_batch(doc, path.resolve())
