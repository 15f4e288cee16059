"""Checks of user input shared by the loaders, in one place (one-line ``UserInputError``s).

Each check names where the value came from (``where``: a file and table, a flag) and the key, says
what is allowed and returns the value converted. Typed fields of config dataclasses are checked
by :mod:`sumo_acc.configs`; these helpers cover what a type cannot say (ranges, table keys, seed
lists). Light: nothing heavy is imported.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

from sumo_acc.errors import UserInputError

if TYPE_CHECKING:
    from sumo_acc.params import ACCParams


def check_keys(table: Any, allowed: Collection[str], where: str) -> None:
    """``table`` is a mapping whose keys are all in ``allowed``."""
    if not isinstance(table, dict):
        raise UserInputError(f"{where} must be a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise UserInputError(
                f"{where}: unknown key {key!r}; allowed: {', '.join(sorted(allowed))}"
            )


def is_int(value: Any) -> bool:
    """An integer that is not a bool (TOML and JSON tell them apart; Python does not)."""
    return isinstance(value, int) and not isinstance(value, bool)


def number(
    value: Any, where: str, key: str, minimum: float | None = None, maximum: float | None = None
) -> float:
    """A finite number within [minimum, maximum] (bounds optional)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UserInputError(f"{where}: {key} must be a finite number, got {value!r}")
    if minimum is not None and value < minimum:
        raise UserInputError(f"{where}: {key} must be >= {minimum:g}, got {value!r}")
    if maximum is not None and value > maximum:
        raise UserInputError(f"{where}: {key} must be <= {maximum:g}, got {value!r}")
    return float(value)


def numbers(
    value: Any, where: str, key: str, minimum: float | None = None, maximum: float | None = None
) -> list[float]:
    """One number or a non-empty list of numbers, each as :func:`number` checks it."""
    if isinstance(value, list):
        if not value:
            raise UserInputError(f"{where}: {key} must not be an empty list")
        return [number(v, where, f"{key}[{i}]", minimum, maximum) for i, v in enumerate(value)]
    return [number(value, where, key, minimum, maximum)]


def int_at_least(value: Any, where: str, key: str, minimum: int) -> int:
    """An integer >= ``minimum``."""
    if not (is_int(value) and value >= minimum):
        raise UserInputError(f"{where}: {key} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def seed_list(value: Any, where: str, largest: int) -> tuple[int, ...]:
    """A non-empty list of distinct seeds in [0, largest] (SUMO's seed is a C int)."""
    if not (
        isinstance(value, list) and value and all(is_int(s) and 0 <= s <= largest for s in value)
    ):
        raise UserInputError(
            f"{where}: seeds must be a non-empty list of integers in [0, {largest}]"
            " (SUMO's seed is a C int)"
        )
    if len(set(value)) != len(value):
        raise UserInputError(f"{where}: seeds has duplicates: {value}")
    return tuple(value)


def check_delay_bound(delay: float | None, params: ACCParams, what: str = "delay") -> None:
    """Raise unless ``delay`` is None or a finite number of seconds in [0, episode length].

    A command delayed by the whole episode never reaches the car, and the delay line holds
    ``delay / dt`` commands, so the episode bounds its memory too.
    """
    if delay is None:
        return
    if isinstance(delay, bool) or not (isinstance(delay, (int, float)) and math.isfinite(delay)):
        raise UserInputError(f"{what} must be a finite number of seconds, got {delay!r}")
    if not 0 <= delay <= params.episode_s:
        raise UserInputError(
            f"{what} must be in [0, {params.episode_s:g}] s (at most the episode), got {delay:g}"
        )
