"""Receding-horizon MPC on the COM with IPOPT (PAPER.md section 3, "MPC")."""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_acc.controllers._shooting import ShootingSolver
from sumo_acc.params import ACCParams


class MPC:
    """Direct single shooting over ``horizon`` seconds, no discounting, u in [u_min, u_max].

    The NLP is built once per horizon and reused. Each solve is warm-started from the previous
    plan shifted by one step (and its bound multipliers). When IPOPT fails or stops at its
    iteration limit the controller applies the next input of the previous plan (0 if there is
    none) and counts the event in :meth:`diagnostics`.
    """

    name = "mpc"

    def __init__(self, params: ACCParams | None = None, horizon: float = 5.0) -> None:
        self.params = params or ACCParams()
        self.horizon = float(horizon)
        self.n = self.params.steps(horizon, "MPC horizon")
        self._solver = ShootingSolver(self.n, self.params, warm=True)
        self.reset()

    def reset(self) -> None:
        """Drop the warm start and the counters."""
        self._plan: np.ndarray | None = None
        self._lam: np.ndarray | None = None
        self.failures = 0
        self.solves = 0
        self.last_status = ""
        self.last_iterations = 0
        self.last_solve_s = 0.0
        self.iterations_total = 0

    def act(self, state: np.ndarray) -> float:
        """Solve the horizon problem from ``state`` and return its first input [m/s^2]."""
        x0 = np.asarray(state, dtype=float)
        res = self._solver.solve(x0, self._plan, self._lam)
        self.solves += 1
        self.last_status = res.status
        self.last_iterations = res.iterations
        self.iterations_total += max(res.iterations, 0)
        self.last_solve_s = res.wall_s
        if res.success and np.all(np.isfinite(res.u)):
            plan, lam = res.u, res.lam_x
        else:
            self.failures += 1
            if self._plan is None:
                plan, lam = np.zeros(self.n), None
            else:
                # The previous plan was already shifted for this step: its head is due now.
                plan, lam = self._plan, self._lam
        u = float(plan[0])
        self._plan = np.r_[plan[1:], plan[-1]]
        self._lam = None if lam is None else np.r_[lam[1:], lam[-1]]
        return u

    def diagnostics(self) -> dict[str, Any]:
        """Solves, failures (fallback to the shifted plan), last status and IPOPT iterations."""
        return {
            "solves": self.solves,
            "solver_failures": self.failures,
            "last_status": self.last_status,
            "last_iterations": self.last_iterations,
            "mean_iterations": self.iterations_total / self.solves if self.solves else 0.0,
            "last_solve_s": self.last_solve_s,
        }
