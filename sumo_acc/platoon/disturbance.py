"""Scripted lead disturbances for platoon runs: a speed dip, a hard brake, a sinusoid.

One :class:`LeadDisturbance` gives the lead's speed at every control step (``speeds``), the
acceleration held over each step for the COM platoon's point lead (``accelerations``, so that
the integrated speeds are exactly ``speeds``) and a drive cycle of the same samples for the
SUMO lead (``cycle``). Profiles and parameters: docs/platoons.md section 6.1. In a route file
the lead carries ``<param key="disturbance" value="dip depth=4 start=5 length=6"/>``
(:func:`parse_disturbance`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Literal

import numpy as np

from sumo_acc.cycles import DriveCycle
from sumo_acc.errors import UserInputError

Kind = Literal["dip", "brake", "sinusoid"]
KINDS = ("dip", "brake", "sinusoid")


@dataclass(frozen=True)
class LeadDisturbance:
    """A lead speed profile around the initial speed v_0 (docs/platoons.md section 6.1).

    - ``dip``: v_0 - depth (1 - cos(2 pi (t - start) / length)) / 2 on [start, start + length],
      a smooth dip of ``depth`` and back (peak deceleration pi depth / length);
    - ``brake``: deceleration ``depth / length`` from ``start`` for ``length`` (a drop of
      ``depth``), then the lower speed held;
    - ``sinusoid``: v_0 - depth sin(2 pi (t - start) / length) from ``start`` on (amplitude
      ``depth``, period ``length``).
    """

    kind: Kind = "dip"
    depth: float = field(default=4.0, metadata={"help": "speed amplitude", "unit": "m/s"})
    start: float = field(default=5.0, metadata={"help": "start time", "unit": "s"})
    length: float = field(default=6.0, metadata={"help": "duration or period", "unit": "s"})

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise UserInputError(
                f"LeadDisturbance.kind must be one of {', '.join(KINDS)}, got {self.kind!r}"
            )
        for name, lo in (("depth", 0.0), ("start", 0.0), ("length", 1e-9)):
            value = getattr(self, name)
            if isinstance(value, bool) or not (
                isinstance(value, (int, float)) and math.isfinite(value) and value >= lo
            ):
                raise UserInputError(
                    f"LeadDisturbance.{name} must be a finite number >= {lo:g}, got {value!r}"
                )

    def offset(self, t: np.ndarray) -> np.ndarray:
        """The speed change v(t) - v_0 [m/s] at times ``t`` [s]."""
        tau = (np.asarray(t, dtype=float) - self.start) / self.length
        on = tau >= 0.0
        if self.kind == "dip":
            inside = on & (tau <= 1.0)
            return np.where(inside, -0.5 * self.depth * (1.0 - np.cos(2.0 * np.pi * tau)), 0.0)
        if self.kind == "brake":
            return -self.depth * np.clip(tau, 0.0, 1.0)
        return np.where(on, -self.depth * np.sin(2.0 * np.pi * tau), 0.0)

    def speeds(self, v0: float, dt: float, n_steps: int) -> np.ndarray:
        """Lead speeds at t = 0, dt, ..., n_steps dt [m/s]; an error if one is negative."""
        v = float(v0) + self.offset(np.arange(n_steps + 1) * dt)
        if v.min() < -1e-12:
            raise UserInputError(
                f"lead disturbance {self.kind} of depth {self.depth:g} m/s from v0 = {v0:g} m/s "
                f"drives the lead backwards; lower depth to at most {v0:g} m/s"
            )
        return np.maximum(v, 0.0)

    def accelerations(self, v0: float, dt: float, n_steps: int) -> np.ndarray:
        """The acceleration held over each of ``n_steps`` steps [m/s^2] (shape (n_steps,))."""
        return np.diff(self.speeds(v0, dt, n_steps)) / dt

    def cycle(self, v0: float, dt: float, n_steps: int, name: str = "disturbance") -> DriveCycle:
        """The same speeds as a :class:`~sumo_acc.cycles.DriveCycle` (the SUMO lead's)."""
        speed = self.speeds(v0, dt, n_steps)
        return DriveCycle(name, Path(name), np.arange(n_steps + 1) * dt, speed)

    def describe(self) -> str:
        """One line naming the profile and its parameters with units."""
        return (
            f"{self.kind}: depth {self.depth:g} m/s, start {self.start:g} s, "
            f"{'period' if self.kind == 'sinusoid' else 'length'} {self.length:g} s"
        )


def parse_disturbance(text: str, where: str) -> LeadDisturbance:
    """``"KIND key=value ..."`` (keys: depth, start, length) as a :class:`LeadDisturbance`."""
    kind, *pairs = text.split() or [""]
    names = {f.name for f in fields(LeadDisturbance)} - {"kind"}
    values: dict[str, float] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or key not in names:
            raise UserInputError(
                f"{where}: disturbance entry {pair!r} must be key=value with key one of "
                f"{', '.join(sorted(names))}"
            )
        try:
            values[key] = float(value)
        except ValueError:
            raise UserInputError(f"{where}: disturbance {key} {value!r} is not a number") from None
    try:
        return LeadDisturbance(kind, **values)  # type: ignore[arg-type]
    except UserInputError as exc:
        raise UserInputError(f"{where}: {exc}") from None
