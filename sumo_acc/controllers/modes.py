"""ACC modes: set-speed cruise, following, and the switch between them (docs/observation.md 4).

A real ACC has two laws: *cruise* (no leader in range: hold the driver's set speed) and
*follow* (keep the time gap to the leader), and while a leader is in range it obeys the lower of
the two commands (min-selection), so a leader faster than the set speed never pulls the car
above it. The observation says whether a leader is present (``obs.leader``) and what the set
speed is (``obs.v_set``); a controller with modes on (a finite ``v_set``) asks a
:class:`ModeSwitch` for the command, giving it its own follow command (None without a leader)
and its own cruise command. With ``v_set`` NaN nothing here runs: the controller acts on the
state as before (the virtual-leader convention).

The switch keeps the command continuous where the law changes: min-selection is continuous
while both laws are computed (a slower leader approached from cruise), and at a *transition*
(the applied law changes, or the target changes: the gap error jumps by more than
:data:`TARGET_JUMP` in one step, which no real leader's motion does, as when the leader leaves
the lane and the next car ahead becomes the target) a command that jumps up is ramped up at
most ``rise`` [m/s^3] until it meets the new law's (a *transition ramp*). A decrease is never
ramped: braking for a cut-in is not delayed for comfort.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sumo_acc.errors import UserInputError

if TYPE_CHECKING:
    from sumo_acc.observation import Observation
    from sumo_acc.params import ACCParams

MODE_CRUISE = 0  # the cruise law's command was applied [-]
MODE_FOLLOW = 1  # the follow law's command was applied [-]
# a jump of the gap error in one step that means a new target, not the leader's motion [m]
# (a leader closing at 40 m/s moves 4 m in a 0.1 s step)
TARGET_JUMP = 5.0


@dataclass(frozen=True)
class CruiseLaw:
    """The cruise law u = k_v (v_set - v_ego) and the transition ramp (docs/observation.md 4).

    The gain is SUMO's ACC speed-control gain (Milanes and Shladover 2014), so the linear ACC's
    cruise matches SUMO's own; ``rise`` is ISO 15622's jerk figure above 20 m/s
    (docs/safety.md section 3), applied to the rise of the command at a transition.
    """

    k_v: float = field(default=0.4, metadata={"help": "cruise speed gain", "unit": "1/s"})
    rise: float = field(
        default=2.5, metadata={"help": "largest command rise at a transition", "unit": "m/s^3"}
    )

    def __post_init__(self) -> None:
        for name in ("k_v", "rise"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise UserInputError(f"CruiseLaw.{name} must be a number > 0, got {value!r}")

    def command(self, obs: Observation, params: ACCParams) -> float:
        """The cruise command [m/s^2] toward ``obs.v_set``, within [u_min, u_max]."""
        u = self.k_v * (obs.v_set - obs.v_ego)
        return min(max(u, params.u_min), params.u_max)


def modes_on(obs: Observation) -> bool:
    """Whether the observation asks for the ACC modes (a finite set speed)."""
    return math.isfinite(obs.v_set)


class ModeSwitch:
    """Min-selection between a controller's follow and cruise commands, with the ramp.

    One per controller; :meth:`reset` per episode. ``mode`` is the law applied at the last step
    (:data:`MODE_CRUISE` or :data:`MODE_FOLLOW`; NaN before the first), ``switches`` how often
    it changed.
    """

    def __init__(self, params: ACCParams, law: CruiseLaw | None = None) -> None:
        self.params = params
        self.law = law or CruiseLaw()
        self.reset()

    def reset(self) -> None:
        """No command yet; counters cleared."""
        # NaN until the first selection: a controller that never selects logs no mode
        self.mode: float = math.nan
        self.switches = 0
        self.cruise_steps = 0
        self._last: float | None = None
        self._ramping = False
        self._e = math.nan  # the last step's measured gap error [m]

    def cruise(self, obs: Observation) -> float:
        """The cruise law's command for ``obs`` [m/s^2]."""
        return self.law.command(obs, self.params)

    def select(self, obs: Observation, u_follow: float | None, u_cruise: float) -> float:
        """The command [m/s^2]: the lower law's (the cruise law's without a leader), ramped."""
        if u_follow is not None and obs.leader and u_follow <= u_cruise:
            mode, u = MODE_FOLLOW, u_follow
        else:
            mode, u = MODE_CRUISE, u_cruise
        last = self._last
        e, self._e = self._e, float(obs.state[0])
        if last is not None:
            if mode != self.mode or abs(self._e - e) > TARGET_JUMP:
                self._ramping = True
            if self._ramping:
                cap = last + self.law.rise * self.params.dt
                self._ramping = u > cap
                u = min(u, cap)
        if mode != self.mode and last is not None:
            self.switches += 1
        self.mode = mode
        self.cruise_steps += mode == MODE_CRUISE
        self._last = u
        return u

    def diagnostics(self) -> dict[str, int]:
        """Mode switches and cruise steps since the last reset."""
        return {"mode_switches": self.switches, "cruise_steps": self.cruise_steps}
