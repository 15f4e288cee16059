"""The projected-Newton solvers of the COM shooting problem behind one interface.

All run the iterations of :meth:`sumo_acc.controllers._condensed.CondensedProblem.solve`
(docs/mpc.md section "The Newton iteration") and differ only in how they compute them:

- ``"riccati"``: in state space, the Newton system solved by a Riccati recursion over the
  horizon (docs/mpc.md section "The Newton step by a Riccati recursion"), O(n) per iteration;
- ``"dense"``: on the dense condensed matrices, the Newton system by a Cholesky of the n x n
  reduced Hessian, O(n^3) per iteration.

``compiled=True`` runs the numba kernels of :mod:`sumo_acc.controllers._newton_kernels`
(imported here only when a solver is built, so importing the package stays free of numba);
``compiled=False`` runs the dense method as the original numpy code and the Riccati method as
the kernel's own source in plain Python (``py_func``), for tests and debugging.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from sumo_acc.controllers._condensed import (
    CondensedProblem,
    SolveInfo,
    buffer_length,
    delayed_matrices,
    discrete_matrices,
)
from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams

METHODS = ("riccati", "dense", "dense-riccati")
# the methods that run the dense iteration (its kernels; "dense-riccati" with the Riccati step)
CONDENSED = ("dense", "dense-riccati")

_NO_DUALS = np.zeros(0)
# what __getstate__ leaves out: the kernels and this process's BLAS addresses (loaded again)
_PROCESS_LOCAL = ("_kernel", "_step_kernel", "_status", "_lib")


class NewtonSolver:
    """One Newton method for the n-step problem; :meth:`solve` as CondensedProblem.solve."""

    def __init__(
        self,
        n: int,
        params: ACCParams,
        method: str = "riccati",
        compiled: bool = True,
        delay: float = 0.0,
    ) -> None:
        if method not in METHODS:
            raise UserInputError(
                f"unknown Newton method {method!r}; choose one of {', '.join(METHODS)}"
            )
        self.n = n
        self.params = p = params
        self.method = method
        self.compiled = compiled
        self.delay = float(delay)  # [s]: x0 is then the buffered state (docs/mpc.md)
        self._zeros = np.zeros(n)
        self._step_consts: dict[tuple[float, int], np.ndarray] = {}  # step()'s, by (tol, max_iter)
        self._w = np.concatenate([np.full(n, p.alpha), np.full(n, p.beta), np.full(n, p.gamma)])
        self._lb = np.full(n, p.u_min)
        self._ub = np.full(n, p.u_max)
        if method == "dense-riccati" and self.delay:
            raise UserInputError(
                "Newton method 'dense-riccati' needs a delay-free model (model_delay none); "
                "use 'dense' or 'riccati' with a delay"
            )
        if method in CONDENSED:
            self.problem = CondensedProblem(n, params, self.delay)
        if method != "dense":
            a, b = delayed_matrices(params, self.delay) if delay else discrete_matrices(params)
            self._a = np.ascontiguousarray(a)
            self._b = np.ascontiguousarray(b)
            self._sc = np.array([1.0 / p.e_nmax, 1.0 / p.u_min, 1.0 / (p.tau * p.j_max)])
        # the dense kernels' Newton step: empty, the Cholesky; (A, B, scales), the Riccati one
        self._ric = (
            (self._a, self._b, self._sc)
            if method == "dense-riccati"
            else (np.zeros((0, 0)), np.zeros(0), np.zeros(0))
        )
        self._load_kernel()

    def _load_kernel(self) -> None:
        if not self.compiled and self.method == "dense":
            return  # the numpy code
        from sumo_acc.controllers import _newton_kernels as kernels

        kernel: Any
        if self.method in CONDENSED:
            kernel = kernels.dense_solve
        else:  # the buffered state of a delay has more than 3 states
            kernel = kernels.riccati_nd_solve if self.delay else kernels.riccati_solve
        self._kernel: Callable[..., Any] = kernel if self.compiled else kernel.py_func
        self._status = kernels.STATUS
        self._lib = kernels.BLAS_LAPACK
        if self.method in CONDENSED:
            self._step_kernel: Callable[..., Any] = (
                kernels.dense_step if self.compiled else kernels.dense_step.py_func
            )
        if self.compiled:
            # Load (or compile) the machine code now, not inside the first control steps.
            self.solve(np.zeros(self.nx), max_iter=0)
            if self.method in CONDENSED:
                self.step(np.zeros(self.nx), self._zeros, None, 1e-9, 0)

    @property
    def nx(self) -> int:
        """Dimension of the state ``solve`` takes (3, plus the command buffer of a delay)."""
        return 3 + buffer_length(self.delay, self.params.dt) if self.delay else 3

    def _dense_finish(
        self, x0: np.ndarray, out: tuple, tol: float, max_iter: int, eps: float
    ) -> tuple[np.ndarray, np.ndarray, SolveInfo]:
        """Finish a buffered Riccati solve that stopped short with the dense method.

        On the buffered state the recursion's step can lose accuracy near the optimum; the
        dense Cholesky step of the same iteration (docs/mpc.md) takes over from the point
        reached. Its iterations are added to the count.
        """
        dense = getattr(self, "_dense", None)
        if dense is None:
            dense = self._dense = NewtonSolver(
                self.n, self.params, "dense", self.compiled, self.delay
            )
        u, y, info = dense.solve(x0, out[0], out[1], tol, max_iter, eps)
        total = int(out[3]) + info.iterations
        return u, y, SolveInfo(info.success, total, info.status, info.cost)

    def __getstate__(self) -> dict:
        """Pickle without the kernel and the BLAS addresses (this process's); loaded again."""
        return {k: v for k, v in self.__dict__.items() if k not in _PROCESS_LOCAL}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._load_kernel()

    def solve(
        self,
        x0: np.ndarray,
        u0: np.ndarray | None = None,
        y0: np.ndarray | None = None,
        tol: float = 1e-9,
        max_iter: int = 100,
        eps: float | None = None,
        offset: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, SolveInfo]:
        """Minimise the cost over the input box from ``u0`` (default 0); returns (U, y, info).

        ``x0`` [m, m/s, m/s^2] (with a delay, the buffered state of length :attr:`nx`),
        ``y0`` the cost-term duals to warm-start from (shape (3n,)), ``offset`` a known
        disturbance's term in the cost (CondensedProblem.solve; the dense method only).
        """
        eps = float(self.params.eps if eps is None else eps)
        x0 = np.ascontiguousarray(x0, dtype=float)
        if offset is not None and self.method not in CONDENSED:
            raise ValueError("a disturbance offset needs a condensed Newton method")
        if self.method == "dense" and not self.compiled:
            return self.problem.solve(x0, u0, y0, tol, max_iter, eps, offset)
        u0 = self._zeros if u0 is None else np.ascontiguousarray(u0, dtype=float)
        have_y = y0 is not None
        y0 = np.ascontiguousarray(y0, dtype=float) if have_y else _NO_DUALS
        args = (self._w, self._lb, self._ub, eps, float(tol), int(max_iter), u0, y0, have_y)
        if self.method == "riccati":
            out = self._kernel(self._a, self._b, x0, self._sc, *args)
            if self.delay and not self._status[out[2]][1]:
                return self._dense_finish(x0, out, tol, max_iter, eps)
        else:
            pr = self.problem
            c = pr.C @ x0
            if offset is not None:
                c = c + offset
            dense = (pr._m_dense, pr._dense_rows, pr._u_scale2)
            out = self._kernel(pr.M, c, *args[:3], *dense, *args[3:], self._lib, self._ric)
        u, y, code, iterations, f = out
        status, ok = self._status[code]
        return u, y, SolveInfo(ok, int(iterations), status, float(f))

    def step(
        self,
        x0: np.ndarray,
        u0: np.ndarray,
        y0: np.ndarray | None,
        tol: float,
        max_iter: int,
        offset: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, SolveInfo, np.ndarray, np.ndarray, bool]:
        """:meth:`solve` from (``u0``, ``y0``) at the problem's eps, and the next warm start.

        The condensed methods only, in one kernel call (``_newton_kernels.dense_step``,
        the same iterations as :meth:`solve`; docs/mpc.md section "Implementations"). Returns
        (U, y, info, next U, next y, whether U is finite): the next warm start is U and each
        block of y shifted one step on, as NewtonShooting.shifted makes it.
        """
        consts = self._step_consts.get((tol, max_iter))
        if consts is None:
            p = self.problem
            tail = np.array([p._u_scale2, self.params.eps, tol, max_iter], dtype=float)
            consts = np.concatenate([self._w, self._lb, self._ub, tail])
            self._step_consts[(tol, max_iter)] = consts
        pr = self.problem
        out = self._step_kernel(
            pr.M,
            pr.C,
            pr._m_dense,
            pr._dense_rows,
            consts,
            np.ascontiguousarray(x0, dtype=float),
            _NO_DUALS if offset is None else np.ascontiguousarray(offset, dtype=float),
            np.ascontiguousarray(u0, dtype=float),
            _NO_DUALS if y0 is None else np.ascontiguousarray(y0, dtype=float),
            self._lib,
            self._ric,
        )
        u, y, code, iterations, f, u_next, y_next, finite = out
        status, ok = self._status[code]
        return u, y, SolveInfo(ok, int(iterations), status, float(f)), u_next, y_next, finite
