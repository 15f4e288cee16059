"""Environment configuration: frozen typed dataclasses, loaded from a mapping (highway-env style).

``gym.make(id, config={...})`` builds the environment's :class:`EnvConfig` (fixed for the
environment's life: the spaces depend on it); ``reset(options={...})`` builds an episode's
options (that episode only). Every value is checked against the field's type hint
(:func:`typing.get_type_hints`, through :mod:`sumo_acc.configs`), so a wrong key, type or value
is a one-line :class:`~sumo_acc.errors.UserInputError` naming the key and what is allowed. The
keys are documented in ``docs/environments.md`` section 2.
"""

from __future__ import annotations

import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import numpy as np

from sumo_acc.configs import convert, field_types
from sumo_acc.errors import UserInputError
from sumo_acc.params import TRAINING_RANGE, StateRange

LeadProfile = Callable[[float], float] | tuple[float, ...] | None


_LEAD_ALLOWED = "a function of time [s] -> m/s^2, a list of numbers (one per step) or none"


def _plain(value: object) -> object:
    """Turn numpy scalars and arrays into Python numbers and lists (what the loader checks)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, tuple) and any(isinstance(v, np.generic) for v in value):
        return [v.item() if isinstance(v, np.generic) else v for v in value]
    return value


_TYPES: dict[type, dict[str, Any]] = {}
_DEFAULTS: dict[type, Any] = {}


def _types(cls: type) -> dict[str, Any]:
    """The field types of ``cls``, resolved once (``get_type_hints`` costs ~0.1 ms a call)."""
    if cls not in _TYPES:
        _TYPES[cls] = field_types(cls)
    return _TYPES[cls]


def _accepts_callable(tp: Any) -> bool:
    return any(get_origin(a) is Callable for a in (tp, *get_args(tp)))


@dataclass(frozen=True)
class _Checked:
    """Base of the config dataclasses: every field is checked and converted on construction.

    The types come from the hints through the project's one loader
    (:func:`sumo_acc.configs.convert`); a function-valued field (``lead_accel``) also takes any
    callable.
    """

    _what: typing.ClassVar[str] = "config"

    def __post_init__(self) -> None:
        for name, tp in _types(type(self)).items():
            value = getattr(self, name)
            if callable(value) and _accepts_callable(tp):
                continue
            try:
                value = convert(_plain(value), tp, f"{self._what} key {name!r}")
            except UserInputError:
                if not _accepts_callable(tp):
                    raise
                self._fail(name, _LEAD_ALLOWED, value)
            object.__setattr__(self, name, value)
        self._check()

    def _check(self) -> None:
        """Value checks beyond the types (overridden)."""

    def _fail(self, key: str, allowed: str, value: object) -> typing.NoReturn:
        text = repr(value)
        text = text if len(text) <= 60 else text[:57] + "..."
        raise UserInputError(f"{self._what} key {key!r} must be {allowed}, got {text}")

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any] | _Checked | None) -> typing.Self:
        """Build from a mapping of keys to values; unknown keys are an error."""
        if mapping is None:  # the usual reset: one shared default instance (frozen)
            if cls not in _DEFAULTS:
                _DEFAULTS[cls] = cls()
            return _DEFAULTS[cls]
        if isinstance(mapping, cls):
            return mapping
        if not isinstance(mapping, Mapping):
            raise UserInputError(
                f"{cls._what} must be a mapping of keys to values, got {type(mapping).__name__}"
            )
        names = [f.name for f in fields(cls)]
        unknown = sorted(str(k) for k in mapping if k not in names)
        if unknown:
            raise UserInputError(f"unknown {cls._what} key(s) {unknown}; allowed: {sorted(names)}")
        return cls(**mapping)

    def to_dict(self) -> dict[str, Any]:
        """The settings as a plain mapping (for logs and ``info``)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _range(cfg: _Checked, key: str) -> None:
    lo, hi = getattr(cfg, key)
    if lo > hi:
        cfg._fail(key, "a range [low, high] with low <= high", [lo, hi])


@dataclass(frozen=True)
class EnvConfig(_Checked):
    """What both environments share (``docs/environments.md`` section 2).

    Units: ``delay`` [s]; ``init_e`` [m], ``init_e_v`` [m/s], ``init_a`` [m/s^2] (uniform ranges
    of the initial state); ``noise_e`` [m] and ``noise_e_v`` [m/s] (standard deviations of the
    Gaussian noise on the observed e and e_v; the reward always uses the true state).
    """

    plant: Literal["com", "hfm"] = "com"
    delay: float | None = None  # actuation delay [s]; None = the plant's own (COM 0, HFM 0.2)
    init_e: tuple[float, float] = TRAINING_RANGE.e  # [m]
    init_e_v: tuple[float, float] = TRAINING_RANGE.e_v  # [m/s]
    init_a: tuple[float, float] = TRAINING_RANGE.a  # [m/s^2]
    noise_e: float = 0.0  # observation noise std on e [m]
    noise_e_v: float = 0.0  # observation noise std on e_v [m/s]
    reward_clip: bool = True  # reward = -cost clipped to [-1, 0]; False: -cost
    obs_history: int = 1  # states stacked in the observation (k >= 1)
    obs_commands: int = 0  # last commands u sent, appended (m >= 0)
    obs_lead: bool = False  # append the leader's speed [m/s] and acceleration [m/s^2]
    obs_normalise: bool = False  # divide every entry by its scale (docs section 3)

    def _check(self) -> None:
        if self.delay is not None and self.delay < 0:
            self._fail("delay", "None or a number of seconds >= 0", self.delay)
        for key in ("init_e", "init_e_v", "init_a"):
            _range(self, key)
        for key in ("noise_e", "noise_e_v"):
            if getattr(self, key) < 0:
                self._fail(key, "a standard deviation >= 0", getattr(self, key))
        if self.obs_history < 1:
            self._fail("obs_history", "an integer >= 1", self.obs_history)
        if self.obs_commands < 0:
            self._fail("obs_commands", "an integer >= 0", self.obs_commands)

    @property
    def init_range(self) -> StateRange:
        """The box the initial state is drawn from."""
        return StateRange(self.init_e, self.init_e_v, self.init_a)

    @property
    def noisy(self) -> bool:
        """True if the observation carries noise."""
        return self.noise_e > 0 or self.noise_e_v > 0

    @property
    def plain(self) -> bool:
        """True for the default observation: the 3-value state, exact."""
        return (
            self.obs_history == 1
            and self.obs_commands == 0
            and not (self.obs_lead or self.obs_normalise or self.noisy)
        )


@dataclass(frozen=True)
class ComEnvConfig(EnvConfig):
    """``sumo_acc/CarFollowing-v0``: a point lead on an empty road (``v0`` [m/s])."""

    v0: float = 20.0  # ego initial speed [m/s]; the COM's cost does not depend on it
    lead_accel: LeadProfile = None  # lead acceleration [m/s^2]: per step, or a function of t
    detect_collisions: bool = False  # end the episode (terminated) when the gap reaches 0


@dataclass(frozen=True)
class SumoEnvConfig(EnvConfig):
    """``sumo_acc/SumoCarFollowing-v0``: a SUMO scenario (a route file)."""

    route: Path = Path("routes/constant.rou.xml")
    v0: float | None = None  # ego initial speed [m/s]; None = the route file's
    x0_from_route: bool = False  # start from the route file's x0 instead of the init ranges
    # auto: libsumo, or traci when this process already runs a libsumo simulation
    sumo_backend: Literal["auto", "libsumo", "traci"] = "auto"
    # SUMO's own options (a mapping KEY -> value, e.g. {"fcd-output": "fcd.xml"}), as pairs
    sumo_options: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        if isinstance(self.sumo_options, Mapping):  # frozen as pairs, checked below
            object.__setattr__(self, "sumo_options", tuple(self.sumo_options.items()))
        super().__post_init__()
        if self.sumo_options:  # against SUMO's own option list (docs/traffic.md)
            from sumo_acc.traffic.options import check_options  # the traffic package: on use

            checked = check_options(dict(self.sumo_options), f"{self._what} key 'sumo_options'")
            object.__setattr__(self, "sumo_options", tuple(checked.items()))


@dataclass(frozen=True)
class ComEpisode(_Checked):
    """Reset options of ``sumo_acc/CarFollowing-v0``, for one episode (None = the config's)."""

    _what: typing.ClassVar[str] = "reset option"

    x0: tuple[float, float, float] | None = None  # [e m, e_v m/s, a m/s^2]
    v0: float | None = None  # [m/s]
    delay: float | None = None  # [s]
    lead_accel: LeadProfile = None  # [m/s^2]; () = a constant-speed lead

    def _check(self) -> None:
        if self.delay is not None and self.delay < 0:
            self._fail("delay", "None or a number of seconds >= 0", self.delay)


@dataclass(frozen=True)
class SumoEpisode(_Checked):
    """Reset options of ``sumo_acc/SumoCarFollowing-v0``, for one episode (None = the config's)."""

    _what: typing.ClassVar[str] = "reset option"

    x0: tuple[float, float, float] | None = None  # [e m, e_v m/s, a m/s^2]
    v0: float | None = None  # [m/s]
    delay: float | None = None  # [s]
    route: Path | None = None

    def _check(self) -> None:
        if self.delay is not None and self.delay < 0:
            self._fail("delay", "None or a number of seconds >= 0", self.delay)


__all__ = ["ComEnvConfig", "ComEpisode", "EnvConfig", "SumoEnvConfig", "SumoEpisode"]
