"""MPC and IPO with the safety gap as a hard constraint (docs/safety.md section 4).

The constraint g_k >= d_min + t_min v_k holds at every predicted step k = 1..n against a stated
lead model. On the COM it is affine in the inputs: with the nominal prediction (a lead at
constant speed) e_k, e_v,k and the lead's deviation ds_k from constant speed,

    g_k = e_k + d0 + t_g v_k + ds_k,    v_k = v_0 + e_v,0 - e_v,k,

so the margin m_k = g_k - d_min - t_min v_k = H U + P xi_0 + c with H, P from the condensed
matrices (any delay buffer included). Every entry of H is <= 0 (braking earlier never shrinks a
later gap nor raises a later speed), so U = u_min everywhere maximises every margin at once: the
hard problem is feasible exactly when that plan satisfies it, which is checked before each
solve. Feasible: the hard problem is solved (no slack exists). Infeasible: each margin gets a
slack s_k >= 0 with the exact L1 penalty rho sum s_k; the step is counted.

The cost is the nominal MPC's. When the nominal plan already satisfies the constraint it is the
constrained optimum too (the problem is convex), so it is applied as it is; only otherwise is
the constrained problem solved: by the tailored interior point of
:mod:`sumo_acc.controllers._qp` (default), or by IPOPT through CasADi, which is also the
fallback when the tailored solver fails (counted) and the solver of the constrained IPO.
"""

from __future__ import annotations

import functools
import math
import time
from typing import Any

import casadi as ca
import numpy as np

from sumo_acc.controllers._condensed import CondensedProblem
from sumo_acc.controllers._qp import GapQP
from sumo_acc.controllers._shooting import Solution
from sumo_acc.controllers.mpc import MPC
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams
from sumo_acc.safety import (
    LEAD_MODELS,
    SafetyParams,
    braking_profile,
    lead_model_accel,
    lead_offsets,
)

# A margin this far below zero [m] still counts as met: IPOPT's constraint tolerance.
MARGIN_TOL = 1e-6
# Exact-penalty weight [1/m]: far above any multiplier of the hard problem (a stage costs <= 1).
RHO = 1e4
QP_SOLVERS = ("interior-point", "ipopt")  # the constrained steps' solver (docs/safety.md 4)


class GapConstraint:
    """The safety margins m_k [m], k = 1..n, as an affine function of the n inputs."""

    def __init__(self, n: int, params: ACCParams, delay: float, sp: SafetyParams) -> None:
        cond = CondensedProblem(n + 1, params, delay)
        kappa = params.t_g - sp.t_min
        self.kappa = kappa
        self.const = params.d0 - sp.d_min
        self.H = cond.g[1:, 0, :n] - kappa * cond.g[1:, 1, :n]
        self.P = cond.phi[1:, 0, :] - kappa * cond.phi[1:, 1, :]
        self.monotone = bool((self.H <= 1e-12).all())
        self.lb = np.full(n, params.u_min)

    def offset(self, xi0: np.ndarray, v_ego: float, ds: np.ndarray) -> np.ndarray:
        """The offset P xi_0 + kappa (v_0 + e_v,0) + d0 - d_min + ds of m = H U + offset [m]."""
        return self.P @ xi0 + self.kappa * (v_ego + xi0[1]) + self.const + ds

    def margins(self, u: np.ndarray, c: np.ndarray) -> np.ndarray:
        """m_k [m] of input sequence ``u``."""
        return self.H @ u + c

    def feasible(self, c: np.ndarray) -> bool:
        """Whether some admissible plan meets every margin (the all-brake plan is the best)."""
        if not self.monotone:  # never on the COM (tests); then only the solver can tell
            return True
        return bool(self.margins(self.lb, c).min() >= -MARGIN_TOL)


class ConstrainedShooting:
    """min cost(U) [+ rho sum s] s.t. H U + s + c >= 0, u_min <= U <= u_max, s >= 0 (IPOPT).

    ``d`` adds a known offset [m] to the predicted gap errors of the cost (the IPO's known
    lead); the MPC passes zeros. Hard mode fixes s = 0.
    """

    def __init__(self, n: int, params: ACCParams, delay: float, gap: GapConstraint) -> None:
        self.n = n
        cond = CondensedProblem(n, params, delay)
        nx = cond.nx
        # The cost terms z = M U + C xi_0 + shift are variables of their own, tied by linear
        # equalities: the cost is then separable and its Hessian diagonal, which IPOPT's sparse
        # factorisation handles in a fraction of the dense condensed Hessian's time.
        u, s, z = ca.SX.sym("u", n), ca.SX.sym("s", n), ca.SX.sym("z", 3 * n)
        par = ca.SX.sym("p", nx + 2 * n)
        x0, d, c = par[:nx], par[nx : nx + n], par[nx + n :]
        shift = ca.vertcat(d / params.e_nmax, ca.SX.zeros(2 * n))
        tie = z - (ca.mtimes(ca.DM(cond.M), u) + ca.mtimes(ca.DM(cond.C), x0) + shift)
        cost = ca.dot(ca.DM(cond.w), ca.sqrt(z * z + params.eps))
        g = ca.vertcat(ca.mtimes(ca.DM(gap.H), u) + s + c, tie)
        opts: dict[str, Any] = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes"}
        opts |= {"ipopt.tol": 1e-9, "ipopt.constr_viol_tol": 1e-8, "ipopt.max_iter": 500}
        nlp = {"x": ca.vertcat(u, s, z), "p": par, "f": cost + RHO * ca.sum1(s), "g": g}
        self._solver = ca.nlpsol("acc_safe", "ipopt", nlp, opts)
        self._cond = cond
        self._lo = np.full(n, params.u_min)
        self._hi = np.full(n, params.u_max)
        self._lbg = np.zeros(4 * n)
        self._ubg = np.concatenate([np.full(n, np.inf), np.zeros(3 * n)])

    def solve(
        self, xi0: np.ndarray, c: np.ndarray, hard: bool, warm: np.ndarray, d: np.ndarray
    ) -> tuple[Solution, np.ndarray]:
        """The constrained plan and its slacks [m] (zeros in hard mode)."""
        n = self.n
        s_hi = np.zeros(n) if hard else np.full(n, np.inf)
        par = np.concatenate([xi0, d, c])
        u0 = np.clip(warm, self._lo, self._hi)
        z0 = self._cond.M @ u0 + self._cond.C @ xi0
        z0[:n] += d / self._cond.params.e_nmax
        inf = np.full(3 * n, np.inf)
        solver = self._solver
        t0 = time.perf_counter()
        sol = solver(
            x0=np.concatenate([u0, np.zeros(n), z0]),
            p=par,
            lbx=np.concatenate([self._lo, np.zeros(n), -inf]),
            ubx=np.concatenate([self._hi, s_hi, inf]),
            lbg=self._lbg,
            ubg=self._ubg,
        )
        wall = time.perf_counter() - t0
        stats = solver.stats()
        x = np.asarray(sol["x"]).reshape(-1)
        ok = bool(stats["success"]) and bool(np.isfinite(x).all())
        u, slack = x[:n], np.maximum(x[n : 2 * n], 0.0)
        z = self._cond.M @ u + self._cond.C @ xi0
        z[:n] += d / self._cond.params.e_nmax
        cost = float(self._cond.w @ np.sqrt(z * z + self._cond.params.eps))
        status = str(stats["return_status"])
        return Solution(u, np.zeros(0), cost, ok, status, int(stats["iter_count"]), wall), slack


class SafetyCounters:
    """Per-episode counts of how the constraint was met (docs/safety.md section 4)."""

    def __init__(self) -> None:
        self.active_steps = 0  # the nominal plan broke the constraint; the hard problem solved
        self.infeasible_steps = 0  # no admissible plan met it: the slack problem solved
        self.slack_max = 0.0  # largest slack of an infeasible step [m]
        self.slack_sum = 0.0  # sum of the slacks of every infeasible step [m]
        self.qp_failures = 0  # the hard solve failed although feasible: the slack one was used
        self.qp_fallbacks = 0  # the interior point failed: IPOPT solved the step
        self.qp_iterations = 0  # interior-point (or IPOPT) iterations of the constrained steps
        self.qp_s_total = 0.0  # wall time of the constrained solves [s]

    def as_dict(self) -> dict[str, Any]:
        return {
            "constraint_active_steps": self.active_steps,
            "infeasible_steps": self.infeasible_steps,
            "slack_max": self.slack_max,
            "slack_sum": self.slack_sum,
            "constraint_solve_failures": self.qp_failures,
            "qp_fallbacks": self.qp_fallbacks,
            "qp_iterations": self.qp_iterations,
            "qp_s_total": self.qp_s_total,
        }


class SafeMPC(MPC):
    """The paper's MPC with the safety gap as a hard constraint along its whole prediction.

    ``lead_model`` (docs/safety.md section 4): ``"constant"`` (the lead keeps its speed),
    ``"braking"`` (it brakes at ``b_lead`` [m/s^2] to standstill from now on: the worst case,
    which makes the constraint hard against any lead decelerating no harder) or ``"measured"``
    (``obs.a_lead`` held, to standstill). The speeds come from the observation (``v_ego``,
    ``v_lead``). ``sp`` holds d_min and t_min. ``delay`` and ``tau`` as for :class:`MPC`.
    """

    name = "mpc-safe"

    def __init__(
        self,
        params: ACCParams | None = None,
        horizon: float = 5.0,
        lead_model: str = "braking",
        b_lead: float = 6.0,
        sp: SafetyParams | None = None,
        delay: float | None = None,
        tau: float | None = None,
        qp_solver: str = "interior-point",
    ) -> None:
        if qp_solver not in QP_SOLVERS:
            raise UserInputError(
                f"unknown qp_solver {qp_solver!r}; choose one of {', '.join(QP_SOLVERS)}"
            )
        if lead_model not in LEAD_MODELS:
            raise UserInputError(
                f"unknown lead model {lead_model!r}; choose one of {', '.join(LEAD_MODELS)}"
            )
        if not (math.isfinite(b_lead) and b_lead > 0):
            raise UserInputError(f"b_lead must be a positive number of m/s^2, got {b_lead!r}")
        super().__init__(params, horizon=horizon, delay=delay, tau=tau)
        self.lead_model = lead_model
        self.b_lead = float(b_lead)
        self.sp = sp or SafetyParams()
        self.qp_solver = qp_solver
        self.gap = GapConstraint(self.n, self.model, self.delay, self.sp)
        self.counters = SafetyCounters()

    @functools.cached_property
    def _qp(self) -> ConstrainedShooting:
        return ConstrainedShooting(self.n, self.model, self.delay, self.gap)

    @functools.cached_property
    def _ip(self) -> GapQP:
        return GapQP(self._condensed, self.gap.H, RHO)

    def _constrained(
        self, xi0: np.ndarray, c: np.ndarray, hard: bool, start: np.ndarray, y0: np.ndarray
    ) -> tuple[Solution, np.ndarray]:
        """The constrained plan and its slacks [m]: the interior point, IPOPT if it fails."""
        cnt = self.counters
        if self.qp_solver == "interior-point":
            r = self._ip.solve(xi0, c, hard, start, y0=y0)
            cnt.qp_iterations += r.iterations
            cnt.qp_s_total += r.wall_s
            if r.success:
                sol = Solution(r.u, r.y, r.cost, True, r.status, r.iterations, r.wall_s)
                return sol, r.slack
            cnt.qp_fallbacks += 1
        sol, slack = self._qp.solve(xi0, c, hard, start, np.zeros(self.n))
        cnt.qp_iterations += max(sol.iterations, 0)
        cnt.qp_s_total += sol.wall_s
        return sol, slack

    def reset(self) -> None:
        """Also clear the constraint's counters."""
        super().reset()
        self.counters = SafetyCounters()

    def margin_offset(self, obs: Observation, xi0: np.ndarray) -> np.ndarray:
        """The offset of the margins m = H U + offset under the lead model [m]."""
        if not (math.isfinite(obs.v_ego) and math.isfinite(obs.v_lead)):
            raise ValueError("mpc-safe needs the observation's v_ego and v_lead")
        p = self.model
        accel = lead_model_accel(self.lead_model, obs.v_lead, obs.a_lead, self.b_lead, p.dt, self.n)
        ds, _ = lead_offsets(obs.v_lead, accel, p.dt)
        return self.gap.offset(xi0, obs.v_ego, ds)

    def act(self, obs: Observation) -> float:
        """The nominal plan if it meets the constraint, else the constrained plan's first input."""
        xi0 = self._model_state(obs.state)
        c = self.margin_offset(obs, xi0)
        nominal = self._primary.solve(xi0, self._warm)
        self.solves += 1
        self.iterations_total += max(nominal.iterations, 0)
        ok = nominal.success and bool(np.isfinite(nominal.u).all())
        if ok and self.gap.margins(nominal.u, c).min() >= -MARGIN_TOL:
            return self._accept(nominal)
        hard = self.gap.feasible(c)
        start = nominal.u if ok else (self._warm.u if self._warm else self.gap.lb)
        y0 = nominal.dual if ok else np.zeros(0)
        sol, slack = self._constrained(xi0, c, hard, start, y0)
        cnt = self.counters
        if hard and not sol.success:  # a degenerate feasible set: let the slack decide
            cnt.qp_failures += 1
            sol, slack = self._constrained(xi0, c, False, start, y0)
        cnt.active_steps += 1
        if not hard:
            cnt.infeasible_steps += 1
            cnt.slack_max = max(cnt.slack_max, float(slack.max()))
            cnt.slack_sum += float(slack.sum())
        if sol.success:
            return self._accept(sol)
        self.failures += 1
        return self._accept(nominal) if ok else self._sending(float(self.gap.lb[0]))

    def _accept(self, sol: Solution) -> float:
        self.last = sol
        # the nominal MPC's own warm start (plan and cost-term duals): with the constraint
        # inactive every solve is then the nominal MPC's, to the bit
        self._warm = self._primary.shifted(sol)
        return self._sending(float(sol.u[0]))

    def diagnostics(self) -> dict[str, Any]:
        """The MPC's, plus the lead model and the constraint's counters."""
        out = super().diagnostics()
        out.update(lead_model=self.lead_model, b_lead=self.b_lead, qp_solver=self.qp_solver)
        out.update(self.counters.as_dict())
        return out


class SafeIPO:
    """The whole-episode optimum under the hard safety constraint, against the known lead.

    The lead's motion is known in advance: it cruises, and if ``lead_brake = (t_start [s],
    decel [m/s^2])`` is given, brakes at ``decel`` from ``t_start`` to standstill
    (:func:`sumo_acc.safety.braking_profile`, the profile the COM scenario's ``lead_brake``
    drives). The plan minimises the episode cost of docs/formulation.md section 2 with that
    lead in the prediction, subject to the constraint at every step; infeasible steps get the
    exact-penalty slack (counted). Solved once, by IPOPT, and replayed open loop.
    """

    name = "ipo-safe"

    def __init__(
        self,
        params: ACCParams | None = None,
        n_steps: int | None = None,
        lead_brake: tuple[float, float] | None = None,
        sp: SafetyParams | None = None,
    ) -> None:
        self.params = p = params or ACCParams()
        self.n = int(n_steps or p.n_steps)
        self.lead_brake = lead_brake
        self.sp = sp or SafetyParams()
        self.gap = GapConstraint(self.n, p, 0.0, self.sp)
        self._qp = ConstrainedShooting(self.n, p, 0.0, self.gap)
        self.reset()

    def reset(self) -> None:
        """Forget the plan."""
        self._plan = np.zeros(0)
        self._k = 0
        self.result: Solution | None = None
        self.counters = SafetyCounters()

    def lead_accel(self, v_lead: float) -> np.ndarray:
        """The known lead's per-step accelerations [m/s^2] from its initial speed [m/s]."""
        if self.lead_brake is None:
            return np.zeros(self.n)
        t_start, decel = self.lead_brake
        return np.array(braking_profile(v_lead, decel, t_start, self.params.dt, self.n))

    def plan(self, obs: Observation) -> Solution:
        """Solve the episode from the first observation (its state and speeds)."""
        if not (math.isfinite(obs.v_ego) and math.isfinite(obs.v_lead)):
            raise ValueError("ipo-safe needs the observation's v_ego and v_lead")
        x0 = np.asarray(obs.state, dtype=float)
        ds_all, _ = lead_offsets(obs.v_lead, self.lead_accel(obs.v_lead), self.params.dt)
        # The cost's gap errors are x_0..x_{n-1}: the lead's deviation before each step.
        d_cost = np.concatenate([[0.0], ds_all[:-1]])
        c = self.gap.offset(x0, obs.v_ego, ds_all)
        hard = self.gap.feasible(c)
        sol, slack = self._qp.solve(x0, c, hard, self.gap.lb, d_cost)
        if not hard:
            self.counters.infeasible_steps = int(np.count_nonzero(slack > MARGIN_TOL))
            self.counters.slack_max = float(slack.max())
            self.counters.slack_sum = float(slack.sum())
        return sol

    def act(self, obs: Observation) -> float:
        """The next input of the plan (solved at the first call) [m/s^2]."""
        if self._k >= self.n:
            raise RuntimeError(f"IPO plan covers {self.n} steps; step {self._k} was asked for")
        if self.result is None:
            self.result = self.plan(obs)
            self._plan = self.result.u
        u = float(self._plan[self._k])
        self._k += 1
        return u

    def diagnostics(self) -> dict[str, Any]:
        """Status of the one solve and the constraint's counters."""
        r = self.result
        out: dict[str, Any] = {"solver": "ipopt", "solves": int(r is not None)}
        out["solver_failures"] = 0 if r is None or r.success else 1
        if r is not None:
            out.update(last_status=r.status, last_solve_s=r.wall_s, predicted_cost=r.cost)
        out.update(self.counters.as_dict())
        return out


__all__ = ["QP_SOLVERS", "ConstrainedShooting", "GapConstraint", "SafeIPO", "SafeMPC"]
