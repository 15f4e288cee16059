"""One loader for every component's frozen config dataclass (TOML tables, CLI flags, mappings).

A component declares its settings once, as a frozen dataclass with type hints (and, optionally,
``field(metadata={"help": ..., "unit": ...})``); this module turns a TOML table, parsed CLI
flags or a Python mapping into an instance, checking keys and types from the hints
(``typing.get_type_hints``, so ``bool``, ``int``, ``float``, ``str``, ``Path``, ``Literal``,
``X | None``, ``tuple`` and nested config dataclasses given as a table all work) and
prefixing every error with where the value came from. Values a type cannot express (ranges,
relations) are checked by the dataclass's own ``__post_init__``, which raises
:class:`~sumo_acc.errors.UserInputError`. Light: nothing heavy is imported here, so
command-line parsers can use it at start-up.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

from sumo_acc.errors import UserInputError

T = TypeVar("T")


def field_types(cls: type) -> dict[str, Any]:
    """The resolved type hint of each init field of the dataclass ``cls``."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls) if f.init}


def _describe(tp: Any) -> str:
    """A type as an error message names what is allowed."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Literal:
        return "one of " + ", ".join(repr(a) for a in args)
    if origin in (typing.Union, types.UnionType):
        return " or ".join("none" if a is type(None) else _describe(a) for a in args)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list ({_describe(args[0])} each)"
        return f"a list of {len(args)} values"
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        return f"a table of {tp.__name__} fields"
    return {bool: "true or false", int: "an integer", float: "a number", str: "a string"}.get(
        tp, "a file path" if tp is Path else getattr(tp, "__name__", str(tp))
    )


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


_NO = object()  # "this type does not take the value" (None is a value a type may take)


def _union(value: Any, args: tuple[Any, ...], what: str) -> Any:
    if value is None and type(None) in args:
        return None
    for arg in (a for a in args if a is not type(None)):
        try:
            return convert(value, arg, what)
        except UserInputError:
            if isinstance(value, Mapping) and dataclasses.is_dataclass(arg):
                raise  # a table for a nested config: its own error names the field
            continue
    return _NO


def _tuple(value: Any, args: tuple[Any, ...], what: str) -> Any:
    if not isinstance(value, (list, tuple)):
        return _NO
    if len(args) == 2 and args[1] is Ellipsis:
        return tuple(convert(v, args[0], f"{what}[{i}]") for i, v in enumerate(value))
    if len(value) != len(args):
        return _NO
    return tuple(
        convert(v, a, f"{what}[{i}]") for i, (v, a) in enumerate(zip(value, args, strict=True))
    )


# One test and conversion per scalar type; bool is not an int here (TOML true is not 1).
_SCALARS: dict[Any, Any] = {
    bool: lambda v: v if isinstance(v, bool) else _NO,
    int: lambda v: v if isinstance(v, int) and not isinstance(v, bool) else _NO,
    float: lambda v: float(v) if _is_number(v) and math.isfinite(v) else _NO,
    str: lambda v: v if isinstance(v, str) else _NO,
    Path: lambda v: Path(v).expanduser() if isinstance(v, (str, Path)) and str(v) else _NO,
    Any: lambda v: v,
}


def _nested(value: Any, tp: type, what: str) -> Any:
    """A nested config: an instance as it is, or a table loaded by :func:`from_mapping`."""
    if isinstance(value, tp):
        return value
    return from_mapping(tp, value, what) if isinstance(value, Mapping) else _NO


def convert(value: Any, tp: Any, what: str) -> Any:
    """``value`` checked against (and converted to) type ``tp``; ``what`` names it in errors."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        out = _union(value, args, what)
    elif origin is typing.Literal:
        out = value if value in args else _NO
    elif origin is tuple:
        out = _tuple(value, args, what)
    elif tp in _SCALARS:
        out = _SCALARS[tp](value)
    elif dataclasses.is_dataclass(tp) and isinstance(tp, type):
        out = _nested(value, tp, what)
    else:
        out = _NO
    if out is _NO:
        raise UserInputError(f"{what} must be {_describe(tp)}, got {value!r}")
    return out


def from_mapping(cls: type[T], data: Mapping[str, Any], where: str) -> T:
    """Build ``cls`` from ``data``: unknown keys, wrong types and bad values are one-line errors.

    Keys absent from ``data`` keep their defaults. ``where`` (a file and table, a flag group,
    ...) starts every message.
    """
    kinds = field_types(cls)
    unknown = sorted(set(data) - set(kinds))
    if unknown:
        raise UserInputError(
            f"{where}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(kinds))}"
        )
    values = {k: convert(v, kinds[k], f"{where}: {k}") for k, v in data.items()}
    try:
        return cls(**values)
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None


def help_text(f: dataclasses.Field[Any]) -> str:
    """A field's help: its ``metadata["help"]`` and unit, else its name."""
    text = f.metadata.get("help", f.name.replace("_", " "))
    unit = f.metadata.get("unit")
    return f"{text} [{unit}]" if unit else text


def _base(tp: Any) -> Any:
    """``X`` for ``X | None`` (the type a flag's text is read as), else ``tp``."""
    args = [a for a in typing.get_args(tp) if a is not type(None)]
    optional = typing.get_origin(tp) in (typing.Union, types.UnionType)
    return args[0] if optional and len(args) == 1 else tp


def flag_name(name: str, prefix: str = "") -> str:
    """The command-line flag of a field: ``--<prefix><name>`` with dashes."""
    return "--" + (prefix + name).replace("_", "-")


def add_field_flag(
    parser: argparse.ArgumentParser | argparse._ArgumentGroup,
    f: dataclasses.Field[Any],
    tp: Any,
    prefix: str = "",
    note: str = "",
) -> None:
    """The flag of one config field (its ``metadata["aliases"]`` as extra spellings).

    The flag defaults to "not given" (None), so only what the user typed overrides a default.
    """
    flags = [flag_name(f.name, prefix), *f.metadata.get("aliases", ())]
    default = f.default if f.default is not dataclasses.MISSING else None
    helptext = f"{help_text(f)} ({_describe(tp)}; default {default!r}){note}"
    kw: dict[str, Any] = {"dest": prefix + f.name, "default": None, "help": helptext}
    base = _base(tp)
    if base is bool:
        parser.add_argument(*flags, action=argparse.BooleanOptionalAction, **kw)
    elif typing.get_origin(base) is tuple:
        args = typing.get_args(base)
        fixed = not (len(args) == 2 and args[1] is Ellipsis)
        parser.add_argument(*flags, nargs=len(args) if fixed else "+", **kw)
    elif typing.get_origin(base) is typing.Literal:
        choices = ",".join(str(a) for a in typing.get_args(base))
        parser.add_argument(*flags, metavar="{" + choices + "}", **kw)
    else:
        parser.add_argument(*flags, **kw)


def add_flags(
    parser: argparse.ArgumentParser | argparse._ArgumentGroup, cls: type, prefix: str = ""
) -> None:
    """One ``--<prefix><field>`` flag per field of ``cls`` (read back by :func:`from_flags`)."""
    kinds = field_types(cls)
    for f in dataclasses.fields(cls):
        if f.init:
            add_field_flag(parser, f, kinds[f.name], prefix)


def _from_text(text: Any, tp: Any) -> Any:
    """A flag's text turned into the value its type asks for (checked by :func:`convert`)."""
    if isinstance(text, list):
        return [_from_text(t, typing.get_args(tp)[0]) for t in text]
    if not isinstance(text, str):
        return text
    base = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
    if text.lower() == "none" and type(None) in typing.get_args(tp):
        return None
    for kind in base:
        if kind is int:
            try:
                return int(text)
            except ValueError:
                pass
        if kind is float:
            try:
                return float(text)
            except ValueError:
                pass
        if kind is bool and text.lower() in ("true", "false"):
            return text.lower() == "true"
    return text


def flag_values(cls: type, args: argparse.Namespace, prefix: str = "") -> dict[str, Any]:
    """The fields of ``cls`` whose flags were given, checked and converted (errors name flags)."""
    values = {}
    for name, tp in field_types(cls).items():
        text = getattr(args, prefix + name, None)
        if text is not None:
            values[name] = convert(_from_text(text, tp), tp, flag_name(name, prefix))
    return values


def from_flags(
    cls: type[T], args: argparse.Namespace, prefix: str = "", base: T | None = None
) -> T:
    """Build ``cls`` from the flags :func:`add_flags` declared; unset flags keep the defaults.

    With ``base`` (e.g. a config read from a file), unset flags keep ``base``'s values instead.
    Errors name the flag (``--horizon must be a number, got 'x'``).
    """
    values = flag_values(cls, args, prefix)
    start = {} if base is None else {name: getattr(base, name) for name in field_types(cls)}
    try:
        return cls(**{**start, **values})
    except UserInputError as exc:
        raise UserInputError(flag_message(str(exc), cls, prefix)) from None


def flag_message(text: str, cls: type, prefix: str = "") -> str:
    """An error about a field of ``cls`` (``delay must be ...``) as one about its flag."""
    name = text.split(" ", 1)[0]
    if name in field_types(cls):
        return flag_name(name, prefix) + text[len(name) :]
    return text


def columns(obj: Any, prefix: str = "") -> dict[str, Any]:
    """The fields of a config instance as result columns (paths as strings, tuples as lists)."""
    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, Path):
            value = str(value)
        elif isinstance(value, tuple):
            value = list(value)
        out[prefix + f.name] = value
    return out
