"""Safety and comfort metrics of one controlled vehicle's episode (docs/safety.md).

Computed in one place from the per-step log (gap, speeds and the plant's actual acceleration),
for every controller and every plant, so every table means the same thing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sumo_acc.params import _check_positive


@dataclass(frozen=True)
class SafetyParams:
    """Thresholds of the safety metrics (docs/safety.md sections 1-2)."""

    d_min: float = 2.0  # standstill part of the safety gap [m]
    t_min: float = 0.5  # time part of the safety gap [s] (below the study's t_g = 1 s)
    ttc_warn: float = 3.0  # time-to-collision warning level [s]
    thw_iso: float = 0.8  # ISO 15622 smallest time-gap setting [s]
    v_min_thw: float = 0.1  # time headway is defined above this ego speed [m/s]

    def __post_init__(self) -> None:
        _check_positive(self, "d_min", "t_min", "ttc_warn", "thw_iso", "v_min_thw")


# ISO 15622 limits, linear in speed between 5 and 20 m/s (docs/safety.md section 3).
_ISO_SPEEDS = (5.0, 20.0)  # [m/s]
_ISO_DECEL = (5.0, 3.5)  # largest 2 s average deceleration [m/s^2]
_ISO_JERK = (5.0, 2.5)  # largest 1 s average rate of increase of deceleration [m/s^3]
_ISO_DECEL_WINDOW_S = 2.0
_ISO_JERK_WINDOW_S = 1.0


def time_to_collision(gap: np.ndarray, v_rel: np.ndarray) -> np.ndarray:
    """TTC = gap / v_rel [s] where closing (v_rel = v_ego - v_lead > 0), else infinite."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(v_rel > 0.0, gap / np.where(v_rel > 0.0, v_rel, 1.0), math.inf)


def safety_gap(v_ego: np.ndarray, sp: SafetyParams) -> np.ndarray:
    """The constraint's smallest allowed gap d_min + t_min v_ego [m]."""
    return sp.d_min + sp.t_min * v_ego


def _window_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Means of ``x`` over every window of ``n`` consecutive samples (empty when too short)."""
    if len(x) < n or n < 1:
        return np.array([])
    c = np.concatenate([[0.0], np.cumsum(x)])
    return (c[n:] - c[:-n]) / n


def iso_excess(v: np.ndarray, a: np.ndarray, dt: float) -> tuple[float, float]:
    """How far the ego exceeds ISO 15622's deceleration and jerk limits (<= 0: compliant).

    Returns the largest (2 s average deceleration - its limit) [m/s^2] and (1 s average rate
    of increase of deceleration - its limit) [m/s^3], the limits taken at the window's mean
    speed; NaN when the episode is shorter than a window.
    """
    out = []
    for window_s, limits, rate in (
        (_ISO_DECEL_WINDOW_S, _ISO_DECEL, False),
        (_ISO_JERK_WINDOW_S, _ISO_JERK, True),
    ):
        n = round(window_s / dt)
        if rate:  # the 1 s average of -da/dt is the drop of a over the window
            value = (a[:-n] - a[n:]) / window_s if len(a) > n else np.array([])
            speed = _window_mean(v, n + 1)
        else:
            value = -_window_mean(a, n)
            speed = _window_mean(v, n)
        if not value.size:
            out.append(math.nan)
            continue
        limit = np.interp(speed, _ISO_SPEEDS, limits)
        out.append(float(np.max(value - limit)))
    return out[0], out[1]


def safety_metrics(
    gap: np.ndarray,
    v_ego: np.ndarray,
    v_lead: np.ndarray,
    a: np.ndarray,
    dt: float,
    sp: SafetyParams | None = None,
) -> dict[str, Any]:
    """The episode's safety and comfort figures (docs/safety.md), from per-step samples.

    Args:
        gap: bumper-to-bumper gap to the current leader [m].
        v_ego: ego speed [m/s].
        v_lead: leader speed [m/s].
        a: the plant's actual acceleration [m/s^2] (not the command).
        dt: sample step [s].
        sp: thresholds (defaults of :class:`SafetyParams`).
    """
    sp = sp or SafetyParams()
    if not len(gap):
        return {}
    ttc = time_to_collision(gap, v_ego - v_lead)
    moving = v_ego > sp.v_min_thw
    thw = gap[moving] / v_ego[moving]
    margin = gap - safety_gap(v_ego, sp)
    jerk = np.diff(a) / dt
    decel_excess, jerk_excess = iso_excess(v_ego, a, dt)
    return {
        "gap_min": float(gap.min()),
        "ttc_min": float(ttc.min()),
        "ttc_below_s": float(np.count_nonzero(ttc < sp.ttc_warn) * dt),
        "thw_min": float(thw.min()) if thw.size else math.inf,
        "thw_below_iso_s": float(np.count_nonzero(thw < sp.thw_iso) * dt),
        "safety_violations": int(np.count_nonzero(margin < 0.0)),
        "safety_violation_s": float(np.count_nonzero(margin < 0.0) * dt),
        "safety_margin_min": float(margin.min()),
        "decel_peak": float(max(0.0, -a.min())),
        "jerk_peak": float(np.abs(jerk).max()) if jerk.size else 0.0,
        "iso_decel_excess": decel_excess,
        "iso_jerk_excess": jerk_excess,
    }


# ---------------------------------------------------------------- the lead's predicted motion

LEAD_MODELS = ("constant", "braking", "measured")  # docs/safety.md section 4


def stopping_accel(v0: float, accel: np.ndarray, dt: float) -> np.ndarray:
    """Per-step accelerations [m/s^2] of a lead that never reverses.

    Each step's value of ``accel`` is held over the step, except that a deceleration which would
    take the lead below standstill within the step is cut to stop it exactly at the step's end
    (-v/dt), and a stopped lead stays stopped under a negative value (docs/safety.md section 4).
    """
    out = np.empty(len(accel))
    v = float(v0)
    for k, a in enumerate(accel):
        out[k] = max(float(a), -v / dt)
        v = max(0.0, v + out[k] * dt)
    return out


def lead_offsets(v0: float, accel: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The lead's deviation from constant speed after each of the steps of ``accel``.

    Returns (ds, dv): ds_k = s_k - s_0 - v0 k dt [m] and dv_k = v_k - v0 [m/s] for k = 1..n,
    with the per-step accelerations already the effective ones (:func:`stopping_accel`) and
    integrated exactly (constant acceleration over a step, as the COM scene moves its lead).
    """
    a = np.asarray(accel, dtype=float)
    dv_end = np.cumsum(a) * dt
    dv_start = np.concatenate([[0.0], dv_end[:-1]])
    ds = np.cumsum(dv_start * dt + 0.5 * a * dt * dt)
    return ds, dv_end


def lead_model_accel(
    model: str, v_lead: float, a_lead: float, b_lead: float, dt: float, n: int
) -> np.ndarray:
    """The n per-step lead accelerations [m/s^2] a constrained MPC assumes (docs/safety.md 4).

    ``constant``: zero; ``braking``: the worst case, -``b_lead`` down to standstill;
    ``measured``: the measured ``a_lead`` held (down to standstill when negative).
    """
    if model not in LEAD_MODELS:
        raise ValueError(f"unknown lead model {model!r}; choose one of {', '.join(LEAD_MODELS)}")
    raw = {"constant": 0.0, "braking": -b_lead, "measured": a_lead}[model]
    if not math.isfinite(raw):
        raw = 0.0  # no measured acceleration: the constant-speed model
    return stopping_accel(v_lead, np.full(n, raw), dt)


def braking_profile(
    v_lead: float, decel: float, t_start: float, dt: float, n: int
) -> tuple[float, ...]:
    """A lead that cruises until ``t_start`` [s], then brakes at ``decel`` [m/s^2] to standstill.

    One acceleration per control step (n steps of ``dt`` [s]); the braking step that reaches
    standstill is cut so the lead stops exactly at its end (:func:`stopping_accel`).
    """
    k0 = round(t_start / dt)
    raw = np.concatenate([np.zeros(min(k0, n)), np.full(max(0, n - k0), -float(decel))])
    return tuple(float(a) for a in stopping_accel(v_lead, raw, dt))
