"""Helpers shared by the sub-commands: output formatting and common options (light imports).

:func:`add_component_flags` and :func:`component_from_args` give every command the same flags for
a registered component (docs/cli.md, "Component flags"): ``--controller KIND`` (or ``--plant``)
and one flag per config field of the registered kinds, derived from the config classes.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acc.configs import add_field_flag, field_types, flag_message, flag_name, from_flags
from sumo_acc.errors import UserInputError
from sumo_acc.params import MAX_SEED
from sumo_acc.registry import Registry


def _clean(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dump_json(obj: Any) -> str:
    """JSON text of ``obj`` with numpy scalars converted and NaN/inf as null."""
    return json.dumps(_clean(obj), indent=2, sort_keys=False, default=str)


def config_json(config: Any) -> dict[str, Any]:
    """A component config's fields as JSON values (paths as text)."""
    return {
        f.name: str(v) if isinstance(v := getattr(config, f.name), Path) else v
        for f in dataclasses.fields(config)
    }


def format_table(rows: Sequence[Mapping[str, Any]], columns: Iterable[str]) -> str:
    """A plain fixed-width text table."""
    cols = list(columns)

    def fmt(v: Any) -> str:
        if v is None:
            return "-"
        if isinstance(v, float):
            if not math.isfinite(v):
                return "-"
            return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.0f}"
        return str(v)

    cells = [[fmt(r.get(c)) for c in cols] for r in rows]
    widths = [max([len(c)] + [len(row[i]) for row in cells]) for i, c in enumerate(cols)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(cols, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(v.ljust(w) for v, w in zip(row, widths, strict=True)) for row in cells]
    return "\n".join(lines)


def _float_arg(text: str, allowed: Callable[[float], bool], what: str) -> float:
    """``text`` as a float that ``allowed`` accepts; else argparse's error, naming ``what``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not allowed(value):
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """Argparse type: a finite float > 0."""
    return _float_arg(text, lambda v: math.isfinite(v) and v > 0, "a positive number")


def finite_float(text: str) -> float:
    """Argparse type: a finite float."""
    return _float_arg(text, math.isfinite, "a finite number")


def seed_int(text: str) -> int:
    """Argparse type: a seed in [0, 2^31 - 1] (SUMO takes a C int)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"expected an integer in [0, {MAX_SEED}], got {text!r}")
    return value


def check_passed(args: argparse.Namespace) -> int:
    """What ``--check`` prints when everything validated: one line on stdout, exit 0."""
    print(f"sumo-acc {args.command}: check passed (nothing run)")
    return 0


MAX_WORKERS = 256  # worker processes: each holds a Python, solvers and SUMO (~200 MB)


def bounded_int(lo: int, hi: int) -> Callable[[str], int]:
    """Argparse type: an integer in [lo, hi]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"expected an integer in [{lo}, {hi}], got {text!r}")
        return value

    parse.__name__ = f"integer in [{lo}, {hi}]"
    return parse


def _owners(registry: Registry) -> dict[str, list[str]]:
    """Each config field name of the registry's kinds -> the kinds that declare it."""
    out: dict[str, list[str]] = {}
    for kind in registry:
        for name in field_types(registry.config_class(kind)):
            out.setdefault(name, []).append(kind)
    return out


def add_component_flags(
    parser: argparse.ArgumentParser, registry: Registry, default: str | None, prefix: str = ""
) -> None:
    """``--<role> KIND`` (the registered names) plus a flag per config field of every kind.

    A field two kinds share (MPC's and IPO's ``--solver``) is one flag; its help names the
    kinds it applies to. ``default=None`` makes ``--<role>`` required. Read the flags back with
    :func:`component_from_args`.
    """
    role = registry.role
    group = parser.add_argument_group(f"{role} (docs/batch.md, section Components)")
    group.add_argument(
        flag_name(role, prefix),
        dest=prefix + role,
        choices=sorted(registry),
        default=default,
        required=default is None,
        help=f"the {role}" + (f" (default {default})" if default else ""),
    )
    owners = _owners(registry)
    for name, kinds in owners.items():
        cls = registry.config_class(kinds[0])
        f = next(f for f in dataclasses.fields(cls) if f.name == name)
        note = f" [{role} {' or '.join(kinds)}]"
        add_field_flag(group, f, field_types(cls)[name], prefix, note)


def check_component(registry: Registry, config: Any, params: Any, prefix: str = "") -> None:
    """Run the config's check against ``params``; an error about a field names its flag."""
    try:
        registry.check(config, params)
    except UserInputError as exc:
        raise UserInputError(flag_message(str(exc), type(config), prefix)) from None


def component_from_args(
    args: argparse.Namespace, registry: Registry, prefix: str = "", base: Any = None
) -> Any:
    """The config of the kind ``--<role>`` names, from its flags (others' flags are an error).

    ``base`` (a config of that kind, e.g. read from a file) gives the values of unset flags.
    """
    role = registry.role
    kind = getattr(args, prefix + role)
    cls = registry.config_class(kind, flag_name(role, prefix))
    mine = set(field_types(cls))
    for name, kinds in _owners(registry).items():
        if name not in mine and getattr(args, prefix + name, None) is not None:
            raise UserInputError(
                f"{flag_name(name, prefix)} applies to {flag_name(role, prefix)} "
                f"{' or '.join(kinds)} only, not {kind}"
            )
    return from_flags(cls, args, prefix, base)
