"""The component registries: every registered config loads from a mapping and from flags, errors
are one line naming the place, field and what is allowed, and naming components imports nothing
heavy."""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from sumo_acc.batch.model import config_columns
from sumo_acc.configs import add_flags, columns, field_types, from_flags, from_mapping
from sumo_acc.controllers import CONTROLLERS
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants import PLANTS
from sumo_acc.registry import Component, Registry

COMPONENTS = [(r, k) for r in (CONTROLLERS, PLANTS) for k in r]
IDS = [f"{r.role}-{k}" for r, k in COMPONENTS]
HEAVY = ("casadi", "torch", "scipy", "numba", "pandas", "stable_baselines3", "libsumo", "jax")


def _other_value(tp: Any, value: Any) -> Any:
    """A valid value of type ``tp`` that differs from ``value`` (None where nothing else fits)."""
    if value is None:
        return None
    if isinstance(value, bool):
        return not value
    if isinstance(value, Path):
        return value
    if isinstance(value, (int, float)):
        return value * 0.5 if isinstance(value, float) else value + 1
    args = getattr(tp, "__args__", ())
    others = [a for a in args if isinstance(a, str) and a != value]
    return others[0] if others else value


@pytest.mark.parametrize(("registry", "kind"), COMPONENTS, ids=IDS)
def test_every_config_loads_from_a_mapping_and_from_flags(registry: Registry, kind: str) -> None:
    cls = registry.config_class(kind)
    assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen  # type: ignore[attr-defined]
    default = cls()
    assert registry.kind_of(default) == kind
    # the defaults written out as a table (a TOML table's plain values) read back equal
    plain = {k: str(v) if isinstance(v, Path) else v for k, v in columns(default).items()}
    assert from_mapping(cls, plain, "t.toml") == default
    parser = argparse.ArgumentParser()
    add_flags(parser, cls)
    assert from_flags(cls, parser.parse_args([])) == default
    # each field changed alone, once through a mapping and once through its flag
    for name, tp in field_types(cls).items():
        value = _other_value(tp, getattr(default, name))
        if value is None or value == getattr(default, name) or isinstance(value, bool):
            continue
        want = dataclasses.replace(default, **{name: value})
        assert from_mapping(cls, {name: value}, "t.toml") == want
        flag = "--" + name.replace("_", "-")
        assert from_flags(cls, parser.parse_args([flag, str(value)])) == want
    registry.check(default, ACCParams())  # the defaults pass the problem-dependent check


@pytest.mark.parametrize(("registry", "kind"), COMPONENTS, ids=IDS)
def test_unknown_keys_and_wrong_types_are_one_line_errors(registry: Registry, kind: str) -> None:
    cls = registry.config_class(kind)
    with pytest.raises(UserInputError) as info:
        from_mapping(cls, {"no_such_field": 1}, "f.toml: [[controllers]] #1")
    msg = str(info.value)
    assert msg.startswith("f.toml: [[controllers]] #1: unknown key(s) no_such_field")
    assert all(name in msg for name in field_types(cls)) and "\n" not in msg
    for name in field_types(cls):
        with pytest.raises(UserInputError) as info:
            from_mapping(cls, {name: {"a": 1}}, "f.toml")
        msg = str(info.value)
        assert msg.startswith(f"f.toml: {name} must be ") and "got {'a': 1}" in msg, msg


@pytest.mark.parametrize(("registry", "kind"), COMPONENTS, ids=IDS)
def test_config_by_name_is_the_strict_loader(registry: Registry, kind: str) -> None:
    cls = registry.config_class(kind)
    default = cls()
    assert registry.config(kind) == default
    for name, value in columns(default).items():  # a None field keeps its default
        assert registry.config(kind, **{name: None}) == default
        if value is not None:
            assert registry.config(kind, **{name: value}) == from_mapping(cls, {name: value}, "")
    with pytest.raises(UserInputError) as info:
        registry.config(kind, no_such_field=1)
    msg = str(info.value)
    assert msg.startswith(f"{registry.role} {kind}: unknown key(s) no_such_field; allowed: ")
    assert all(name in msg for name in field_types(cls)) and "\n" not in msg
    with pytest.raises(UserInputError, match=f"^--x: unknown {registry.role} 'no-such'; choose"):
        registry.config("no-such", "--x")


def test_an_unknown_kind_names_the_registered_ones() -> None:
    with pytest.raises(
        UserInputError, match="unknown controller 'pid'; choose one of drl, drl-safe, ipo"
    ):
        CONTROLLERS.entry("pid", "f.toml")


def test_column_names_are_disjoint_across_roles_and_one_type_per_name() -> None:
    ctrl, plant = config_columns()
    assert not set(ctrl) & set(plant)
    assert {"horizon", "agent", "k_e"} <= set(ctrl) and {"delay", "mass"} <= set(plant)

    @dataclass(frozen=True)
    class A:
        delay: float = 0.0

    @dataclass(frozen=True)
    class B:
        delay: int = 0

    here = sys.modules[__name__]
    here.A, here.B = A, B  # type: ignore[attr-defined]
    clash = Registry(
        "x", {"a": Component(f"{__name__}:A", ""), "b": Component(f"{__name__}:B", "")}
    )
    with pytest.raises(TypeError, match="field 'delay' has type"):
        clash.fields()


def _imported_after(code: str) -> set[str]:
    probe = code + "\nimport sys\nprint(' '.join(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=120
    )
    return set(out.stdout.split())


def test_naming_and_loading_every_config_imports_nothing_heavy() -> None:
    mods = _imported_after(
        "from sumo_acc.controllers import CONTROLLERS\nfrom sumo_acc.plants import PLANTS\n"
        "for r in (CONTROLLERS, PLANTS):\n    [r.config_class(k)() for k in r]"
    )
    assert not {m.split(".")[0] for m in mods} & set(HEAVY)
