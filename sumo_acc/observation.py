"""What a controller sees each control step (docs/observation.md section 1).

One :class:`Observation` per controlled vehicle and step, built by the loop's one sensor stage
(:mod:`sumo_acc.sensor`) and passed to every controller's ``act``. It carries the measured ACC
state the controller acts on, the true state the cost uses, and optional context: the ego's and
the leader's speed, the leader's acceleration (preview), the last commands sent (the ones a
delayed plant has not applied yet), a V2V message from the predecessor, whether a leader is in
sensor range and the driver's set speed (the ACC modes, docs/observation.md section 4). A
controller reads what it needs.

:class:`ObservationBatch` is the same for N vehicles as arrays (one row per vehicle), for a
controller that acts for all of them in one call (``act_batch``). Both are NamedTuples: they are
built every step, so they must be cheap.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

EMPTY = np.zeros(0)
EMPTY.flags.writeable = False  # shared by every observation without commands


class V2VMessage(NamedTuple):
    """The predecessor's broadcast as the receiver holds it (docs/observation.md section 3).

    ``t`` is the time the predecessor sent it; with a communication delay or lost packets the
    receiver's copy is older than the current step, and ``t`` says by how much.
    """

    t: float  # send time stamp [s]
    a: float  # predecessor's acceleration at t [m/s^2]
    u: float  # predecessor's command at t [m/s^2]
    plan: np.ndarray = EMPTY  # predecessor's planned commands from t on, one per dt [m/s^2]


class Observation(NamedTuple):
    """One controlled vehicle's input for one step (docs/observation.md section 1).

    ``state`` is the measurement [e [m], e_v [m/s], a [m/s^2]] (noisy, aged, when the sensor is
    configured so); ``true_state`` the exact ACC state, which the cost always uses. ``v_lead`` is
    measured (v_ego + the measured e_v), ``v_ego`` and ``a_lead`` are exact. ``commands`` are
    the last commands sent, oldest first (the initial acceleration before the first step).
    ``leader`` says whether a real vehicle is in sensor range and ``v_set`` is the driver's set
    speed: with a finite ``v_set`` a controller runs the ACC modes (cruise without a leader,
    docs/observation.md section 4); NaN keeps the virtual-leader convention.
    """

    state: np.ndarray  # measured ACC state [e, e_v, a]
    true_state: np.ndarray  # true ACC state [e, e_v, a]
    t: float = 0.0  # episode time [s]
    v_ego: float = math.nan  # ego speed [m/s]
    v_lead: float = math.nan  # leader speed [m/s]
    a_lead: float = math.nan  # leader acceleration [m/s^2]
    commands: np.ndarray = EMPTY  # last commands sent, oldest first [m/s^2]
    v2v: V2VMessage | None = None  # the predecessor's last message received
    leader: bool = True  # a real vehicle is in sensor range (False: ``state`` is the virtual one's)
    v_set: float = math.nan  # the driver's set speed [m/s]; NaN: none (the virtual-leader rule)

    @classmethod
    def exact(cls, state: np.ndarray | list[float], t: float = 0.0) -> Observation:
        """A perfect measurement of ``state`` and nothing else (tests, direct controller use)."""
        x = np.asarray(state, dtype=float)
        return cls(x, x, t)


class ObservationBatch(NamedTuple):
    """Observations of N vehicles for one step, one row per vehicle (shapes (N, 3), (N,), ...)."""

    state: np.ndarray  # measured ACC states, shape (N, 3)
    true_state: np.ndarray  # true ACC states, shape (N, 3)
    t: float  # episode time [s]
    v_ego: np.ndarray  # [m/s], shape (N,)
    v_lead: np.ndarray  # [m/s], shape (N,)
    a_lead: np.ndarray  # [m/s^2], shape (N,)
    commands: np.ndarray  # last commands sent, oldest first, shape (N, m) [m/s^2]
    v2v: tuple[V2VMessage | None, ...]  # per vehicle

    def row(self, i: int) -> Observation:
        """Vehicle ``i``'s :class:`Observation`."""
        return Observation(
            self.state[i],
            self.true_state[i],
            self.t,
            float(self.v_ego[i]),
            float(self.v_lead[i]),
            float(self.a_lead[i]),
            self.commands[i],
            self.v2v[i],
        )

    def take(self, index: np.ndarray) -> ObservationBatch:
        """The batch of the vehicles in ``index`` (an integer array), in that order."""
        return ObservationBatch(
            self.state[index],
            self.true_state[index],
            self.t,
            self.v_ego[index],
            self.v_lead[index],
            self.a_lead[index],
            self.commands[index],
            tuple(self.v2v[i] for i in index),
        )
