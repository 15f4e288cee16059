"""Registries of components: a name -> (frozen config class, factory), one per role.

A controller or a plant is registered once, by one :class:`Component` entry in the registry of
its role (``sumo_acc.controllers.CONTROLLERS``, ``sumo_acc.plants.PLANTS``). The entry names its
config class and its factory by ``"module:attribute"``: the config class lives in a light module
(the component's own, or a light sibling of it) that the registry imports when a config is
parsed; the factory is imported only when a component is built, so naming, parsing and checking
configs (argument parsers, batch files) imports no solver, CasADi, SciPy, numba or torch.

A config class is a frozen dataclass with type-annotated fields (the loader in
:mod:`sumo_acc.configs` reads them) and two optional hooks:

- ``__post_init__`` checks what the values alone decide (raises ``UserInputError``);
- ``check(self, params)`` checks what depends on the problem (``ACCParams``): a horizon within
  the episode, a delay that is a multiple of the step, a file that exists. It builds nothing.

A factory is ``factory(params, config) -> component``. docs/batch.md section "Components" lists
the registered components and their fields; the README's guide says how to add one.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from sumo_acc.configs import field_types, from_mapping
from sumo_acc.errors import UserInputError

RESERVED = frozenset({"kind", "name"})  # keys of a batch table that are not config fields


def _resolve(ref: str) -> Any:
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


@dataclass(frozen=True)
class Component:
    """Where one component's config class and factory live (``"module:attribute"`` each)."""

    config_ref: str  # a light module: importing it imports nothing heavy
    factory_ref: str  # ``factory(params, config)``; imported only to build

    @property
    def config(self) -> type:
        """The config class (imports its light module)."""
        cls: type = _resolve(self.config_ref)
        return cls


class Registry(Mapping[str, Component]):
    """The components of one role ("controller", "plant") by name; read like a dict."""

    def __init__(self, role: str, entries: Mapping[str, Component]) -> None:
        self.role = role
        self._entries = dict(entries)

    def __getitem__(self, kind: str) -> Component:
        return self._entries[kind]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def entry(self, kind: Any, where: str = "") -> Component:
        """The entry of ``kind``, or a one-line error listing the registered names."""
        if isinstance(kind, str) and kind in self._entries:
            return self._entries[kind]
        head = f"{where}: " if where else ""
        raise UserInputError(
            f"{head}unknown {self.role} {kind!r}; choose one of {', '.join(sorted(self))}"
        )

    def config_class(self, kind: str, where: str = "") -> type:
        """The config class registered as ``kind``."""
        return self.entry(kind, where).config

    def kind_of(self, config: Any) -> str:
        """The registered name of a config instance (by its class)."""
        for kind, comp in self._entries.items():
            if type(config) is comp.config:
                return kind
        raise TypeError(f"{type(config).__name__} is not a registered {self.role} config")

    def load(self, kind: str, data: Mapping[str, Any], where: str) -> Any:
        """The config of ``kind`` from a mapping (TOML table, ...), checked by type and value."""
        return from_mapping(self.config_class(kind, where), data, where)

    def config(self, kind: str, where: str = "", **fields: Any) -> Any:
        """The config of ``kind`` with ``fields`` (a None value: the field's default).

        Strict, as for a batch table (docs/batch.md "Components"): an unknown kind, an unknown
        field, a wrong type or a bad value is a one-line ``UserInputError`` prefixed by ``where``
        (default ``"<role> <kind>"``) that names the field and what is allowed.
        """
        given = {k: v for k, v in fields.items() if v is not None}
        return self.load(kind, given, where or f"{self.role} {kind}")

    def check(self, config: Any, params: Any, where: str = "") -> None:
        """Run the config's ``check(params)`` hook, if it has one; ``where`` prefixes errors."""
        hook = getattr(config, "check", None)
        if hook is None:
            return
        try:
            hook(params)
        except UserInputError as exc:
            raise UserInputError(f"{where}: {exc}" if where else str(exc)) from None

    def build(self, config: Any, params: Any) -> Any:
        """Check ``config`` against ``params``, then build the component it configures."""
        comp = self.entry(self.kind_of(config))
        self.check(config, params)
        return _resolve(comp.factory_ref)(params, config)

    def fields(self) -> dict[str, Any]:
        """Every config field of this role's components: name -> type (one type per name).

        Two components of one role may share a field name only with the same type (MPC's and
        IPO's ``solver``): the batch stores each name as one column (docs/batch.md, "Columns").
        """
        out: dict[str, Any] = {}
        for kind in self._entries:
            for name, tp in field_types(self.config_class(kind)).items():
                if name in RESERVED:
                    raise TypeError(f"{self.role} {kind!r}: field name {name!r} is reserved")
                if name in out and out[name] != tp:
                    raise TypeError(
                        f"{self.role} {kind!r}: field {name!r} has type {tp!r}, another "
                        f"{self.role} declares it as {out[name]!r}"
                    )
                out[name] = tp
        return out


def given_fields(config: Any) -> dict[str, Any]:
    """The fields of ``config`` whose value differs from the class default."""
    out = {}
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if f.default is dataclasses.MISSING or value != f.default:
            out[f.name] = value
    return out
