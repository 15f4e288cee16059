"""The control-oriented model (COM) and the stage cost: one definition for numpy and CasADi.

Every function here takes plain floats / numpy arrays *or* CasADi symbols and returns the same
kind, so the numeric simulation and the MPC's symbolic model share one text (docs/formulation.md
sections 1-2). :func:`cost_terms` also takes torch tensors (the DRL critic's known-reward
part), and every function takes jax arrays (the JAX training env, ``sumo_acc.rl.jax_env``)
without this module importing jax. Nothing here knows about traffic, controllers or plants.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np

from sumo_acc.params import ACCParams

_SYMBOLIC: tuple[type, ...] = ()  # CasADi's symbol types, once CasADi is loaded


def _is_symbolic(*values: Any) -> bool:
    # CasADi is imported by whoever builds a symbol; numeric runs never import it (start-up time).
    global _SYMBOLIC
    if not _SYMBOLIC and "casadi" in sys.modules:
        ca = sys.modules["casadi"]
        _SYMBOLIC = (ca.SX, ca.MX, ca.DM)
    return any(isinstance(v, _SYMBOLIC) for v in values)


def _jax_numpy(*values: Any) -> Any:
    """``jax.numpy`` if any value is a jax array or tracer, else None.

    One dict look-up when jax was never imported (every process but the JAX backend's).
    """
    jnp = sys.modules.get("jax.numpy")
    if jnp is None:
        return None
    array = sys.modules["jax"].Array
    return jnp if any(isinstance(v, array) for v in values) else None


def _sqrt(x: Any) -> Any:
    if isinstance(x, float):  # Python or numpy float: the simulation's hot path
        return math.sqrt(x)
    jnp = _jax_numpy(x)
    if jnp is not None:
        return jnp.sqrt(x)
    if _is_symbolic(x):
        return sys.modules["casadi"].sqrt(x)
    if hasattr(x, "sqrt") and not isinstance(x, np.ndarray):  # a torch tensor (RL critic)
        return x.sqrt()
    return np.sqrt(x)


def _vec(parts: Sequence[Any]) -> Any:
    jnp = _jax_numpy(*parts)
    if jnp is not None:
        return jnp.stack(parts)
    if _is_symbolic(*parts):
        return sys.modules["casadi"].vertcat(*parts)
    return np.array(parts, dtype=float)


def accel_rate(a: Any, u: Any, p: ACCParams) -> Any:
    """First-order powertrain lag da/dt = (u - a) / tau [m/s^3] (docs/formulation.md section 1).

    This is also the jerk j used by the cost (section 2).
    """
    return (u - a) / p.tau


def com_rhs(x: Any, u: Any, a_lead: Any, p: ACCParams) -> Any:
    """COM error dynamics d[e, e_v, a]/dt (docs/formulation.md section 1).

    Args:
        x: state [e [m], e_v [m/s], a [m/s^2]].
        u: commanded acceleration [m/s^2].
        a_lead: lead acceleration a_{i-1} [m/s^2] (0 in the COM).
        p: problem parameters.
    """
    e_v, a = x[1], x[2]
    return _vec([e_v - p.t_g * a, a_lead - a, accel_rate(a, u, p)])


def ego_rhs(x: Any, u: Any, p: ACCParams) -> Any:
    """COM ego motion d[s, v, a]/dt: position [m], speed [m/s], acceleration [m/s^2]."""
    v, a = x[1], x[2]
    return _vec([v, a, accel_rate(a, u, p)])


def rk4(f: Callable[[Any, Any], Any], x: Any, u: Any, h: float) -> Any:
    """One classical Runge-Kutta step of length ``h`` [s] with ``u`` held constant (ZOH)."""
    k1 = f(x, u)
    k2 = f(x + (h / 2) * k1, u)
    k3 = f(x + (h / 2) * k2, u)
    k4 = f(x + h * k3, u)
    return x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)


def com_step(x: Any, u: Any, p: ACCParams, a_lead: Any = 0.0, h: float | None = None) -> Any:
    """Advance the COM error state one step (default ``p.dt``): RK4, ZOH on u and a_lead."""
    return rk4(lambda xx, uu: com_rhs(xx, uu, a_lead, p), x, u, p.dt if h is None else h)


def ego_step(x: Any, u: Any, p: ACCParams, h: float | None = None) -> Any:
    """Advance the COM ego motion [s, v, a] by one step (default ``p.dt``) with RK4 and ZOH."""
    return rk4(lambda xx, uu: ego_rhs(xx, uu, p), x, u, p.dt if h is None else h)


_DELAY_ROUND = 1e-9  # [steps]: a delay within this of a multiple of dt is that multiple


def delay_split(delay: float, dt: float) -> tuple[int, float]:
    """A transport delay as ``(m, r)``: ``delay = m dt + r`` with 0 <= r < dt [s].

    docs/formulation.md section "Actuation delay": the input applied over step k is the
    command of step k - m, preceded, when r > 0, by the command of step k - m - 1 for the
    first r seconds of the step. One rounding rule for the plant and the controllers' models.
    """
    m = math.floor(delay / dt + _DELAY_ROUND)
    rest = delay - m * dt
    return m, (0.0 if rest < _DELAY_ROUND else rest)


class AffineMap(NamedTuple):
    """A step ``x -> A x + B u`` as nested tuples of floats (rows of A, and B)."""

    a: tuple[tuple[float, ...], ...]
    b: tuple[float, ...]


def affine_map(step: Callable[[np.ndarray, float], np.ndarray], n: int) -> AffineMap:
    """The matrices of a step function that is affine in state and input.

    For the COM, RK4 with zero-order hold of a linear ODE is itself linear:
    ``step(x, u) = A x + B u`` (plus ``step(0, 0)``, zero here). ``A``'s columns are the steps of
    the unit states and ``B`` the step of a unit input, so the matrices come from the one text of
    the model; they are returned as nested tuples of floats for the scalar fast path
    (:func:`affine_step`).
    """
    eye = np.eye(n)
    a = np.column_stack([step(eye[i], 0.0) for i in range(n)])
    b = step(np.zeros(n), 1.0)
    return AffineMap(tuple(tuple(float(v) for v in row) for row in a), tuple(float(v) for v in b))


def affine_step(
    m: AffineMap, x: tuple[float, float, float], u: float
) -> tuple[float, float, float]:
    """``A x + B u`` for a 3-state system, in plain floats (no per-step numpy overhead)."""
    a, b = m
    x0, x1, x2 = x
    return (
        a[0][0] * x0 + a[0][1] * x1 + a[0][2] * x2 + b[0] * u,
        a[1][0] * x0 + a[1][1] * x1 + a[1][2] * x2 + b[1] * u,
        a[2][0] * x0 + a[2][1] * x1 + a[2][2] * x2 + b[2] * u,
    )


def cost_terms(e: Any, u: Any, a: Any, p: ACCParams) -> tuple[Any, Any, Any]:
    """The three weighted stage-cost terms (gap error, input, jerk), each in [0, 1/3] by default.

    docs/formulation.md section 2: c = alpha sqrt((e/e_nmax)^2 + eps) + beta sqrt((u/u_min)^2 + eps)
    + gamma sqrt((j / ((u_max - u_min)/dt))^2 + eps), with j = (u - a) / tau.
    """
    j = accel_rate(a, u, p)
    c_e = p.alpha * _sqrt((e / p.e_nmax) ** 2 + p.eps)
    c_u = p.beta * _sqrt((u / p.u_min) ** 2 + p.eps)
    c_j = p.gamma * _sqrt((j / p.j_max) ** 2 + p.eps)
    return c_e, c_u, c_j


def stage_cost(x: Any, u: Any, p: ACCParams) -> Any:
    """Stage cost c(x, u) of docs/formulation.md section 2 for state [e, e_v, a] and input u."""
    c_e, c_u, c_j = cost_terms(x[0], u, x[2], p)
    return c_e + c_u + c_j


def gap_error(gap: Any, v_ego: Any, p: ACCParams) -> Any:
    """Gap-keeping error e = gap - (d_0 + t_g v_i) [m].

    ``gap`` is the bumper-to-bumper distance l_{i-1} - l_i - b_{i-1} [m] (docs/formulation.md
    section 1).
    """
    return gap - (p.d0 + p.t_g * v_ego)
