"""The IPO benchmark: the whole-episode problem solved once, replayed open loop (PAPER.md sec. 3)."""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_acc.controllers._shooting import ShootingSolver, SolveResult
from sumo_acc.params import ACCParams


class IPO:
    """Solve the NLP over the whole episode from the first state seen, then replay it.

    On the COM the problem is convex, so this is the true optimum of the episode. The plan covers
    ``n_steps`` control steps (the episode length by default); past its end the controller
    raises rather than invent inputs.
    """

    name = "ipo"

    def __init__(self, params: ACCParams | None = None, n_steps: int | None = None) -> None:
        self.params = params or ACCParams()
        self.n = int(n_steps or self.params.n_steps)
        self._solver = ShootingSolver(self.n, self.params, warm=False, tol=1e-10)
        self.reset()

    def reset(self) -> None:
        """Forget the plan: the next :meth:`act` solves again from its state."""
        self.result: SolveResult | None = None
        self._k = 0

    def plan(self, x0: np.ndarray) -> SolveResult:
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
            return {"solves": 0, "solver_failures": 0}
        return {
            "solves": 1,
            "solver_failures": 0 if r.success else 1,
            "last_status": r.status,
            "last_iterations": r.iterations,
            "last_solve_s": r.wall_s,
            "predicted_cost": r.cost,
        }
