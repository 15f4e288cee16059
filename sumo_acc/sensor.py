"""The loop's one sensor stage: noise, sampling jitter, dropped samples, V2V (docs/observation.md).

:class:`Sensor` turns the true ACC states of N controlled vehicles into what their controllers
measure, every control step, as arrays (shape (N, 3)); :class:`V2VChannel` carries each
predecessor's message to its follower with a delay and packet loss. :class:`SensorConfig` is the
frozen configuration; its defaults are a perfect sensor, under which the measurement *is* the
true state (the same array, no random draw), so results are bit-identical to a loop without it.

All randomness comes from one generator seeded by the episode seed (:func:`sensor_rng`), drawn
in a fixed order each step (age, noise, drop, then the V2V losses), so an episode replays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sumo_acc.errors import UserInputError
from sumo_acc.observation import V2VMessage

SENSOR_STREAM = 0x5E7502  # the sensor's own stream of the episode seed (docs/observation.md 2)


def _check(name: str, value: object, lo: float, hi: float, unit: str) -> None:
    if isinstance(value, bool) or not (
        isinstance(value, (int, float)) and math.isfinite(value) and lo <= value <= hi
    ):
        raise UserInputError(
            f"SensorConfig.{name} must be a number in [{lo:g}, {hi:g}]{unit}, got {value!r}"
        )


@dataclass(frozen=True)
class SensorConfig:
    """What the sensor stage does to the measurement (docs/observation.md section 2).

    Defaults: a perfect sensor, every sample on time, no V2V delay beyond one step, no loss.
    """

    noise_gap: float = 0.0  # std of the Gaussian noise on the gap [m]
    noise_rel_speed: float = 0.0  # std of the Gaussian noise on the relative speed [m/s]
    jitter: float = 0.0  # largest age of a sample [s]: the age is uniform in [0, jitter]
    drop_rate: float = 0.0  # probability that a sample is dropped (last command held) [-]
    v2v_delay: float = 0.1  # V2V latency [s]; rounded to control steps, at least one [s]
    v2v_loss: float = 0.0  # probability that a V2V message is lost [-]

    def __post_init__(self) -> None:
        _check("noise_gap", self.noise_gap, 0.0, 100.0, " m")
        _check("noise_rel_speed", self.noise_rel_speed, 0.0, 100.0, " m/s")
        _check("jitter", self.jitter, 0.0, 1.0, " s (at most the control step dt)")
        _check("drop_rate", self.drop_rate, 0.0, 1.0, "")
        _check("v2v_delay", self.v2v_delay, 0.0, 60.0, " s")
        _check("v2v_loss", self.v2v_loss, 0.0, 1.0, "")

    @property
    def perfect(self) -> bool:
        """True when the measurement is the true state and every sample arrives."""
        return not (self.noise_gap or self.noise_rel_speed or self.jitter or self.drop_rate)

    def check(self, dt: float) -> None:
        """Raise a one-line error unless the jitter fits into the control step ``dt`` [s]."""
        if self.jitter > dt:
            raise UserInputError(
                f"SensorConfig.jitter must be at most the control step dt = {dt:g} s "
                f"(an older sample is a dropped one: use drop_rate), got {self.jitter:g}"
            )

    def v2v_steps(self, dt: float) -> int:
        """The V2V latency in control steps: ``v2v_delay`` rounded, at least one [-]."""
        return max(1, round(self.v2v_delay / dt))


PERFECT = SensorConfig()


def sensor_rng(seed: int) -> np.random.Generator:
    """The sensor's generator for an episode of seed ``seed`` (independent of SUMO's own)."""
    return np.random.default_rng([SENSOR_STREAM, int(seed)])


class Sensor:
    """The sensor stage for ``n`` vehicles (docs/observation.md section 2).

    Each step :meth:`measure` takes the true ACC states x_k (shape (n, 3)) and returns the
    measurements and which samples arrived. A sample of age alpha (uniform in [0, jitter]) is
    the state at t_k - alpha, linearly interpolated between x_{k-1} and x_k (x_{-1} = x_0, the
    steady state before the episode); the gap and the relative speed then get Gaussian noise.
    A dropped sample (probability ``drop_rate``) is not measured: the loop holds the vehicle's
    last command (the initial acceleration before the first one). :meth:`sent` records the
    commands, of which the last ``n_commands`` are kept for the observation.
    """

    def __init__(self, config: SensorConfig, dt: float, n: int = 1, n_commands: int = 0) -> None:
        config.check(dt)
        self.config = config
        self.dt = float(dt)
        self.n = int(n)
        self.m = int(n_commands)
        self._std = np.array([config.noise_gap, config.noise_rel_speed])
        self._noisy = bool(config.noise_gap or config.noise_rel_speed)
        self._random = not config.perfect or config.v2v_loss > 0
        self._rng: np.random.Generator | None = None  # made on first use (a perfect sensor's
        # episodes never draw, and a generator's set-up costs more than their steps' reads)
        self.commands = np.zeros((self.n, self.m))
        self.last_u = np.zeros(self.n)
        self.dropped = np.zeros(self.n, dtype=np.int64)
        self._previous = np.zeros((self.n, 3))
        self._all = np.ones(self.n, dtype=bool)

    @property
    def rng(self) -> np.random.Generator:
        """The generator the stage draws from (the episode seed's, :meth:`reset`; else seed 0)."""
        if self._rng is None:
            self._rng = sensor_rng(0)
        return self._rng

    @rng.setter
    def rng(self, value: np.random.Generator) -> None:
        self._rng = value

    def reset(self, true_states: np.ndarray, seed: int | np.random.Generator = 0) -> None:
        """Start an episode at the true states (shape (n, 3)).

        ``seed``: the episode seed (:func:`sensor_rng`), or a generator to draw from (a
        gymnasium environment's own ``np_random``).
        """
        x = np.asarray(true_states, dtype=float).reshape(self.n, 3)
        if isinstance(seed, np.random.Generator):
            self.rng = seed
        elif self._random:  # a perfect sensor draws nothing: skip the generator's set-up
            self.rng = sensor_rng(seed)
        self._previous = x.copy()
        self.commands[:] = x[:, 2:3]
        self.last_u = x[:, 2].copy()
        self.dropped[:] = 0

    def measure(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The measured states (shape (n, 3)) and a mask of the samples that arrived."""
        cfg = self.config
        if cfg.perfect:
            return x, self._all
        z = np.array(x, dtype=float).reshape(self.n, 3)
        if cfg.jitter:
            age = self.rng.uniform(0.0, cfg.jitter, self.n) / self.dt
            z -= age[:, None] * (z - self._previous)
        self._previous = np.array(x, dtype=float).reshape(self.n, 3)
        if self._noisy:
            z[:, :2] += self.rng.normal(0.0, self._std, (self.n, 2))
        if cfg.drop_rate:
            arrived = self.rng.random(self.n) >= cfg.drop_rate
            self.dropped += ~arrived
        else:
            arrived = self._all
        return z.reshape(np.shape(x)), arrived

    def sent(self, u: float | np.ndarray) -> None:
        """Record the commands sent this step (shape (n,)) [m/s^2]."""
        self.last_u[:] = u
        if self.m:
            self.commands[:, :-1] = self.commands[:, 1:]
            self.commands[:, -1] = self.last_u


class V2VChannel:
    """Each vehicle's broadcast, delivered to its follower late or not at all (docs section 3).

    Senders are indexed 0..n (0 = the lead); :meth:`send` stores the messages of step k, and
    :meth:`receive` gives each receiver the message its sender sent ``v2v_steps`` steps ago,
    unless it was lost (probability ``v2v_loss``), in which case the receiver keeps the last
    one it got (None before the first).
    """

    def __init__(self, config: SensorConfig, dt: float, n_receivers: int) -> None:
        self.delay = config.v2v_steps(dt)
        self.loss = config.v2v_loss
        self.n = n_receivers
        self._sent: list[list[V2VMessage]] = []
        self.held: list[V2VMessage | None] = [None] * n_receivers
        self.lost = np.zeros(n_receivers, dtype=np.int64)

    def reset(self) -> None:
        """Forget every message."""
        self._sent = []
        self.held = [None] * self.n
        self.lost[:] = 0

    def send(self, messages: list[V2VMessage]) -> None:
        """The messages of this step, one per sender (index 0 = the lead)."""
        self._sent.append(messages)
        if len(self._sent) > self.delay:
            del self._sent[0]

    def receive(self, senders: np.ndarray, rng: np.random.Generator) -> list[V2VMessage | None]:
        """What receiver i holds now; ``senders[i]`` is its sender's index (-1: none)."""
        if len(self._sent) < self.delay:
            return self.held
        due = self._sent[0]
        arrived = rng.random(self.n) >= self.loss if self.loss else np.ones(self.n, dtype=bool)
        held = self.held
        for i, s in enumerate(senders):
            if s < 0:
                held[i] = None
            elif arrived[i]:
                held[i] = due[s]
            else:
                self.lost[i] += 1
        return held
