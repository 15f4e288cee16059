"""String stability of a platoon: empirical ratios from time series, and transfer functions.

Pure functions over arrays. Vehicle 0 is the lead, 1..N follow; vehicle i's leader is i-1.
Per-vehicle series are arrays of shape (N + 1, T) sampled at the times ``t`` (T,); row 0 of the
spacing errors (the lead has none) is ignored. The definitions, the transfer functions and the
analytic condition are derived in docs/platoons.md (sections 1-2); the linear ACC law and its
gains are in docs/platoons.md section 3 (:mod:`sumo_acc.controllers.linear`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sumo_acc.controllers.base import Controller
from sumo_acc.controllers.linear import LinearACC, LinearACCConfig
from sumo_acc.errors import UserInputError
from sumo_acc.model import affine_map, ego_step, gap_error
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.plants.base import EgoState
from sumo_acc.plants.com import COMPlant


def _series(name: str, x: np.ndarray, t: np.ndarray | None = None) -> np.ndarray:
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 2 or arr.shape[0] < 3:
        raise UserInputError(f"{name} must have shape (N + 1, T) with N >= 2, got {arr.shape}")
    if t is not None and arr.shape[1] != len(t):
        raise UserInputError(f"{name} has {arr.shape[1]} samples, t has {len(t)}")
    if not np.all(np.isfinite(arr[1:])):
        raise UserInputError(f"{name} must be finite for the followers")
    return arr


def l2_norms(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Per-row L2 norm sqrt(integral x^2 dt) over time (trapezoid rule) [unit of x * s^0.5]."""
    return np.sqrt(np.trapezoid(np.asarray(x, dtype=float) ** 2, np.asarray(t, dtype=float)))


def _ratios(norms: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        r = norms[1:] / norms[:-1]
    # a car that does not move passes nothing on: 0 / 0 is no amplification
    return np.where((norms[1:] == 0) & (norms[:-1] == 0), 0.0, r)


def spacing_error_ratios(t: np.ndarray, e: np.ndarray) -> np.ndarray:
    """||e_i||_2 / ||e_{i-1}||_2 for i = 2..N (docs/platoons.md section 1) [-]."""
    e = _series("e", e, t)
    return _ratios(l2_norms(t, e[1:]))


def speed_error_ratios(v: np.ndarray) -> np.ndarray:
    """||v_i - v_{i-1}||_inf / ||v_{i-1} - v_{i-2}||_inf for i = 2..N [-]."""
    v = _series("v", v)
    return _ratios(np.abs(np.diff(v, axis=0)).max(axis=1))


def speed_deviation_ratios(v: np.ndarray) -> np.ndarray:
    """||v_i - v_i(0)||_inf / ||v_{i-1} - v_{i-1}(0)||_inf for i = 1..N [-].

    From an equilibrium start this is the empirical |G| of docs/platoons.md section 2 (in steady
    state under a sinusoidal lead), and it covers the first follower, which the error ratios
    cannot (the lead has no spacing error).
    """
    v = _series("v", v)
    return _ratios(np.abs(v - v[:, :1]).max(axis=1))


def peak_errors(e: np.ndarray) -> np.ndarray:
    """max_t |e_i| for i = 1..N [m]."""
    return np.abs(_series("e", e)[1:]).max(axis=1)


@dataclass(frozen=True)
class StringStability:
    """Empirical string stability of one platoon run (docs/platoons.md section 1)."""

    error_ratios: np.ndarray  # ||e_i||_2 / ||e_{i-1}||_2, i = 2..N [-]
    speed_ratios: np.ndarray  # ||v_i - v_{i-1}||_inf / ||v_{i-1} - v_{i-2}||_inf, i = 2..N [-]
    peak_error: np.ndarray  # max_t |e_i|, i = 1..N [m]
    tol: float = 0.0  # allowed excess over 1 (numerical noise) [-]

    @property
    def largest(self) -> float:
        """The largest ratio of either kind [-]."""
        return float(max(self.error_ratios.max(), self.speed_ratios.max()))

    @property
    def worst_car(self) -> int:
        """Index i (2..N) of the car with the largest ratio."""
        per_car = np.maximum(self.error_ratios, self.speed_ratios)
        return int(np.argmax(per_car)) + 2

    @property
    def stable(self) -> bool:
        """No ratio exceeds 1 + tol: no amplification along the platoon."""
        return self.largest <= 1.0 + self.tol


def string_stability(
    t: np.ndarray, e: np.ndarray, v: np.ndarray, tol: float = 0.0
) -> StringStability:
    """All empirical measures of one run; ``e`` [m], ``v`` [m/s] of shape (N + 1, T)."""
    return StringStability(
        spacing_error_ratios(t, e), speed_error_ratios(v), peak_errors(e), float(tol)
    )


# --- frequency domain (docs/platoons.md section 2) ------------------------------------------


def frequency_grid(w_max: float, n: int = 4000, w_min: float = 1e-4) -> np.ndarray:
    """Log-spaced angular frequencies [rad/s] from ``w_min`` to ``w_max``."""
    return np.logspace(math.log10(w_min), math.log10(w_max), n)


def peak_gain(w: np.ndarray, g: np.ndarray) -> tuple[float, float]:
    """The peak sup |G| on the grid and the frequency [rad/s] where it is reached."""
    mag = np.abs(g)
    k = int(np.argmax(mag))
    return float(mag[k]), float(w[k])


def acc_transfer(
    w: np.ndarray,
    config: LinearACCConfig,
    t_g: float,
    tau: float,
    delay: float = 0.0,
    ff_gain: float = 0.0,
    comm_delay: float = 0.0,
) -> np.ndarray:
    """G(jw) = V_i / V_{i-1} of the linear (C)ACC on the continuous COM (docs/platoons.md 2.1).

    ``delay`` [s] is the actuation delay; ``ff_gain`` [-] feeds forward the predecessor's
    acceleration received ``comm_delay`` [s] late (0: the plain ACC).
    """
    s = 1j * np.asarray(w, dtype=float)
    k_e, k_v, k_a = config.k_e, config.k_v, config.k_a
    num = k_e + k_v * s + ff_gain * np.exp(-comm_delay * s) * s**2
    den = (tau * s + 1) * s**2 * np.exp(delay * s) + k_e + (k_e * t_g + k_v) * s - k_a * s**2
    return num / den


def ploeg_transfer(
    w: np.ndarray,
    h: float,
    tau: float,
    k_p: float = 0.2,
    k_d: float = 0.7,
    delay: float = 0.0,
    comm_delay: float = 0.0,
) -> np.ndarray:
    """Ploeg et al.'s (2011) CACC string-stability transfer function (docs/platoons.md 2.3).

    Time gap ``h`` [s], lag ``tau`` [s], gains ``k_p`` [1/s^2] and ``k_d`` [1/s], actuation
    ``delay`` and ``comm_delay`` [s] of the predecessor's command.
    """
    s = 1j * np.asarray(w, dtype=float)
    plant = np.exp(-delay * s) / (s**2 * (tau * s + 1))
    k = k_p + k_d * s
    return (k * plant + np.exp(-comm_delay * s)) / ((h * s + 1) * (1 + k * plant))


def discrete_acc_transfer(
    w: np.ndarray,
    config: LinearACCConfig,
    params: ACCParams,
    delay_steps: int = 0,
    ff_gain: float = 0.0,
    comm_delay_steps: int = 0,
) -> np.ndarray:
    """G(e^{jw dt}) of the sampled loop: the COM's own step (RK4, ZOH), law applied per step.

    Delays are whole control steps (docs/platoons.md section 2.2).
    """
    for name, n in (("delay_steps", delay_steps), ("comm_delay_steps", comm_delay_steps)):
        if not (isinstance(n, int) and n >= 0):
            raise UserInputError(f"{name} must be an integer >= 0, got {n!r}")
    a_d, b_d = (np.array(m) for m in affine_map(lambda x, u: ego_step(x, u, params), 3))
    k = np.array([config.k_e, config.k_e * params.t_g + config.k_v, -config.k_a])
    z = np.exp(1j * np.asarray(w, dtype=float) * params.dt)
    out = np.empty(z.shape, dtype=complex)
    for idx, zk in np.ndenumerate(z):
        phi = np.linalg.solve(zk * np.eye(3) - a_d, b_d) * zk**-delay_steps
        f = np.array([config.k_e, config.k_v, ff_gain * zk**-comm_delay_steps])
        out[idx] = (f @ phi) / (1 + k @ phi)
    return out


def acc_string_stable(config: LinearACCConfig, t_g: float, tau: float) -> bool:
    """The analytic condition for the delay-free linear ACC (docs/platoons.md section 2.1).

    |G(jw)| <= 1 for all w iff c1 >= 0 and c2 + 2 tau sqrt(c1) >= 0, with
    c1 = k_e t_g (2 k_v + k_e t_g) - 2 k_e (1 - k_a) and c2 = (1 - k_a)^2 - 2 tau (k_v + k_e t_g).
    """
    k_e, k_v, k_a = config.k_e, config.k_v, config.k_a
    c1 = k_e * t_g * (2 * k_v + k_e * t_g) - 2 * k_e * (1 - k_a)
    c2 = (1 - k_a) ** 2 - 2 * tau * (k_v + k_e * t_g)
    return c1 >= 0 and c2 + 2 * tau * math.sqrt(c1) >= 0


def local_gains(
    controller: Controller, x: Sequence[float] = (0.0, 0.0, 0.0), h: float = 1e-4
) -> tuple[float, LinearACCConfig]:
    """A static law u(x) linearised at the ACC state ``x`` ([m, m/s, m/s^2]).

    Returns u(x) [m/s^2] and the gains of u(x + dx) ~ u(x) + k_e de + k_v de_v + k_a da as a
    :class:`LinearACCConfig` (central differences, step ``h`` in each coordinate), whose
    transfer functions are then the linearisation's (docs/platoons.md section 6.5). Every
    evaluation starts from ``reset()``; for a piecewise-linear actor (ReLU) the result is the
    law of the linear piece around ``x``, valid for signals small enough to stay on it.
    """
    x0 = np.asarray(x, dtype=float)

    def act(state: np.ndarray) -> float:
        controller.reset()
        return float(controller.act(Observation.exact(state)))

    k_e, k_v, k_a = ((act(x0 + h * d) - act(x0 - h * d)) / (2 * h) for d in np.eye(3))
    return act(x0), LinearACCConfig(k_e=k_e, k_v=k_v, k_a=k_a)


# --- a platoon of COM cars (the check of the transfer functions) ----------------------------


@dataclass(frozen=True)
class PlatoonRun:
    """Series of a simulated platoon, shape (N + 1, T); row 0 is the lead."""

    t: np.ndarray  # [s]
    v: np.ndarray  # speed [m/s]
    e: np.ndarray  # spacing error [m] (row 0: NaN)
    u: np.ndarray  # commanded acceleration [m/s^2] (row 0: NaN)
    saturated: int  # car-steps whose command was clipped to [u_min, u_max] [-]


def sinusoid_lead(
    t: np.ndarray, v0: float, amplitude: float, w: float
) -> tuple[np.ndarray, np.ndarray]:
    """A lead at ``v0`` + ``amplitude`` sin(w t) [m/s]: exact position [m] and speed [m/s]."""
    s = v0 * t + amplitude / w * (1.0 - np.cos(w * t))
    return s, v0 + amplitude * np.sin(w * t)


def simulate_platoon(
    lead_s: np.ndarray,
    lead_v: np.ndarray,
    n_cars: int,
    params: ACCParams,
    config: LinearACCConfig | None = None,
    delay: float = 0.0,
    length: float = 5.0,
    controllers: Sequence[Controller] | None = None,
) -> PlatoonRun:
    """``n_cars`` COM plants (:class:`~sumo_acc.plants.com.COMPlant`) each run by a LinearACC.

    The lead's samples are given; the followers start at equilibrium behind it (e = 0, lead's
    speed, a = 0). ``length`` [m] is every car's length. ``controllers`` (one per car, each
    fed the exact state and both speeds) replace the LinearACCs of ``config``; ``saturated``
    then counts the commands at u_min or u_max.
    """
    if len(lead_s) != len(lead_v) or len(lead_v) < 2:
        raise UserInputError(
            f"lead_s and lead_v need one equal length >= 2, got {len(lead_s)}, {len(lead_v)}"
        )
    if not (isinstance(n_cars, int) and n_cars >= 1):
        raise UserInputError(f"n_cars must be an integer >= 1, got {n_cars!r}")
    steps = len(lead_v)
    t = np.arange(steps) * params.dt
    cars = list(controllers) if controllers is not None else []
    if controllers is None:
        cars = [LinearACC(params, config) for _ in range(n_cars)]
    if len(cars) != n_cars:
        raise UserInputError(f"controllers has {len(cars)} entries, n_cars is {n_cars}")
    for c in cars:
        c.reset()
    plants = [COMPlant(params, delay) for _ in range(n_cars)]
    s = np.full((n_cars + 1, steps), np.nan)
    v, e, u = s.copy(), s.copy(), s.copy()
    s[0], v[0] = lead_s, lead_v
    spacing = params.d0 + params.t_g * lead_v[0] + length
    ego = [
        plant.reset(EgoState(lead_s[0] - (i + 1) * spacing, lead_v[0], 0.0))
        for i, plant in enumerate(plants)
    ]
    for k in range(steps):
        for i, (ctrl, plant) in enumerate(zip(cars, plants, strict=True), start=1):
            s[i, k], v[i, k] = ego[i - 1].s, ego[i - 1].v
            e[i, k] = gap_error(s[i - 1, k] - s[i, k] - length, v[i, k], params)
            x = np.array([e[i, k], v[i - 1, k] - v[i, k], ego[i - 1].a])
            obs = Observation(x, x, t[k], v_ego=v[i, k], v_lead=v[i - 1, k])
            u[i, k] = ctrl.act(obs)
            ego[i - 1] = plant.step(u[i, k])
    if controllers is None:
        return PlatoonRun(t, v, e, u, sum(c.saturated for c in cars))  # type: ignore[attr-defined]
    at_bound = (u[1:] >= params.u_max - 1e-9) | (u[1:] <= params.u_min + 1e-9)
    return PlatoonRun(t, v, e, u, int(at_bound.sum()))


def sinusoid_amplitude(t: np.ndarray, x: np.ndarray, w: float) -> np.ndarray:
    """Least-squares amplitude of the w [rad/s] component of each row of ``x`` (with offset)."""
    basis = np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
    coef, *_ = np.linalg.lstsq(basis, np.atleast_2d(x).T, rcond=None)
    return np.hypot(coef[1], coef[2])


def measured_gain(
    controllers: Sequence[Controller],
    w: float,
    params: ACCParams,
    amplitude: float = 0.5,
    v0: float = 20.0,
    settle: int = 3,
    periods: int = 3,
) -> tuple[np.ndarray, int]:
    """|V_i / V_{i-1}| at ``w`` [rad/s] measured in a COM platoon of ``controllers``.

    The lead runs ``v0`` + ``amplitude`` sin(w t) [m/s] (:func:`sinusoid_lead`); after
    ``settle`` periods the last ``periods`` are fitted (:func:`sinusoid_amplitude`) for every
    car's speed, so entry i - 1 is car i's amplitude over car i - 1's (docs/platoons.md
    section 6.5). Also returns the saturated car-steps (0: the measurement is linear in u).
    """
    period = 2 * math.pi / w
    steps = round((settle + periods) * period / params.dt) + 1
    t = np.arange(steps) * params.dt
    lead_s, lead_v = sinusoid_lead(t, v0, amplitude, w)
    run = simulate_platoon(lead_s, lead_v, len(controllers), params, controllers=controllers)
    keep = t >= settle * period
    amp = sinusoid_amplitude(t[keep], run.v[:, keep], w)
    return amp[1:] / amp[:-1], run.saturated
