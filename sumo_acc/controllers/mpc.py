"""Receding-horizon MPC on the COM (docs/formulation.md section 3, "MPC")."""

from __future__ import annotations

from typing import Any

import numpy as np

from sumo_acc.controllers._shooting import SOLVERS, IpoptShooting, NewtonShooting, Solution
from sumo_acc.errors import UserInputError
from sumo_acc.observation import EMPTY, Observation
from sumo_acc.params import ACCParams


class MPC:
    """Direct single shooting over ``horizon`` seconds, no discounting, u in [u_min, u_max].

    The problem is built once per horizon and reused; each solve is warm-started from the
    previous solution shifted by one step. ``solver="newton"`` (default) uses the tailored
    primal-dual projected Newton, ``"ipopt"`` uses IPOPT through CasADi ``nlpsol`` (the paper's
    method). ``newton_method`` and ``compiled`` choose how the Newton iterations are computed
    (:class:`sumo_acc.controllers._shooting.NewtonShooting`, docs/mpc.md section "Choosing a
    method"): the default, the dense method in auto mode, runs the reference numpy code and
    moves to its compiled port (bitwise the same iterates) once that pays for loading numba;
    ``"riccati"`` is several times faster and grows linearly with the horizon, but its
    rounding differs, which moves closed-loop costs where a solve is path-sensitive. If the
    Newton solve fails, IPOPT retries it from the same warm start; if IPOPT fails or stops at
    its iteration limit, the controller applies the next input of the previous plan (0 if
    there is none). :meth:`diagnostics` counts each event.
    """

    name = "mpc"

    def __init__(
        self,
        params: ACCParams | None = None,
        horizon: float = 5.0,
        solver: str = "newton",
        ipopt_max_iter: int = 1000,
        newton_method: str = "dense",
        compiled: bool | None = None,
    ) -> None:
        self.params = params or ACCParams()
        if solver not in SOLVERS:
            raise UserInputError(
                f"unknown MPC solver {solver!r}; choose one of {', '.join(SOLVERS)}"
            )
        self.horizon = float(horizon)
        self.n = self.params.steps(horizon, "MPC horizon")
        self.solver = solver
        self.ipopt_max_iter = ipopt_max_iter
        self._ipopt: IpoptShooting | None = None
        # KKT residual 1e-7: the closed-loop episode cost then differs from a fully converged
        # IPOPT MPC by ~1e-8 relative (benchmarks/mpc_speed.py).
        self._primary = (
            NewtonShooting(self.n, self.params, 1e-7, method=newton_method, compiled=compiled)
            if solver == "newton"
            else self._get_ipopt()
        )
        self.reset()

    def _get_ipopt(self) -> IpoptShooting:
        if self._ipopt is None:
            self._ipopt = IpoptShooting(
                self.n, self.params, warm=True, max_iter=self.ipopt_max_iter
            )
        return self._ipopt

    def reset(self) -> None:
        """Drop the warm start and the counters (and compile the solver once it pays)."""
        if isinstance(self._primary, NewtonShooting):
            self._primary.compile_if_worthwhile()  # between episodes, not inside a step
        self._warm: Solution | None = None
        self._warm_ipopt: Solution | None = None
        self.failures = 0
        self.fallbacks = 0
        self.solves = 0
        self.iterations_total = 0
        self.last: Solution | None = None

    def act(self, obs: Observation) -> float:
        """Solve the horizon problem from the measured state and return its first input [m/s^2]."""
        x0 = np.asarray(obs.state, dtype=float)
        sol = self._primary.solve(x0, self._warm)
        self.solves += 1
        self.iterations_total += max(sol.iterations, 0)
        ok = sol.success and bool(np.isfinite(sol.u).all())
        if not ok and self.solver == "newton":
            self.fallbacks += 1
            sol = self._get_ipopt().solve(x0, self._warm)
            ok = sol.success and bool(np.isfinite(sol.u).all())
        self.last = sol
        if ok:
            self._warm = self._primary.shifted(sol)
            return float(sol.u[0])
        self.failures += 1
        if self._warm is None:
            return 0.0
        # The previous plan was already shifted for this step: its head is due now.
        u = float(self._warm.u[0])
        self._warm = self._primary.shifted(self._warm)
        return u

    def planned_inputs(self) -> np.ndarray:
        """The commands of the last solve from its step on [m/s^2] (V2V, docs/observation.md 3)."""
        return self.last.u.copy() if self.last is not None else EMPTY

    def diagnostics(self) -> dict[str, Any]:
        """Solves, IPOPT fallbacks, failures (shifted plan applied), last status, iterations."""
        last = self.last
        return {
            "solver": self.solver,
            "solves": self.solves,
            "newton_fallbacks": self.fallbacks,
            "solver_failures": self.failures,
            "last_status": last.status if last else "",
            "last_iterations": last.iterations if last else 0,
            "mean_iterations": self.iterations_total / self.solves if self.solves else 0.0,
            "last_solve_s": last.wall_s if last else 0.0,
        }
