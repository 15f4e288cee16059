"""The traffic side of the N-vehicle loop: where each controlled vehicle's leader is.

A platoon scene answers, for N controlled vehicles at once (arrays, one entry per vehicle), the
two questions of :class:`~sumo_acc.scene.Scene`: what each vehicle's sensor sees ahead
(:meth:`PlatoonScene.observe`, with the index of each one's leader) and what happens when the
vehicles move (:meth:`PlatoonScene.advance`). :class:`ComPlatoonScene` is the pure-COM platoon
of docs/platoons.md section 5: a point lead with a scripted acceleration followed by N cars in
one lane, car i's leader car i - 1.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.scene import NO_EVENTS, LeadAccel, Leaders, Motion, PointLead, StepEvents

LEAD = "lead"
__all__ = ["LEAD", "ComPlatoonScene", "Leaders", "Motion", "PlatoonScene"]


@runtime_checkable
class PlatoonScene(Protocol):
    """Traffic around N controlled vehicles, as the N-vehicle loop sees it."""

    vehicles: tuple[str, ...]  # ids of the controlled vehicles, in the order of every array

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> Motion:
        """Place the vehicles so that vehicle i's ACC state is ``x0[i]`` (shape (N, 3)).

        ``v0`` [m/s] is the first vehicle's speed; returns every vehicle's initial motion.
        """
        ...

    def observe(self) -> Leaders:
        """Each vehicle's leader now."""
        ...

    def lead_accel(self) -> float:
        """The scene lead's acceleration this step [m/s^2] (what it broadcasts)."""
        ...

    def advance(self, motion: Motion) -> StepEvents:
        """Write the vehicles' new motion, move everything else by one control step."""
        ...

    def close(self) -> None:
        """Release resources."""
        ...


class ComPlatoonScene:
    """A point lead with a scripted acceleration and N cars behind it in one lane.

    ``lead_accel`` as for :class:`~sumo_acc.scene.PointLeadScene`; ``length`` [m] is every
    controlled car's length (the lead is a point, so the first car's gap is measured to it as
    in the one-ego scene). Car i's leader is car i - 1; with ``detect_collisions`` a gap <= 0
    ends the episode, naming the pair.
    """

    def __init__(
        self,
        n: int,
        lead_accel: LeadAccel = None,
        length: float = 5.0,
        detect_collisions: bool = False,
    ) -> None:
        if isinstance(n, bool) or not (isinstance(n, int) and n >= 1):
            raise UserInputError(f"platoon size must be an integer >= 1, got {n!r}")
        if not (np.isfinite(length) and length >= 0):
            raise UserInputError(f"platoon car length must be >= 0 m, got {length!r}")
        self.vehicles = tuple(f"car{i}" for i in range(1, n + 1))
        self.lead = PointLead(lead_accel)
        self.length = float(length)
        self.detect_collisions = detect_collisions
        self._sender = np.arange(n)
        self._motion = Motion(np.zeros(n), np.zeros(n), np.zeros(n))

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> Motion:
        """Car 1 at s = 0 with speed ``v0``, the lead and the others where ``x0`` puts them."""
        x0 = np.asarray(x0, dtype=float).reshape(len(self.vehicles), 3)
        v = np.empty(len(x0))
        s = np.empty(len(x0))
        v[0], s[0] = float(v0), 0.0
        for i in range(1, len(x0)):
            v[i] = v[i - 1] - x0[i, 1]
            s[i] = s[i - 1] - self.length - (x0[i, 0] + params.d0 + params.t_g * v[i])
        if np.any(v < 0):
            raise UserInputError(f"platoon x0 gives a negative initial speed: {v.tolist()}")
        # the lead's rear bumper, as in the one-ego scene
        self.lead.reset(x0[0, 0] + params.d0 + params.t_g * v[0], v[0] + x0[0, 1], params.dt)
        self._motion = Motion(s, v, x0[:, 2].copy())
        return self._motion

    def _rears(self) -> np.ndarray:
        """Each car's leader's rear bumper [m]."""
        rear = np.empty(len(self._motion.s))
        rear[0] = self.lead.s
        rear[1:] = self._motion.s[:-1] - self.length
        return rear

    def observe(self) -> Leaders:
        """Each car's leader: the lead for car 1, car i - 1 for car i."""
        lead, motion = self.lead, self._motion
        v_lead = np.empty(len(motion.v))
        a_lead = np.empty(len(motion.v))
        v_lead[0], a_lead[0] = lead.v, lead.accel(lead.k)
        v_lead[1:], a_lead[1:] = motion.v[:-1], motion.a[:-1]
        return Leaders(self._rears() - motion.s, v_lead, a_lead, self._sender)

    def lead_accel(self) -> float:
        """The lead's acceleration over this step [m/s^2]."""
        return self.lead.accel(self.lead.k)

    def advance(self, motion: Motion) -> StepEvents:
        """Move the lead one step; record the cars; a gap <= 0 is a collision if detected."""
        self.lead.step()
        self._motion = motion
        if self.detect_collisions:
            gap = self._rears() - motion.s
            hit = np.flatnonzero(gap <= 0.0)
            if hit.size:
                i = int(hit[0])
                ahead = LEAD if i == 0 else self.vehicles[i - 1]
                return StepEvents(
                    True, (self.vehicles[i], ahead), f"gap {gap[i]:.3f} m", {"vehicle": i}
                )
        return NO_EVENTS

    def close(self) -> None:
        """Nothing to release."""
