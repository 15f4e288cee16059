"""Direct single shooting of the COM problem (docs/formulation.md section 3), with two solvers.

Both minimise the same NLP, sum_{k<n} c(x_k, u_k) with x_{k+1} the RK4/ZOH COM step from the
shared model and u_k in [u_min, u_max], no discounting:

- :class:`IpoptShooting`: the NLP built symbolically in CasADi by rolling the model forward, solved
  by IPOPT through ``nlpsol`` (the paper's method; also the reference for the fast solver).
- :class:`NewtonShooting`: the same problem solved by the tailored primal-dual projected Newton
  of :mod:`sumo_acc.controllers._condensed` (docs/mpc.md), computed on the dense condensed
  matrices or by a Riccati recursion in state space (:mod:`sumo_acc.controllers._newton`).

Shared by the receding-horizon MPC and the whole-episode IPO benchmark.
"""

from __future__ import annotations

import functools
import sys
import time
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from sumo_acc.controllers._condensed import CondensedProblem, buffer_length
from sumo_acc.controllers._newton import CONDENSED, NewtonSolver
from sumo_acc.model import com_step, delay_split, stage_cost
from sumo_acc.params import ACCParams

SOLVERS = ("newton", "ipopt")

# CPU time [s] the numpy Newton solves may take before the auto mode loads the compiled kernel:
# about what importing numba and loading the cached kernel cost (benchmarks/mpc_speed.py).
_AUTO_COMPILE_AFTER_S = 0.6

# Smoothing continuation for cold starts of the Newton solver (see NewtonShooting.solve).
_CONTINUATION_EPS = (1e-3, 1e-5, 1e-7)

_IPOPT_OPTS = {
    "print_time": False,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
}

# Warm starts from the shifted previous solution: start the barrier small and keep the
# bound multipliers, otherwise IPOPT pushes the guess back to the interior and loses the start.
_IPOPT_WARM_OPTS = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_bound_frac": 1e-6,
    "ipopt.warm_start_slack_bound_push": 1e-6,
    "ipopt.warm_start_slack_bound_frac": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
    "ipopt.mu_init": 1e-4,
}


class Solution(NamedTuple):
    """One solve of the shooting problem (a NamedTuple: the MPC builds two every step)."""

    u: np.ndarray  # input sequence [m/s^2], shape (n,)
    dual: np.ndarray  # solver-specific multipliers (IPOPT: bounds; Newton: cost-term duals)
    cost: float  # predicted cost of ``u``
    success: bool
    status: str
    iterations: int
    wall_s: float


def usable(sol: Solution) -> bool:
    """Whether a solve's plan may be applied: the solver succeeded and every input is finite."""
    return sol.success and bool(np.isfinite(sol.u).all())


def shift_plan(u: np.ndarray) -> np.ndarray:
    """Drop the applied input and repeat the last one: the receding-horizon warm start."""
    return np.concatenate([u[1:], u[-1:]])


def shooting_cost_expr(n: int, p: ACCParams, delay: float = 0.0) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Symbolic single-shooting cost sum_{k<n} c(x_k, u_k) with x_{k+1} = COM step (a_lead = 0).

    With an actuation ``delay`` [s] the parameter is the buffered state [x, w_1..w_L]
    (docs/mpc.md section "Actuation delay") and the model applies the buffered commands as the
    COM plant does, step by step from the model's RK4 text (not from the condensed matrices).
    """
    u = ca.SX.sym("u", n)
    if not delay:
        x0 = ca.SX.sym("x0", 3)
        x = x0
        cost: Any = 0
        for k in range(n):
            cost = cost + stage_cost(x, u[k], p)
            x = com_step(x, u[k], p)
        return u, x0, cost
    m, r = delay_split(delay, p.dt)
    x0 = ca.SX.sym("x0", 3 + buffer_length(delay, p.dt))
    x, w = x0[:3], [x0[3 + i] for i in range(x0.shape[0] - 3)]  # w[i]: sent i + 1 steps ago
    cost = 0
    for k in range(n):
        cost = cost + stage_cost(x, u[k], p)
        late = u[k] if m == 0 else w[m - 1]
        if r:
            x = com_step(x, w[m], p, h=r)
        x = com_step(x, late, p, h=p.dt - r)
        w = [u[k], *w[:-1]]
    return u, x0, cost


class IpoptShooting:
    """The n-step NLP as a CasADi ``nlpsol`` with IPOPT, built once and reused."""

    name = "ipopt"

    def __init__(
        self,
        n: int,
        params: ACCParams,
        warm: bool = True,
        tol: float = 1e-8,
        max_iter: int = 1000,
        delay: float = 0.0,
    ) -> None:
        self.n = n
        self.params = params
        self.warm = warm
        self.delay = float(delay)  # [s]: x0 is then the buffered state
        u, x0, cost = shooting_cost_expr(n, params, self.delay)
        opts: dict[str, Any] = dict(_IPOPT_OPTS)
        opts["ipopt.tol"] = tol
        opts["ipopt.max_iter"] = max_iter
        if warm:
            opts.update(_IPOPT_WARM_OPTS)
        self._solver = ca.nlpsol("acc_shooting", "ipopt", {"x": u, "p": x0, "f": cost}, opts)
        self._lbx = np.full(n, params.u_min)
        self._ubx = np.full(n, params.u_max)
        self._cost_fn = ca.Function("J", [u, x0], [cost])
        self._grad_fn = ca.Function("dJ", [u, x0], [ca.gradient(cost, u)])

    def solve(self, x0: np.ndarray, warm: Solution | None = None) -> Solution:
        """Solve from state ``x0``, warm-started from ``warm`` (a shifted previous solution)."""
        args = {"p": x0, "lbx": self._lbx, "ubx": self._ubx, "x0": np.zeros(self.n)}
        if warm is not None:
            args["x0"] = warm.u
            if self.warm and warm.dual.shape == (self.n,):  # Newton's duals mean nothing here
                args["lam_x0"] = warm.dual
        t0 = time.perf_counter()
        sol = self._solver(**args)
        wall = time.perf_counter() - t0
        stats = self._solver.stats()
        return Solution(
            u=np.asarray(sol["x"]).reshape(-1),
            dual=np.asarray(sol["lam_x"]).reshape(-1),
            cost=float(sol["f"]),
            success=bool(stats["success"]),
            status=str(stats["return_status"]),
            iterations=int(stats.get("iter_count", -1)),
            wall_s=wall,
        )

    def shifted(self, sol: Solution) -> Solution:
        """``sol`` moved one step on (plan, and bound multipliers if they are IPOPT's)."""
        dual = shift_plan(sol.dual) if sol.dual.shape == (self.n,) else np.zeros(0)
        return Solution(
            shift_plan(sol.u), dual, sol.cost, sol.success, sol.status, sol.iterations, sol.wall_s
        )

    def cost(self, u: np.ndarray, x0: np.ndarray) -> float:
        """Predicted cost of input sequence ``u`` from ``x0`` (symbolic model)."""
        return float(self._cost_fn(u, x0))

    def gradient(self, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
        """Gradient of the predicted cost with respect to ``u`` (symbolic model)."""
        return np.asarray(self._grad_fn(u, x0)).reshape(-1)


def _kernel_loaded(method: str) -> bool:
    """Whether this process has ``method``'s compiled kernel loaded already.

    That is: numba imported and the kernel compiled or read from its cache, so that moving to
    it costs nothing more.
    """
    kernels = sys.modules.get("sumo_acc.controllers._newton_kernels")
    kernel = getattr(kernels, f"{method}_solve", None)
    return bool(getattr(kernel, "signatures", ()))


class NewtonShooting:
    """The n-step problem solved by primal-dual projected Newton (docs/mpc.md).

    ``method``: ``"riccati"`` (state space, O(n) per iteration) or ``"dense"`` (the condensed
    Hessian, O(n^3)); ``compiled``: numba kernels (True) or plain Python (False; for
    ``"dense"`` the original numpy code), or None, "auto" (docs/mpc.md section "Choosing a
    method"): the Riccati method compiled; the dense method starts as numpy and moves to its
    compiled port, whose iterates are bitwise the same, in :meth:`compile_if_worthwhile` once
    it has spent as long solving as loading numba costs. See :mod:`sumo_acc.controllers._newton`.
    """

    name = "newton"

    def __init__(
        self,
        n: int,
        params: ACCParams,
        tol: float = 1e-9,
        max_iter: int = 500,
        method: str = "riccati",
        compiled: bool | None = True,
        delay: float = 0.0,
    ) -> None:
        self.n = n
        self.params = params
        self.tol = tol
        self.max_iter = max_iter
        self.method = method
        self.delay = float(delay)  # [s]: x0 is then the buffered state (docs/mpc.md)
        self.auto = compiled is None
        self.compiled = method != "dense" if compiled is None else compiled
        self.newton = NewtonSolver(n, params, method, self.compiled, self.delay)
        self._solving_s = 0.0  # time spent in uncompiled solves (auto mode)
        self._shift_u = np.minimum(np.arange(1, n + 1), n - 1)
        self._shift_y = np.concatenate([self._shift_u + i * n for i in range(3)])
        if self.auto and not self.compiled and _kernel_loaded(method):
            self._switch()  # nothing left to pay for: compiled from the first solve

    def compile_if_worthwhile(self) -> bool:
        """In auto mode, switch to the compiled dense kernel once it pays; True if compiled.

        Rent-or-buy: loading numba and the kernel costs about _AUTO_COMPILE_AFTER_S of CPU
        time, so the switch comes once the numpy solves have taken that long (a one-off episode
        never pays it; a batch worker does, early), or at once if this process has the kernel
        loaded already (a batch worker's warm-up, sumo_acc.batch._warm). The switch is made only
        if the compiled kernel repeats a numpy solve bitwise, so results never depend on when
        it happened.
        """
        if self.compiled or not self.auto or self._solving_s < _AUTO_COMPILE_AFTER_S:
            return self.compiled
        return self._switch()

    def _switch(self) -> bool:
        """Move to the compiled kernel if it repeats a numpy solve bitwise; True if compiled."""
        fast = NewtonSolver(self.n, self.params, self.method, compiled=True, delay=self.delay)
        x0 = np.zeros(fast.nx)
        x0[:2] = 5.0  # any state: a cold solve runs many iterations
        a = self.newton.solve(x0, tol=self.tol, max_iter=self.max_iter)
        b = fast.solve(x0, tol=self.tol, max_iter=self.max_iter)
        if a[2] == b[2] and np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]):
            self.newton, self.compiled = fast, True
        else:
            self.auto = False  # this machine's BLAS builds differ: stay with numpy
        return self.compiled

    @functools.cached_property
    def problem(self) -> CondensedProblem:
        """The condensed matrices (cost, gradient and prediction; built on first use)."""
        return CondensedProblem(self.n, self.params, self.delay)

    def solve(
        self, x0: np.ndarray, warm: Solution | None = None, offset: np.ndarray | None = None
    ) -> Solution:
        """Solve from state ``x0``, warm-started from ``warm`` (a shifted previous solution).

        ``offset``: a known disturbance's term in the cost terms (CondensedProblem.solve).
        Without a warm start the smoothing eps is first taken large and lowered in stages
        (each stage warm-starting the next) down to the problem's own eps: the same final
        problem, reached in about a third of the Newton iterations of a direct cold start.
        """
        t0 = time.perf_counter()
        u0 = None if warm is None else warm.u
        y0 = None if warm is None or warm.dual.shape != (3 * self.n,) else warm.dual
        iterations = 0
        if warm is None:
            for eps in _CONTINUATION_EPS:
                if eps <= self.params.eps:
                    break
                u0, y0, info = self.newton.solve(x0, u0, y0, 1e-6, self.max_iter, eps, offset)
                iterations += info.iterations
        u, y, info = self.newton.solve(x0, u0, y0, self.tol, self.max_iter, offset=offset)
        wall = time.perf_counter() - t0
        if not self.compiled:
            self._solving_s += wall
        return Solution(
            u, y, info.cost, info.success, info.status, iterations + info.iterations, wall
        )

    def step(
        self, x0: np.ndarray, warm: Solution | None, offset: np.ndarray | None = None
    ) -> tuple[Solution, Solution | None]:
        """:meth:`solve`, and :meth:`shifted` of its result if usable: the MPC's control step.

        Returns the solution and the next step's warm start (None if the solve failed or its
        plan is not finite, :func:`usable`). A warm-started solve of the compiled dense method
        does both in one kernel call (NewtonSolver.step: the same iterations, so the same
        results; docs/mpc.md section "Implementations"); the others call the two methods.
        """
        if warm is None or not self.compiled or self.method not in CONDENSED:
            sol = self.solve(x0, warm, offset)
            return sol, self.shifted(sol) if usable(sol) else None
        t0 = time.perf_counter()
        y0 = warm.dual if warm.dual.shape == (3 * self.n,) else None
        u, y, info, u_next, y_next, finite = self.newton.step(
            x0, warm.u, y0, self.tol, self.max_iter, offset
        )
        wall = time.perf_counter() - t0
        sol = Solution(u, y, info.cost, info.success, info.status, info.iterations, wall)
        if not (info.success and finite):
            return sol, None
        return sol, Solution(
            u_next, y_next, info.cost, info.success, info.status, info.iterations, wall
        )

    def shifted(self, sol: Solution) -> Solution:
        """``sol`` moved one step on (plan, and each block of cost-term duals if they are ours)."""
        # One gather per array (what shift_plan does, blockwise): the MPC calls this every step.
        y = sol.dual[self._shift_y] if sol.dual.shape == (3 * self.n,) else np.zeros(0)
        return Solution(
            sol.u[self._shift_u], y, sol.cost, sol.success, sol.status, sol.iterations, sol.wall_s
        )

    def cost(self, u: np.ndarray, x0: np.ndarray) -> float:
        """Predicted cost of input sequence ``u`` from ``x0``."""
        return self.problem.cost(u, np.asarray(x0, dtype=float))

    def gradient(self, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
        """Gradient of the predicted cost with respect to ``u``."""
        return self.problem.gradient(u, np.asarray(x0, dtype=float))
