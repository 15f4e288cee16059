"""Direct single shooting of the COM problem with IPOPT via CasADi (PAPER.md section 3).

Shared by the receding-horizon MPC and the whole-episode IPO benchmark: the same NLP, only the
horizon and how it is used differ.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from sumo_acc.model import com_step, stage_cost
from sumo_acc.params import ACCParams

# IPOPT's own defaults except where noted: tol 1e-8 keeps the result within ~1e-9 relative of
# the converged optimum, and silent output.
_BASE_OPTS = {
    "print_time": False,
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-8,
    "ipopt.max_iter": 200,
}

# Warm starts from the shifted previous solution: start the barrier small and keep the
# bound multipliers, otherwise IPOPT pushes the guess back to the interior and loses the start.
_WARM_OPTS = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_bound_frac": 1e-6,
    "ipopt.warm_start_slack_bound_push": 1e-6,
    "ipopt.warm_start_slack_bound_frac": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
    "ipopt.mu_init": 1e-4,
}


def episode_cost_expr(n: int, p: ACCParams) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Symbolic single-shooting cost sum_{k<n} c(x_k, u_k) with x_{k+1} = RK4 COM step."""
    u = ca.SX.sym("u", n)
    x0 = ca.SX.sym("x0", 3)
    x = x0
    cost = 0
    for k in range(n):
        cost = cost + stage_cost(x, u[k], p)
        x = com_step(x, u[k], p)
    return u, x0, cost


@dataclass
class SolveResult:
    """One NLP solve."""

    u: np.ndarray  # optimal input sequence [m/s^2]
    lam_x: np.ndarray  # bound multipliers
    cost: float  # optimal objective
    success: bool
    status: str
    iterations: int
    wall_s: float


class ShootingSolver:
    """The single-shooting NLP for ``n`` steps, built once and reused for every solve."""

    def __init__(self, n: int, params: ACCParams, warm: bool = True, tol: float = 1e-8) -> None:
        self.n = n
        self.params = params
        u, x0, cost = episode_cost_expr(n, params)
        opts = dict(_BASE_OPTS)
        opts["ipopt.tol"] = tol
        if warm:
            opts.update(_WARM_OPTS)
        self._solver = ca.nlpsol("acc_shooting", "ipopt", {"x": u, "p": x0, "f": cost}, opts)
        self._lbx = np.full(n, params.u_min)
        self._ubx = np.full(n, params.u_max)
        self._cost_fn = ca.Function("J", [u, x0], [cost])
        self._grad_fn = ca.Function("dJ", [u, x0], [ca.gradient(cost, u)])

    def solve(
        self, x0: np.ndarray, u_guess: np.ndarray | None = None, lam_guess: np.ndarray | None = None
    ) -> SolveResult:
        """Solve from state ``x0``; ``u_guess``/``lam_guess`` warm-start the solver."""
        args = {"p": x0, "lbx": self._lbx, "ubx": self._ubx}
        args["x0"] = np.zeros(self.n) if u_guess is None else u_guess
        if lam_guess is not None:
            args["lam_x0"] = lam_guess
        t0 = time.perf_counter()
        sol = self._solver(**args)
        wall = time.perf_counter() - t0
        stats = self._solver.stats()
        return SolveResult(
            u=np.asarray(sol["x"]).reshape(-1),
            lam_x=np.asarray(sol["lam_x"]).reshape(-1),
            cost=float(sol["f"]),
            success=bool(stats["success"]),
            status=str(stats["return_status"]),
            iterations=int(stats.get("iter_count", -1)),
            wall_s=wall,
        )

    def cost(self, u: np.ndarray, x0: np.ndarray) -> float:
        """Predicted episode cost of input sequence ``u`` from ``x0``."""
        return float(self._cost_fn(u, x0))

    def gradient(self, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
        """Gradient of the predicted cost with respect to ``u``."""
        return np.asarray(self._grad_fn(u, x0)).reshape(-1)
