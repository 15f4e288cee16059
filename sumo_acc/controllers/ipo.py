"""The IPO benchmark: one solve of the episode, replayed open loop (docs/formulation.md 3)."""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from sumo_acc.controllers._condensed import CondensedProblem, buffer_length, buffered_state
from sumo_acc.controllers._newton import NewtonSolver
from sumo_acc.controllers._shooting import SOLVERS, IpoptShooting, NewtonShooting, Solution
from sumo_acc.controllers.mpc_config import check_delay
from sumo_acc.errors import UserInputError
from sumo_acc.observation import Observation
from sumo_acc.params import ACCParams


class IPO:
    """Solve the shooting NLP over the whole episode from the first state seen, then replay it.

    On the COM the problem is convex, so this is the true optimum of the episode. The plan covers
    ``n_steps`` control steps (the episode length by default); past its end the controller
    raises rather than invent inputs.

    ``replan_tol`` (default None: never) makes the benchmark usable where the world changes
    under it, e.g. a cut-in: whenever the observed state departs from the plan's prediction by
    more than ``replan_tol`` in any component [m, m/s, m/s^2], the remaining episode is solved
    again from the observed state. On the nominal COM the prediction is exact, so it never
    fires there. ``solver="newton"`` (default) solves it by the tailored projected Newton to a
    KKT residual of 1e-9 (``newton_method``, ``compiled``: see
    :class:`sumo_acc.controllers._shooting.NewtonShooting`; the default is the compiled Riccati
    recursion, docs/mpc.md section "Choosing a method"), ``"ipopt"`` by IPOPT with tol 1e-10
    (building IPOPT's 200-step problem takes several seconds, once per controller).

    ``delay`` [s] (default None: none) is the plant's actuation delay the plan is made for
    (docs/mpc.md section "Actuation delay"): the first inputs applied come from the buffer the
    plant starts with (the initial acceleration), and the plan minimises the episode cost the
    loop logs, whose stage uses the commanded input. With a delay, replanning starts from the
    observed state plus the commands this controller has sent and the plant not yet applied.
    """

    name = "ipo"

    def __init__(
        self,
        params: ACCParams | None = None,
        n_steps: int | None = None,
        solver: str = "newton",
        replan_tol: float | None = None,
        newton_method: str = "riccati",
        compiled: bool | None = True,
        delay: float | None = None,
    ) -> None:
        self.params = params or ACCParams()
        self.delay = check_delay(delay, "IPO delay")
        self._buffer = buffer_length(self.delay, self.params.dt)
        if solver not in SOLVERS:
            raise UserInputError(
                f"unknown IPO solver {solver!r}; choose one of {', '.join(SOLVERS)}"
            )
        self.n = int(n_steps or self.params.n_steps)
        if self.n <= 0:
            raise UserInputError(f"IPO n_steps must be positive, got {self.n}")
        self.solver = solver
        self.newton_method = newton_method
        self.compiled = compiled
        if replan_tol is not None and not (math.isfinite(replan_tol) and replan_tol > 0):
            raise UserInputError(f"IPO replan_tol must be a positive number, got {replan_tol!r}")
        self.replan_tol = replan_tol
        if solver == "newton":
            self._solver: NewtonShooting | IpoptShooting = NewtonShooting(
                self.n,
                self.params,
                tol=1e-9,
                max_iter=5000,
                method=newton_method,
                compiled=compiled,
                delay=self.delay,
            )
            self.compiled = self._solver.compiled  # None ("auto") resolved
        else:
            self._solver = IpoptShooting(
                self.n, self.params, warm=False, tol=1e-10, delay=self.delay
            )
        self.reset()

    def reset(self) -> None:
        """Forget the plan: the next :meth:`act` solves again from its state."""
        self.result: Solution | None = None
        self._k = 0
        self._plan = np.zeros(0)  # inputs for steps k0 .. n-1
        self._pred = np.zeros((0, 3))  # predicted states for the same steps
        self._k0 = 0
        self.replans = 0
        self._history: list[np.ndarray] = []  # commands of earlier plans, as sent [m/s^2]
        self._a0 = 0.0  # the episode's initial acceleration [m/s^2] (the delay's buffer)

    def plan(self, x0: np.ndarray) -> Solution:
        """Solve the whole-episode problem from ``x0`` (without changing the replay position).

        With a delay, ``x0`` is the state at t = 0 and the buffer holds its acceleration.
        """
        x = np.asarray(x0, dtype=float)
        if self._buffer:
            x = buffered_state(x, np.zeros(0), float(x[2]), self._buffer)
        return self._solver.solve(x)

    def _buffered(self, state: np.ndarray) -> np.ndarray:
        """The state with the commands in flight (those sent, and before t = 0 the a_0)."""
        x = np.asarray(state, dtype=float)
        if not self._buffer:
            return x
        if self._k == 0:
            self._a0 = float(x[2])
        sent = self._sent_before(self._k)
        return buffered_state(x, sent[len(sent) - self._buffer :], self._a0, self._buffer)

    def _sent_before(self, k: int) -> np.ndarray:
        """The commands sent at steps 0..k-1 (the replayed plans) [m/s^2]."""
        return np.concatenate([*self._history, self._plan[: k - self._k0]])

    def _solve_rest(self, state: np.ndarray) -> None:
        rest = self.n - self._k
        xi = self._buffered(state)
        if rest == self.n:
            sol = self._solver.solve(xi)
            self.result = sol
        else:
            newton = self._newton_cached(
                rest, self.params, self.newton_method, self.compiled, self.delay
            )
            u, _, info = newton.solve(xi, tol=1e-9, max_iter=5000)
            sol = Solution(
                u, np.zeros(0), info.cost, info.success, info.status, info.iterations, 0.0
            )
            self.replans += 1
            self._history.append(self._plan[: self._k - self._k0])
        self._plan = sol.u
        if self.replan_tol is not None:  # the prediction is read only to decide a replan
            self._pred = self._condensed(rest).predict(sol.u, xi)[:, :3]
        self._k0 = self._k

    @staticmethod
    @functools.lru_cache(maxsize=16)
    def _condensed_cached(n: int, params: ACCParams, delay: float) -> CondensedProblem:
        return CondensedProblem(n, params, delay)

    @staticmethod
    @functools.lru_cache(maxsize=16)
    def _newton_cached(
        n: int, params: ACCParams, method: str, compiled: bool, delay: float
    ) -> NewtonSolver:
        return NewtonSolver(n, params, method, compiled, delay)

    def _condensed(self, n: int) -> CondensedProblem:
        return self._condensed_cached(n, self.params, self.delay)

    def act(self, obs: Observation) -> float:
        """Return the next input of the open-loop plan (solving it at the first call)."""
        state = np.asarray(obs.state, dtype=float)
        if self._k >= self.n:
            raise RuntimeError(f"IPO plan covers {self.n} steps; step {self._k} was asked for")
        if self.result is None:
            self._solve_rest(state)
        elif self.replan_tol is not None:
            predicted = self._pred[self._k - self._k0]
            if np.max(np.abs(state - predicted)) > self.replan_tol:
                self._solve_rest(state)
        u = float(self._plan[self._k - self._k0])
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
            "replans": self.replans,
            "planned_delay": self.delay,
        }
