"""The traffic side of the control loop: where the ego's leader is.

A scene answers two questions each control step: what does the ego's sensor see ahead
(:meth:`Scene.observe`), and what happens when the ego moves (:meth:`Scene.advance`). The pure-COM
scene below is a point lead with a scripted acceleration; the SUMO scene (``sumo_acc.traffic``)
implements the same protocol over libsumo.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState


class LeadView(NamedTuple):
    """What the ego's range sensor reports about its leader (built every step, so a NamedTuple)."""

    gap: float  # bumper-to-bumper distance l_{i-1} - l_i - b_{i-1} [m]
    v: float  # leader speed [m/s]
    a: float  # leader acceleration [m/s^2]
    vehicle: str = "lead"  # leader id ('' when no real vehicle is in range)


class Leaders(NamedTuple):
    """What the N controlled vehicles' range sensors report, one entry per vehicle."""

    gap: np.ndarray  # bumper-to-bumper distance to the leader [m], shape (N,)
    v: np.ndarray  # leader speed [m/s], shape (N,)
    a: np.ndarray  # leader acceleration [m/s^2], shape (N,)
    # the leader as a V2V sender: 0 = the scene's lead, j = controlled vehicle j - 1 (0-based
    # position j - 1 in the arrays); -1 = a vehicle that sends nothing
    sender: np.ndarray


class Motion(NamedTuple):
    """The N controlled vehicles' motion, as arrays of shape (N,)."""

    s: np.ndarray  # front bumper position [m]
    v: np.ndarray  # speed [m/s]
    a: np.ndarray  # acceleration [m/s^2]


@dataclass(frozen=True)
class StepEvents:
    """What happened in the traffic during one step."""

    collision: bool = False
    vehicles: tuple[str, ...] = ()
    detail: str = ""
    extra: dict[str, float] = field(default_factory=dict)


NO_EVENTS = StepEvents()  # the usual outcome of a step, shared (nobody mutates events)


@runtime_checkable
class Scene(Protocol):
    """Traffic around the ego, as the control loop sees it."""

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> EgoState:
        """Place the ego and its leader so the ACC state is ``x0`` with ego speed ``v0`` [m/s].

        Returns the ego's initial state for the plant.
        """
        ...

    def observe(self) -> LeadView:
        """The ego's leader now."""
        ...

    def advance(self, ego: EgoState) -> StepEvents:
        """Write the ego's new motion, move everything else by one control step."""
        ...

    def close(self) -> None:
        """Release resources (a SUMO simulation, files)."""
        ...


LeadAccel = Callable[[float], float] | Sequence[float] | np.ndarray | None


class PointLead:
    """A lead point's motion: a scripted acceleration a(t), integrated exactly over each step.

    ``profile`` is either a function of time [s] -> [m/s^2] or one value per control step (held
    over the step; zero after its end). Shared by the one-ego and the platoon scenes.
    """

    def __init__(self, profile: LeadAccel = None) -> None:
        if profile is not None and not callable(profile):
            arr = np.asarray(profile, dtype=float).reshape(-1)
            if not np.all(np.isfinite(arr)):
                raise UserInputError("lead acceleration profile must be finite")
            profile = arr
        self._profile = profile
        self.dt = 0.1
        self.k = 0
        self.s = 0.0  # rear bumper position [m]
        self.v = 0.0  # speed [m/s]

    def accel(self, k: int) -> float:
        """The acceleration held over step ``k`` [m/s^2]."""
        prof = self._profile
        if prof is None:
            return 0.0
        if callable(prof):
            return float(prof(k * self.dt))
        return float(prof[k]) if k < len(prof) else 0.0

    def reset(self, s0: float, v0: float, dt: float) -> None:
        """Place the lead at ``s0`` [m] with speed ``v0`` [m/s]; steps of ``dt`` [s]."""
        self.dt = dt
        self.k = 0
        self.s = s0
        self.v = v0

    def step(self) -> None:
        """Move one step with this step's acceleration held."""
        a = self.accel(self.k)
        dt = self.dt
        self.s += self.v * dt + 0.5 * a * dt * dt
        self.v += a * dt
        self.k += 1


class PointLeadScene:
    """A lead point on an empty road: constant speed, or a scripted acceleration a_{i-1}(t).

    ``lead_accel`` is either a function of time [s] -> [m/s^2] or one value per control step
    (held over the step; zero after its end). The lead integrates exactly (constant acceleration
    over a step). The COM has no collision model, so by default a negative gap is only recorded;
    ``detect_collisions=True`` ends the episode there instead.

    ACC modes (docs/observation.md section 4): ``sensor_range`` [m] (default infinite) hides a
    lead farther away, ``leaves_at`` [s] takes the lead out of the lane at that time (it is
    not seen again), ``set_speed`` [m/s] is the driver's set speed the observation carries
    (NaN: none). Without a leader the sensor reports the virtual leader at the range driving at
    the set speed (vehicle id ``""``), as the SUMO scene does; ``virtual_leader=True`` keeps
    that convention for the controllers (the observation carries no set speed).
    """

    def __init__(
        self,
        lead_accel: LeadAccel = None,
        detect_collisions: bool = False,
        sensor_range: float = math.inf,
        leaves_at: float | None = None,
        set_speed: float = math.nan,
        virtual_leader: bool = False,
    ) -> None:
        self.lead = PointLead(lead_accel)
        self.detect_collisions = detect_collisions
        self.sensor_range = float(sensor_range)
        self.leaves_at = leaves_at
        self._virtual_v = float(set_speed)  # the virtual leader's speed [m/s]
        self.set_speed = math.nan if virtual_leader else float(set_speed)
        finite = math.isfinite(self.sensor_range)
        if not self.sensor_range > 0 or (leaves_at is not None and not finite):
            raise UserInputError(
                f"PointLeadScene: sensor_range must be > 0 m (and finite when the lead leaves), "
                f"got {sensor_range!r}"
            )
        self._ego = EgoState(0.0, 0.0, 0.0)

    def reset(self, x0: np.ndarray, v0: float, params: ACCParams) -> EgoState:
        """Ego at s = 0 with speed ``v0``; lead where the gap error is ``x0[0]``."""
        e0, ev0, a0 = (float(v) for v in x0)
        self._ego = EgoState(0.0, float(v0), a0)
        # lead rear bumper = gap from s = 0
        self.lead.reset(e0 + params.d0 + params.t_g * v0, v0 + ev0, params.dt)
        return self._ego

    def _gone(self) -> bool:
        """Whether the lead has left the lane (from step round(leaves_at / dt) on)."""
        lead = self.lead
        return self.leaves_at is not None and lead.k >= round(self.leaves_at / lead.dt)

    def observe(self) -> LeadView:
        """The lead's gap, speed and (this step's) acceleration; the virtual leader if unseen."""
        lead = self.lead
        gap = lead.s - self._ego.s
        if gap > self.sensor_range or self._gone():
            return LeadView(self.sensor_range, self._virtual_v, 0.0, "")
        return LeadView(gap=gap, v=lead.v, a=lead.accel(lead.k))

    def advance(self, ego: EgoState) -> StepEvents:
        """Move the lead one step with its acceleration held; record the ego."""
        self.lead.step()
        self._ego = ego
        gap = self.lead.s - ego.s
        if self.detect_collisions and gap <= 0.0 and not self._gone():
            return StepEvents(True, ("ego", "lead"), f"gap {gap:.3f} m")
        return NO_EVENTS

    def close(self) -> None:
        """Nothing to release."""
