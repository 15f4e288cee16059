"""A highway-env scenario as the user names it: lanes, traffic, lead profile (docs/highway.md).

Plain values only, so batch files and environment configs are checked without importing
highway-env (its import pulls in pygame, ~1 s): :class:`HighwayScenario` is validated on
construction with one-line :class:`~sumo_acc.errors.UserInputError` messages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from sumo_acc.cycles import find_cycle
from sumo_acc.errors import UserInputError
from sumo_acc.params import MAX_SPEED, PARAM_RANGES, STATE_BOUND, ACCParams, is_multiple

DEFAULT_DURATION = 20.0  # episode length without a lead cycle [s] (ACCParams().episode_s)
MAX_LANES = 8  # lanes of the straight road [-]; highway-env draws any number, 8 is a wide road
MAX_VEHICLES = 200  # highway-env's step is O(n^2) in its vehicles: bound the work per step


@dataclass(frozen=True)
class HighwayScenario:
    """Road, traffic and lead of one highway-env scene (docs/highway.md section 2)."""

    lanes: int = 3  # lanes of the straight road [-]
    ego_lane: int = 1  # lane index of ego and lead (0 = the first lane highway-env draws) [-]
    vehicles: int = 20  # IDM/MOBIL vehicles besides ego and lead [-]
    density: float = 1.0  # highway-env's vehicles_density: spacing = default / density [-]
    duration_s: float | None = None  # episode length [s]; None = 20 s, or the lead cycle's
    # who drives the first leader; None: "scripted" with a lead_accel or lead_cycle, else "idm"
    lead_model: Literal["scripted", "idm"] | None = None
    lead_accel: float | tuple[float, ...] | None = None  # scripted lead [m/s^2], const or per step
    lead_cycle: str | None = None  # drive cycle the scripted lead replays (routes/cycles/<name>)
    speed_limit: float = 30.0  # lane speed limit [m/s]: caps IDM target speeds (highway-env's)
    sensor_range: float = 250.0  # ego's range sensor [m]; beyond it a virtual leader
    simulation_frequency: int = 10  # highway-env steps per second [Hz], a multiple of 1/dt

    def __post_init__(self) -> None:
        where = "highway scenario"
        _int(self.lanes, where, "lanes", 1, MAX_LANES)
        _int(self.ego_lane, where, "ego_lane", 0, self.lanes - 1)
        _int(self.vehicles, where, "vehicles", 0, MAX_VEHICLES)
        _num(self.density, where, "density", 1e-3, 100.0)
        _num(self.speed_limit, where, "speed_limit", 1.0, MAX_SPEED)
        _num(self.sensor_range, where, "sensor_range", 1.0, 1000.0)
        _int(self.simulation_frequency, where, "simulation_frequency", 1, 1000)
        if self.duration_s is not None:
            _num(self.duration_s, where, "duration_s", 1e-3, PARAM_RANGES["episode_s"][1])
        if self.lead_model not in (None, "scripted", "idm"):
            raise UserInputError(
                f"{where}: lead_model must be 'scripted' or 'idm', got {self.lead_model!r}"
            )
        if self.lead_accel is not None and self.lead_cycle is not None:
            raise UserInputError(f"{where}: give at most one of lead_accel and lead_cycle")
        scripted = self.lead_accel is not None or self.lead_cycle is not None
        if scripted and self.lead_model == "idm":
            raise UserInputError(
                f"{where}: lead_accel and lead_cycle script the lead; they need "
                f"lead_model = 'scripted', got {self.lead_model!r}"
            )
        la = self.lead_accel
        bound = STATE_BOUND[2]
        if isinstance(la, tuple):
            if not la:
                raise UserInputError(f"{where}: lead_accel must not be an empty list")
            for i, a in enumerate(la):
                _num(a, where, f"lead_accel[{i}]", -bound, bound)
        elif la is not None:
            _num(la, where, "lead_accel", -bound, bound)
        if self.lead_cycle is not None:
            find_cycle(self.lead_cycle, None, where)  # the name is known (raises otherwise)

    @property
    def scripted_lead(self) -> bool:
        """True when the first leader replays a profile (constant speed without one)."""
        if self.lead_model is not None:
            return self.lead_model == "scripted"
        return self.lead_accel is not None or self.lead_cycle is not None

    def substeps(self, params: ACCParams) -> int:
        """highway-env steps per control step [-]: simulation_frequency x dt, an integer."""
        n = self.simulation_frequency * params.dt
        if not is_multiple(n, 1.0) or round(n) < 1:
            raise UserInputError(
                f"highway scenario: simulation_frequency {self.simulation_frequency} Hz must be a "
                f"multiple of the control rate 1/dt = {1.0 / params.dt:g} Hz (docs/highway.md)"
            )
        return round(n)

    def cycle_speeds(self, params: ACCParams) -> np.ndarray | None:
        """The lead cycle's speeds at k dt [m/s] (piecewise linear), or None without a cycle."""
        if self.lead_cycle is None:
            return None
        return find_cycle(self.lead_cycle).resample(params.dt)

    def duration(self, params: ACCParams) -> float:
        """Episode length [s]: ``duration_s``, else the lead cycle's, else 20 s."""
        speeds = self.cycle_speeds(params)
        cycle_s = None if speeds is None else (len(speeds) - 1) * params.dt
        if self.duration_s is None:
            return DEFAULT_DURATION if cycle_s is None else cycle_s
        if cycle_s is not None and self.duration_s > cycle_s + 1e-9:
            raise UserInputError(
                f"highway scenario: duration_s {self.duration_s:g} s is longer than the lead's "
                f"cycle {self.lead_cycle!r} ({cycle_s:g} s)"
            )
        params.steps(self.duration_s, "highway scenario: duration_s")
        return float(self.duration_s)

    def lead_profile(self, params: ACCParams) -> np.ndarray | None:
        """Scripted lead acceleration per control step [m/s^2]; None = constant speed.

        A cycle's piecewise-linear speed is a constant acceleration per step, the same profile
        as the SUMO lead's replay and as ``PointLeadScene`` with ``lead_accel`` (docs/highway.md
        section 4). A constant ``lead_accel`` holds for the whole episode.
        """
        speeds = self.cycle_speeds(params)
        if speeds is not None:
            return np.diff(speeds) / params.dt
        la = self.lead_accel
        if la is None:
            return None
        n = round(self.duration(params) / params.dt)
        if isinstance(la, tuple):
            return np.array(la, dtype=float)
        return np.full(n, float(la))

    def check(self, params: ACCParams, x0: tuple[float, float, float], v0: float) -> None:
        """The initial state fits the scenario: speeds >= 0, lead ahead, a cycle's start speed."""
        e, ev, _a = x0
        where = "highway scenario"
        if v0 < 0 or v0 + ev < 0:
            raise UserInputError(f"{where}: v0 {v0:g} with e_v0 {ev:g} gives a negative speed")
        if e + params.d0 + params.t_g * v0 <= 0:
            raise UserInputError(f"{where}: x0 e {e:g} with v0 {v0:g} puts the lead behind the ego")
        speeds = self.cycle_speeds(params)
        if speeds is not None and abs(v0 + ev - speeds[0]) > 1e-9:
            raise UserInputError(
                f"{where}: the lead replays {self.lead_cycle!r} from {speeds[0]:g} m/s, but "
                f"v0 + e_v0 = {v0 + ev:g} m/s"
            )
        profile = self.lead_profile(params)
        if profile is not None:
            n = round(self.duration(params) / params.dt)
            v_min = v0 + ev + float(np.min(np.cumsum(profile[:n]) * params.dt, initial=0.0))
            if v_min < -1e-9:
                raise UserInputError(
                    f"{where}: the lead's acceleration profile drives it backwards "
                    f"(from {v0 + ev:g} m/s down to {v_min:g} m/s)"
                )

    def initial_speed(self, params: ACCParams, x0: tuple[float, float, float]) -> float:
        """The ego's default initial speed [m/s]: a cycle's first speed - e_v0, else 20 m/s."""
        speeds = self.cycle_speeds(params)
        if speeds is None:
            return 20.0
        return max(0.0, float(speeds[0]) - x0[1])


def _num(value: object, where: str, key: str, lo: float, hi: float) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not ok or not math.isfinite(float(value)) or not lo <= float(value) <= hi:  # type: ignore[arg-type]
        raise UserInputError(f"{where}: {key} must be a number in [{lo:g}, {hi:g}], got {value!r}")
    return float(value)  # type: ignore[arg-type]


def _int(value: object, where: str, key: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise UserInputError(f"{where}: {key} must be an integer in [{lo}, {hi}], got {value!r}")
    return value
