"""Leader changes and collisions around a SUMO platoon (docs/traffic.md, "Mixed traffic").

:class:`PlatoonEvents` is fed by :class:`~sumo_acc.traffic.platoon.SumoPlatoonScene` once per
step. It logs every change of a controlled car's leader (the time, the old and new leader's ids,
the bumper-to-bumper gap before and after) and every collision SUMO reports between any two
cars, attributed by SUMO's collider (the car that ran into the other): a controlled car at
fault, or the background (a SUMO-driven car, the scripted lead included). A contact that lasts
several steps is one collision (``collision.action`` is ``warn``: SUMO resolves nothing and
teleports are off, so both cars drive on overlapping until they separate).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple

import numpy as np

VIRTUAL = ""  # the id of the virtual leader at the sensor's range (no car in range)


class LeaderChange(NamedTuple):
    """Controlled car ``vehicle``'s leader changed between the end of step k - 1 and of step k."""

    vehicle: str
    k: int  # control step after which the new leader is seen [-]
    t: float  # episode time [s]
    old: str  # the leader's id before ('' = virtual leader)
    new: str  # and after
    gap_before: float  # bumper-to-bumper gap to the old leader [m]
    gap_after: float  # to the new one [m]


class Collision(NamedTuple):
    """A collision SUMO reported (the first step of the contact)."""

    t: float  # episode time [s]
    collider: str  # the car that ran into the other: SUMO's attribution of fault
    victim: str
    kind: str  # SUMO's collision type (collision, frontal, side, ...)
    lane: str
    pos: float  # lane position [m]
    collider_controlled: bool
    victim_controlled: bool

    @property
    def fault(self) -> str:
        """``controlled`` if a controlled car caused it, else ``background``."""
        return "controlled" if self.collider_controlled else "background"

    @property
    def controlled(self) -> bool:
        """True if a controlled car was involved (it ends the episode)."""
        return self.collider_controlled or self.victim_controlled


class PlatoonEvents:
    """The leader-change and collision logs of one episode (see the module docstring)."""

    def __init__(self, vehicles: Sequence[str]) -> None:
        self.vehicles = tuple(vehicles)
        self._controlled = frozenset(vehicles)
        self.leader_changes: list[LeaderChange] = []
        self.collisions: list[Collision] = []
        self._contacts: set[tuple[str, str]] = set()

    def leaders(
        self,
        k: int,
        t: float,
        old: Sequence[str],
        new: Sequence[str],
        gaps: tuple[np.ndarray, np.ndarray],
    ) -> None:
        """Log the cars whose leader differs in ``old`` and ``new`` (gaps [m]: before, after)."""
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            if a != b:
                before, after = float(gaps[0][i]), float(gaps[1][i])
                self.leader_changes.append(
                    LeaderChange(self.vehicles[i], k, t, a, b, before, after)
                )

    def contacts(self, reported: Iterable[Any], t: float) -> list[Collision]:
        """Record SUMO's collisions of this step; return the new ones involving controlled cars."""
        now: set[tuple[str, str]] = set()
        mine = []
        for c in reported:
            pair = (c.collider, c.victim)
            if pair in now:
                continue
            now.add(pair)
            if pair in self._contacts:  # the same contact, still overlapping
                continue
            hit = Collision(
                t,
                c.collider,
                c.victim,
                c.type,
                c.lane,
                float(c.pos),
                c.collider in self._controlled,
                c.victim in self._controlled,
            )
            self.collisions.append(hit)
            if hit.controlled:
                mine.append(hit)
        self._contacts = now
        return mine

    def changes_of(self, vehicle: str) -> list[LeaderChange]:
        """``vehicle``'s leader changes in time order."""
        return [c for c in self.leader_changes if c.vehicle == vehicle]

    def vehicle_summary(self, vehicle: str) -> dict[str, int]:
        """Per-car counts: leader changes, collisions it caused, collisions it suffered."""
        return {
            "leader_changes": sum(c.vehicle == vehicle for c in self.leader_changes),
            "collisions_at_fault": sum(c.collider == vehicle for c in self.collisions),
            "collisions_as_victim": sum(c.victim == vehicle for c in self.collisions),
        }

    def episode_summary(self, duration: float) -> dict[str, Any]:
        """Episode counts; ``leader_changes_per_car_10min`` over ``duration`` [s] run."""
        n = len(self.vehicles)
        rate = len(self.leader_changes) / n * 600.0 / duration if n and duration > 0 else 0.0
        return {
            "leader_changes": len(self.leader_changes),
            "leader_changes_per_car_10min": rate,
            "collisions_controlled_fault": sum(c.fault == "controlled" for c in self.collisions),
            "collisions_background_fault": sum(
                c.fault == "background" and c.controlled for c in self.collisions
            ),
            "background_collisions": sum(not c.controlled for c in self.collisions),
        }
