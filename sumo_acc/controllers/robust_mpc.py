"""Scenario MPC over sampled lead accelerations (docs/mpc.md section "Robust MPC").

Each step draws K lead-acceleration paths over the horizon from the Ornstein-Uhlenbeck model
the controller assumes (:mod:`sumo_acc.disturbance`), all starting at the measured lead
acceleration, and minimises the mean of the K predicted costs over K input sequences that share
their first input (the one applied: non-anticipative at the first stage, each scenario's later
inputs its own recourse). The stacked problem is the condensed problem of
:mod:`sumo_acc.controllers._condensed` repeated K times with each scenario's disturbance
offset, solved by the same primal-dual projected Newton iteration; only the Newton system
differs, assembled from the K scenarios' Hessians on the shared first input.
"""

from __future__ import annotations

import functools
import time
from typing import Any

import numpy as np
from scipy.linalg import lapack

from sumo_acc.controllers._condensed import CondensedProblem
from sumo_acc.controllers.robust_mpc_config import ScenarioMPCConfig
from sumo_acc.disturbance import OUConfig, ou_from_noise
from sumo_acc.observation import EMPTY, Observation
from sumo_acc.params import ACCParams

_CONTINUATION_EPS = (1e-3, 1e-5)  # cold-start smoothing stages, as the nominal MPC's


class _Stacked:
    """The stacked cost-term matrix z = M_K V as products with the nominal M, scenario by scenario.

    Rows are scenario-major (scenario s's 3n terms together); the stacked matrix itself,
    K times the nominal's with K - 1 zero blocks per row, is never formed.
    """

    def __init__(self, m: np.ndarray, index: np.ndarray, size: int, adjoint: bool = False):
        self.m, self.index, self.size, self.adjoint = m, index, size, adjoint
        self.shape = (m.shape[0] * len(index), size)[:: -1 if adjoint else 1]

    @property
    def T(self) -> _Stacked:  # noqa: N802 (numpy's name)
        """The adjoint, V's gradient from the stacked terms' (scattered onto the shared u_0)."""
        return _Stacked(self.m, self.index, self.size, not self.adjoint)

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        k = len(self.index)
        if not self.adjoint:
            return (x[self.index] @ self.m.T).reshape(-1)
        per = x.reshape(k, -1) @ self.m  # (K, n): each scenario's input gradient
        out = np.empty(self.size)
        out[0] = per[:, 0].sum()
        out[1:] = per[:, 1:].reshape(-1)
        return out


class ScenarioProblem(CondensedProblem):
    """K copies of the n-step problem sharing the first input; variables V of size 1 + K(n-1).

    V = [u_0, U^1_{1..n-1}, ..., U^K_{1..n-1}]; scenario s's inputs are U^s = P_s V and its
    cost terms z_s = M P_s V + C x0 + E W_s, weighted 1/K (the mean cost). ``solve`` is the
    nominal iteration on the stacked problem, with ``offset`` = the stacked E W_s; its Newton
    system has an arrow structure (scenarios coupled only through u_0), solved by one
    Cholesky per scenario and a Schur complement on u_0.
    """

    def __init__(self, n: int, params: ACCParams, k: int) -> None:
        super().__init__(n, params)
        self.k = k
        self.n_nominal = n
        self.index = np.array(  # index[s, j]: position in V of scenario s's input j
            [np.r_[0, 1 + s * (n - 1) + np.arange(n - 1)] for s in range(k)], dtype=np.intp
        )
        size = 1 + k * (n - 1)
        self._lead_rows = self.lead_matrix  # the nominal's, before M is replaced
        self.M = _Stacked(self.M, self.index, size)  # type: ignore[assignment]
        self.C = np.vstack([self.C] * k)
        self.w = np.tile(self.w, k) / k
        self.n = size
        self.lb = np.full(size, params.u_min)
        self.ub = np.full(size, params.u_max)

    def offset(self, lead: np.ndarray) -> np.ndarray:
        """The stacked cost-term offsets of the scenarios' lead accelerations (K, n) [m/s^2]."""
        return (lead @ self._lead_rows.T).reshape(-1)

    def _hessians(self, dmat: np.ndarray) -> np.ndarray:
        """Each scenario's n x n Hessian M^T diag(dmat_s) M, shape (K, n, n)."""
        n = self.n_nominal
        ds = dmat.reshape(self.k, 3 * n)
        b = self._m_dense[None, :, :] * np.sqrt(ds[:, self._dense_rows])[:, :, None]
        h = b.transpose(0, 2, 1) @ b
        i = np.arange(n)
        h[:, i, i] += ds[:, n : 2 * n] * self._u_scale2
        return h

    def _newton_direction(self, dmat: np.ndarray, free: np.ndarray, grad: np.ndarray) -> np.ndarray:
        """Solve (M_F^T diag(dmat) M_F) d = -grad_F on the arrow structure; d on F's entries."""
        h = self._hessians(dmat)
        ridge = 1e-12 + 1e-12 * float(max(h[:, 0, 0].sum(), h.diagonal(axis1=1, axis2=2).max()))
        shared = bool(free[0])
        d = np.zeros(self.n)
        h00, g0 = float(h[:, 0, 0].sum()) + ridge, float(grad[0])
        num, den = -g0, h00
        parts = []
        for s in range(self.k):
            idx = self.index[s, 1:]
            f = free[idx]
            hs = h[s, 1:, 1:][np.ix_(f, f)]
            hs.reshape(-1)[:: hs.shape[0] + 1] += ridge
            rhs = np.column_stack([-grad[idx][f], h[s, 1:, 0][f]])
            chol, info = lapack.dpotrf(hs, lower=False, overwrite_a=True, clean=False)
            if info != 0:
                return -grad[free]
            sol, info = lapack.dpotrs(chol, rhs, lower=False)
            if info != 0:
                return -grad[free]
            parts.append((idx[f], sol))
            num -= float(h[s, 1:, 0][f] @ sol[:, 0])
            den -= float(h[s, 1:, 0][f] @ sol[:, 1])
        d0 = num / den if shared and den > 0 else 0.0
        d[0] = d0
        for pos, sol in parts:  # ds = D^-1 (-g_s - b_s d0)
            d[pos] = sol[:, 0] - sol[:, 1] * d0
        return d[free]


class ScenarioMPC:
    """Receding-horizon scenario MPC (docs/mpc.md section "Robust MPC").

    The scenarios are drawn from a generator seeded by ``config.scenario_seed`` at every
    :meth:`reset`, so an episode is reproducible. With K = 1 and a zero lead std it is the
    nominal MPC with the lead acceleration previewed as decaying over ``lead_tau``.
    """

    name = "scenario-mpc"

    def __init__(self, params: ACCParams | None = None, config: ScenarioMPCConfig | None = None):
        self.params = p = params or ACCParams()
        self.config = c = config or ScenarioMPCConfig()
        self.n = p.steps(c.horizon, "scenario MPC horizon")
        self.k = c.n_scenarios
        self.ou = OUConfig(c.lead_std, c.lead_tau)
        self.tol = 1e-7  # the nominal MPC's KKT residual
        self.reset()

    @functools.cached_property
    def problem(self) -> ScenarioProblem:
        """The stacked condensed problem (built on first use)."""
        return ScenarioProblem(self.n, self.params, self.k)

    def reset(self) -> None:
        """Restart the scenario draws and drop the warm start and the counters."""
        self.rng = np.random.default_rng(self.config.scenario_seed)
        self._xi = np.zeros((self.k, 0))  # the innovations drawn so far, by episode step
        self._warm: np.ndarray | None = None
        self._warm_y: np.ndarray | None = None  # the cost-term duals, shifted
        self.solves = 0
        self.unconverged = 0
        self.iterations_total = 0
        self.solve_s = 0.0
        self.lead = np.zeros((self.k, self.n))  # the last solve's scenarios [m/s^2]
        self.v = np.zeros(0)  # the last solve's stacked inputs [m/s^2]

    def scenarios(self, a_lead: float, step: int) -> np.ndarray:
        """K lead-acceleration paths over the horizon from ``a_lead`` now, shape (K, n).

        Scenario s at episode step t is driven by the innovations xi_s[t .. t + n - 2], one
        sequence per scenario drawn along the episode (common random numbers): consecutive
        problems share all but one innovation, so the shifted plan warm-starts the next solve
        as it does in the nominal MPC. Each step's K paths are still independent OU paths.
        """
        need = step + self.n - 1
        if self._xi.shape[1] < need:
            more = self.rng.standard_normal((self.k, max(need - self._xi.shape[1], 256)))
            self._xi = np.concatenate([self._xi, more], axis=1)
        xi = self._xi[:, step:need]
        return ou_from_noise(self.ou, self.params.dt, np.full(self.k, a_lead), xi)

    def _shifted(self, v: np.ndarray) -> np.ndarray:
        """Each scenario's plan one step on; the shared head is their mean next input."""
        u = v[self.problem.index]  # (K, n)
        nxt = np.concatenate([u[:, 2:], u[:, -1:]], axis=1).reshape(-1)
        return np.concatenate([[float(u[:, 1].mean())], nxt])

    @functools.cached_property
    def _shift_y(self) -> np.ndarray:
        """The gather that moves every block of n cost-term duals one step on."""
        n = self.n
        one = np.minimum(np.arange(1, n + 1), n - 1)
        return np.concatenate([one + i * n for i in range(3 * self.k)])

    def act(self, obs: Observation) -> float:
        """Solve the scenario problem from the measured state; return the shared first input."""
        t0 = time.perf_counter()
        a = float(obs.a_lead) if np.isfinite(obs.a_lead) else 0.0
        self.lead = self.scenarios(a, self.solves)
        pr = self.problem
        x0 = np.asarray(obs.state, dtype=float)
        off = pr.offset(self.lead)
        u0, y0, its = self._warm, self._warm_y, 0
        if u0 is None:
            for eps in _CONTINUATION_EPS:
                u0, y0, info = pr.solve(x0, u0, y0, 1e-6, 500, eps, off)
                its += info.iterations
        v, y, info = pr.solve(x0, u0, y0, self.tol, 500, None, off)
        self.solves += 1
        self.unconverged += not info.success
        self.iterations_total += its + info.iterations
        self.v = v
        self._warm = self._shifted(v)
        self._warm_y = y[self._shift_y]
        self.solve_s = time.perf_counter() - t0
        return float(v[0])

    def scenario_inputs(self) -> np.ndarray:
        """The last solve's input sequence per scenario, shape (K, n) [m/s^2]."""
        return self.v[self.problem.index] if self.v.size else np.zeros((self.k, 0))

    def planned_inputs(self) -> np.ndarray:
        """The mean planned commands over the scenarios [m/s^2] (V2V, docs/observation.md 3)."""
        return self.scenario_inputs().mean(axis=0) if self.v.size else EMPTY

    def diagnostics(self) -> dict[str, Any]:
        """Solves, solves that stopped short of the tolerance, iterations, last solve time."""
        return {
            "solves": self.solves,
            "solver_failures": self.unconverged,
            "mean_iterations": self.iterations_total / self.solves if self.solves else 0.0,
            "last_solve_s": self.solve_s,
            "n_scenarios": self.k,
        }
