"""The CACC-MPC controller (its config and the design: :mod:`sumo_acc.controllers.cacc_mpc`).

The prediction of the condensed problem (:class:`~sumo_acc.controllers._condensed.
CondensedProblem`) is x_k = Phi_k x_0 + G_k U; with a known lead acceleration sequence W it
gains H_k W, and only the gap-error rows of the cost see it. Writing the cost's offset as
[C, D] [x_0; W] keeps the solver unchanged: W enters as extra entries of the initial state.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sumo_acc.controllers._condensed import CondensedProblem
from sumo_acc.controllers._shooting import _CONTINUATION_EPS
from sumo_acc.controllers.cacc_linear import fresh
from sumo_acc.controllers.cacc_mpc import CACCMPCConfig
from sumo_acc.model import affine_map, com_step, ego_step
from sumo_acc.observation import EMPTY, Observation, V2VMessage
from sumo_acc.params import ACCParams

_TOL = 1e-7  # KKT residual, as the paper MPC's Newton solver (controllers/mpc.py)
_MAX_ITER = 500


def lead_response(params: ACCParams, n: int) -> np.ndarray:
    """H (n, n): the gap error e_k's response to the lead's acceleration held over step j [m]."""
    a, b = (np.array(m) for m in affine_map(lambda x, w: com_step(x, 0.0, params, a_lead=w), 3))
    h = np.zeros((n, n))
    g = np.zeros((3, n))  # column j: x_k's response to a unit lead acceleration over step j
    for k in range(1, n):
        g = a @ g
        g[:, k - 1] = b
        h[k] = g[0]
    return h


class CACCMPC:
    """The CACC-MPC of :class:`CACCMPCConfig` (docs/platoons.md section 6.2)."""

    name = "mpc-cacc"

    def __init__(self, params: ACCParams | None = None, config: CACCMPCConfig | None = None):
        self.params = p = params or ACCParams()
        self.config = config or CACCMPCConfig()
        self.n = n = p.steps(self.config.horizon, "CACC-MPC horizon")
        self.problem = prob = CondensedProblem(n, p)
        d = np.vstack([lead_response(p, n) / p.e_nmax, np.zeros((2 * n, n))])
        prob.C = np.hstack([prob.C, d])  # the offset [C, D] [x_0; W] (module docstring)
        # the predecessor's mean acceleration over a step from (a, u): its speed change / dt
        ab, bb = affine_map(lambda x, u: ego_step(x, u, p), 3)
        self._mean = (ab[1][2] / p.dt, bb[1] / p.dt)
        self._next = (ab[2][2], bb[2])  # its acceleration one step later
        self._hold = round(self.config.hold / p.dt)
        self._trust = min(n, round(self.config.plan_trust / p.dt))
        self.reset()

    def reset(self) -> None:
        """Drop the plan and the counters."""
        self._u: np.ndarray | None = None
        self.last_u = EMPTY
        self.solves = self.failures = self.fallback_steps = self.iterations_total = 0
        self.last_preview = np.zeros(self.n)

    def preview(self, msg: V2VMessage | None, t: float) -> np.ndarray:
        """The lead's accelerations over the next n steps [m/s^2] from the message (or zeros).

        A plan is followed for ``plan_trust`` seconds from now, then zeros (docs/platoons.md
        section 6.2, "Plan trust").
        """
        out = np.zeros(self.n)
        if not fresh(msg, t, self.config.max_age):
            self.fallback_steps += 1
            return out
        assert msg is not None
        age = max(0, round((t - msg.t) / self.params.dt))
        if msg.plan.size == 0:
            out[: max(0, self._hold - age)] = msg.a
            return out
        (ca, cu), (na, nu) = self._mean, self._next
        a, mean = msg.a, np.empty(msg.plan.size)
        for j, u in enumerate(msg.plan.tolist()):
            mean[j] = ca * a + cu * u
            a = na * a + nu * u
        part = mean[age : age + self._trust]
        out[: part.size] = part
        return out

    def act(self, obs: Observation) -> float:
        """Solve the horizon problem with the lead's preview; return the first input [m/s^2]."""
        w = self.preview(obs.v2v, obs.t)
        self.last_preview = w
        x0 = np.concatenate([np.asarray(obs.state, dtype=float), w])
        prob, u0 = self.problem, self._u
        y0 = None
        if u0 is None:  # cold: lower the smoothing in stages, as the paper MPC's solver does
            for eps in _CONTINUATION_EPS:
                if eps <= self.params.eps:
                    break
                u0, y0, _ = prob.solve(x0, u0, y0, 1e-6, _MAX_ITER, eps=eps)
        u, _, info = prob.solve(x0, u0, y0, _TOL, _MAX_ITER)
        self.solves += 1
        self.iterations_total += info.iterations
        if info.success and bool(np.isfinite(u).all()):
            self.last_u = u.copy()
            self._u = np.append(u[1:], u[-1])
            return float(u[0])
        self.failures += 1
        if self._u is None:
            return 0.0
        head, self._u = float(self._u[0]), np.append(self._u[1:], self._u[-1])
        return head

    def planned_inputs(self) -> np.ndarray:
        """The commands of the last solve from its step on [m/s^2] (sent over V2V)."""
        return self.last_u.copy()

    def diagnostics(self) -> dict[str, Any]:
        """Solves, failures (shifted plan applied), steps without a fresh message, iterations."""
        return {
            "solves": self.solves,
            "solver_failures": self.failures,
            "fallback_steps": self.fallback_steps,
            "mean_iterations": self.iterations_total / self.solves if self.solves else math.nan,
        }
