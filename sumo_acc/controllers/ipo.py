"""The IPO benchmark: the whole episode solved once, replayed open loop (PAPER.md section 3)."""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_acc.controllers._shooting import SOLVERS, IpoptShooting, NewtonShooting, Solution
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams


class IPO:
    """Solve the shooting NLP over the whole episode from the first state seen, then replay it.

    On the COM the problem is convex, so this is the true optimum of the episode. The plan covers
    ``n_steps`` control steps (the episode length by default); past its end the controller
    raises rather than invent inputs. ``solver="newton"`` (default) solves it by the tailored
    projected Newton to a KKT residual of 1e-9, ``"ipopt"`` by IPOPT with tol 1e-10 (building
    IPOPT's 200-step problem takes several seconds, once per controller).
    """

    name = "ipo"

    def __init__(
        self, params: ACCParams | None = None, n_steps: int | None = None, solver: str = "newton"
    ) -> None:
        self.params = params or ACCParams()
        if solver not in SOLVERS:
            raise UserInputError(
                f"unknown IPO solver {solver!r}; choose one of {', '.join(SOLVERS)}"
            )
        self.n = int(n_steps or self.params.n_steps)
        if self.n <= 0:
            raise UserInputError(f"IPO n_steps must be positive, got {self.n}")
        self.solver = solver
        if solver == "newton":
            self._solver: NewtonShooting | IpoptShooting = NewtonShooting(
                self.n, self.params, tol=1e-9, max_iter=5000
            )
        else:
            self._solver = IpoptShooting(self.n, self.params, warm=False, tol=1e-10)
        self.reset()

    def reset(self) -> None:
        """Forget the plan: the next :meth:`act` solves again from its state."""
        self.result: Solution | None = None
        self._k = 0

    def plan(self, x0: np.ndarray) -> Solution:
        """Solve the whole-episode problem from ``x0`` (without changing the replay position)."""
        return self._solver.solve(np.asarray(x0, dtype=float))

    def act(self, state: np.ndarray) -> float:
        """Return the next input of the open-loop plan (solving it at the first call)."""
        if self.result is None:
            self.result = self.plan(state)
        if self._k >= self.n:
            raise RuntimeError(f"IPO plan covers {self.n} steps; step {self._k} was asked for")
        u = float(self.result.u[self._k])
        self._k += 1
        return u

    def diagnostics(self) -> dict[str, Any]:
        """Status, iterations and wall time of the one solve."""
        r = self.result
        if r is None:
            return {"solver": self.solver, "solves": 0, "solver_failures": 0}
        return {
            "solver": self.solver,
            "solves": 1,
            "solver_failures": 0 if r.success else 1,
            "last_status": r.status,
            "last_iterations": r.iterations,
            "last_solve_s": r.wall_s,
            "predicted_cost": r.cost,
        }
