"""Receding-horizon MPC on the COM (docs/formulation.md section 3, "MPC")."""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any

import numpy as np

from sumo_acc.controllers._condensed import CondensedProblem, buffer_length, buffered_state
from sumo_acc.controllers._newton import CONDENSED
from sumo_acc.controllers._shooting import (
    SOLVERS,
    IpoptShooting,
    NewtonShooting,
    Solution,
    usable,
)
from sumo_acc.controllers.modes import MODE_FOLLOW, ModeSwitch, modes_on
from sumo_acc.controllers.mpc_config import check_delay, check_preview, check_tau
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
    ``"dense-riccati"`` keeps the dense iteration's products and solves its Newton step by a
    refined Riccati recursion (delay-free models only), ``"riccati"`` runs everything in state
    space and grows linearly with the horizon; both are several times faster, and their
    rounding differs, which moves closed-loop costs where a solve is path-sensitive. If the
    Newton solve fails, IPOPT retries it from the same warm start; if IPOPT fails or stops at
    its iteration limit, the controller applies the next input of the previous plan (0 if
    there is none). :meth:`diagnostics` counts each event. ``newton_tol`` is the Newton
    solver's stop test, the largest entry of the projected gradient (a first-order KKT residual).

    ``delay`` [s] (default None: none) makes the MPC delay-aware (docs/mpc.md section
    "Actuation delay"): its prediction carries the commands it has sent and the plant has not
    yet applied, a record it keeps itself (reset per episode; before the first command, the
    initial acceleration, as the plant assumes). ``tau`` [s] (default None: ``params.tau``) is
    the lag its model assumes. Both are what the controller *assumes*; the plant's own values
    may differ (a mismatch). With neither set the MPC is the paper's.

    ``preview`` (default ``"none"``: the paper's a_lead = 0) makes the prediction use the lead's
    acceleration as a known disturbance (docs/mpc.md section "Lead-acceleration preview"):
    ``"measured"`` the observation's ``a_lead``, ``"v2v"`` the one the predecessor's last V2V
    message reports (none received: 0), held over the horizon, or decaying as
    exp(-t / ``preview_decay``) when that [s] is set. It needs a condensed Newton method
    (``"dense"`` or ``"dense-riccati"``); the IPOPT retry of a failed Newton solve predicts
    without it.

    With a set speed in the observation the MPC runs the ACC modes (docs/observation.md
    section 4, :meth:`_act_modes`): a second solve of the same problem gives the cruise command,
    and the lower of the two commands is applied.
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
        delay: float | None = None,
        tau: float | None = None,
        preview: str = "none",
        preview_decay: float | None = None,
        newton_tol: float = 1e-7,
    ) -> None:
        self.params = params or ACCParams()
        if solver not in SOLVERS:
            raise UserInputError(
                f"unknown MPC solver {solver!r}; choose one of {', '.join(SOLVERS)}"
            )
        check_preview(preview, preview_decay)
        if preview != "none" and (solver != "newton" or newton_method not in CONDENSED):
            raise UserInputError(
                f"MPC preview {preview!r} needs solver newton with a condensed method "
                f"({', '.join(CONDENSED)}), "
                f"got solver {solver!r}, method {newton_method!r}"
            )
        self.preview = preview
        self.preview_decay = preview_decay
        self.delay = check_delay(delay, "MPC delay")
        self.tau = check_tau(tau)
        # The model the MPC predicts with: the problem's, with the lag it assumes.
        self.model = self.params if tau is None else dataclasses.replace(self.params, tau=tau)
        self._buffer = buffer_length(self.delay, self.params.dt)
        self.horizon = float(horizon)
        self.n = self.params.steps(horizon, "MPC horizon")
        self.solver = solver
        self.ipopt_max_iter = ipopt_max_iter
        self._ipopt: IpoptShooting | None = None
        # KKT residual 1e-7: the closed-loop episode cost then differs from a fully converged
        # IPOPT MPC by ~1e-8 relative (benchmarks/mpc_speed.py).
        self._primary = (
            NewtonShooting(
                self.n,
                self.model,
                newton_tol,
                method=newton_method,
                compiled=compiled,
                delay=self.delay,
            )
            if solver == "newton"
            else self._get_ipopt()
        )
        # prepared once: what every step would otherwise test again
        self._newton = self._primary if isinstance(self._primary, NewtonShooting) else None
        self.reset()

    def _get_ipopt(self) -> IpoptShooting:
        if self._ipopt is None:
            self._ipopt = IpoptShooting(
                self.n, self.model, warm=True, max_iter=self.ipopt_max_iter, delay=self.delay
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
        self._sent: list[float] = []  # commands sent this episode [m/s^2] (a delay's buffer)
        self._a0 = 0.0  # the episode's initial acceleration [m/s^2]
        self._x0 = np.zeros(3 + self._buffer)  # the (buffered) state of the last solve
        self._lead: np.ndarray | None = None  # the lead accelerations of the last solve
        self._warm_cruise: Solution | None = None  # the cruise solve's warm start (ACC modes)
        self.modes = ModeSwitch(self.params)

    def _model_state(self, state: np.ndarray) -> np.ndarray:
        """The state the prediction starts from: ``state``, plus the commands in flight."""
        x = np.asarray(state, dtype=float)
        if self._buffer:
            if not self._sent:
                self._a0 = float(x[2])
            x = buffered_state(x, np.array(self._sent[-self._buffer :]), self._a0, self._buffer)
        self._x0 = x
        return x

    def _sending(self, u: float) -> float:
        if self._buffer:
            self._sent.append(u)
        return u

    def predicted_states(self) -> np.ndarray:
        """The last plan's predicted (buffered) states x_0..x_{n-1}, shape (n, 3 + buffer)."""
        if self.last is None:
            return np.zeros((0, 3 + self._buffer))
        return self._condensed.predict(self.last.u, self._x0, self._lead)

    @functools.cached_property
    def _lead_shape(self) -> np.ndarray:
        """The preview's lead accelerations per unit a_lead: 1, or exp(-k dt / decay)."""
        k = np.arange(self.n, dtype=float)
        if self.preview_decay is None:
            return np.ones(self.n)
        return np.exp(-k * self.params.dt / self.preview_decay)

    def _lead_offset(self, obs: Observation) -> np.ndarray | None:
        """The cost-term offset E W of the previewed lead accelerations W (None: no preview)."""
        if self.preview == "none":
            return None
        if self.preview == "measured":
            a = obs.a_lead
        else:
            a = obs.v2v.a if obs.v2v is not None else 0.0
        a = float(a) if np.isfinite(a) else 0.0  # a scene that reports none: the paper's 0
        self._lead = a * self._lead_shape
        offset: np.ndarray = self._condensed.lead_matrix @ self._lead
        return offset

    @functools.cached_property
    def _condensed(self) -> CondensedProblem:
        return CondensedProblem(self.n, self.model, self.delay)

    @property
    def acc_mode(self) -> float:
        """The law applied at the last step (docs/observation.md section 4; NaN: none yet)."""
        return self.modes.mode

    def _act_modes(self, obs: Observation) -> float:
        """The ACC modes' command: follow and cruise solves, min-selected (docs/observation.md 4).

        The cruise objective is the follow objective against a reference that drives at the set
        speed and starts at zero gap error: state [0, v_set - v_ego, a], lead acceleration 0,
        its own warm start. Both solves go through :meth:`act` (each records the command it
        would send; only the selected one stays in the delay buffer).
        """
        n_sent = len(self._sent)
        plain = obs._replace(v_set=math.nan)
        u_follow = self.act(plain) if obs.leader else None
        follow = (self._warm, self.last)
        self._warm = self._warm_cruise
        state = np.array([0.0, obs.v_set - obs.v_ego, float(obs.state[2])])
        u_cruise = self.act(plain._replace(state=state, a_lead=0.0, v2v=None))
        self._warm_cruise = self._warm
        u = self.modes.select(obs, u_follow, u_cruise)
        if obs.leader:  # without a leader the applied cruise plan warm-starts the next follow
            self._warm = follow[0]
            if self.modes.mode == MODE_FOLLOW:
                self.last = follow[1]
        del self._sent[n_sent:]
        return self._sending(u)

    def _solve(self, x0: np.ndarray, offset: np.ndarray | None) -> tuple[Solution, Solution | None]:
        """The primary solver's solution and the next warm start (None: not usable)."""
        if self._newton is not None:
            return self._newton.step(x0, self._warm, offset)
        sol = self._primary.solve(x0, self._warm)  # IPOPT: no preview (checked in __init__)
        return sol, self._primary.shifted(sol) if usable(sol) else None

    def act(self, obs: Observation) -> float:
        """Solve the horizon problem from the measured state and return its first input [m/s^2]."""
        if modes_on(obs):
            return self._act_modes(obs)
        x0 = self._model_state(obs.state)
        sol, warm = self._solve(x0, self._lead_offset(obs))
        self.solves += 1
        self.iterations_total += max(sol.iterations, 0)
        if warm is not None:  # the usual step: the solve's first input, its shifted plan kept
            self.last, self._warm = sol, warm
            return self._sending(float(sol.u[0]))
        if self.solver == "newton":
            self.fallbacks += 1
            sol = self._get_ipopt().solve(x0, self._warm)
            warm = self._primary.shifted(sol) if usable(sol) else None
        self.last = sol
        if warm is not None:
            self._warm = warm
            return self._sending(float(sol.u[0]))
        self.failures += 1
        if self._warm is None:
            return self._sending(0.0)
        # The previous plan was already shifted for this step: its head is due now.
        u = float(self._warm.u[0])
        self._warm = self._primary.shifted(self._warm)
        return self._sending(u)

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
            "assumed_delay": self.delay,
            "assumed_tau": self.model.tau,
            "preview": self.preview,
        }
