"""The single-shooting COM problem in condensed form, and a tailored projected-Newton solver.

The COM is linear, so single shooting makes every predicted state an affine function of the
input sequence: x_k = Phi_k x_0 + G_k U. The matrices come from the shared model
(:func:`sumo_acc.model.com_step`) by exact differentiation with CasADi, so they describe the same
RK4/ZOH discretisation the simulation and the IPOPT formulation use (tests check all three agree).

The episode cost of docs/formulation.md section 2 is then sum_i w_i sqrt(z_i^2 + eps) with
z = M U + C x_0: smooth and convex, with box bounds on U. :func:`solve` minimises it by projected
Newton (Bertsekas 1982) with an Armijo search along the projection arc; each iteration costs one
dense Cholesky of an n x n matrix, which is why it runs in a fraction of IPOPT's per-solve overhead.
The iteration is written out in docs/mpc.md section "The Newton iteration"; this numpy code is
the reference the compiled kernels (:mod:`sumo_acc.controllers._newton_kernels`) are tested
against.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import casadi as ca
import numpy as np

from sumo_acc.controllers._lapack import flapack
from sumo_acc.model import com_step, delay_split
from sumo_acc.params import ACCParams


def _box(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Elementwise projection onto [lo, hi] (np.clip's dispatch costs more than the work here)."""
    return np.minimum(np.maximum(x, lo), hi)


@functools.cache
def discrete_matrices(params: ACCParams, h: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A_d (3x3) and B_d (3,) of one RK4/ZOH step of the COM with a_lead = 0 (exact: linear).

    ``h``: the step length [s] (default ``params.dt``).
    """
    x = ca.SX.sym("x", 3)
    u = ca.SX.sym("u")
    f = com_step(x, u, params, h=h)
    a_d = np.array(ca.evalf(ca.jacobian(f, x)), dtype=float)
    b_d = np.array(ca.evalf(ca.jacobian(f, u)), dtype=float).reshape(3)
    return a_d, b_d


@functools.cache
def lead_column(params: ACCParams, h: float | None = None) -> np.ndarray:
    """B_w (3,): how one RK4/ZOH step of ``h`` [s] (default ``params.dt``) takes a_lead in.

    The COM is affine in the lead acceleration (e_v' = a_lead - a), so a step is
    A_d x + B_d u + B_w a_lead (docs/mpc.md section "Lead-acceleration preview").
    """
    x = ca.SX.sym("x", 3)
    w = ca.SX.sym("w")
    f = com_step(x, 0.0, params, a_lead=w, h=h)
    return np.array(ca.evalf(ca.jacobian(f, w)), dtype=float).reshape(3)


@functools.cache
def delayed_lead_column(params: ACCParams, delay: float) -> np.ndarray:
    """The lead column of the buffered step of :func:`delayed_matrices` (zero on the buffer)."""
    _m, r = delay_split(delay, params.dt)
    col = np.zeros(3 + buffer_length(delay, params.dt))
    if r:  # a_lead is held over the whole step, across the split
        a_l, _b_l = discrete_matrices(params, params.dt - r)
        col[:3] = a_l @ lead_column(params, r) + lead_column(params, params.dt - r)
    else:
        col[:3] = lead_column(params)
    return col


def buffer_length(delay: float, dt: float) -> int:
    """Commands a delay of ``delay`` [s] keeps in flight: m, plus one if it splits a step."""
    m, r = delay_split(delay, dt)
    return m + (1 if r else 0)


@functools.cache
def delayed_matrices(params: ACCParams, delay: float) -> tuple[np.ndarray, np.ndarray]:
    """The COM with an actuation delay [s] as one linear step of the buffered state.

    docs/mpc.md section "Actuation delay": the state is xi = [e, e_v, a, w_1, ..., w_L], w_i the
    command sent i steps ago (L = :func:`buffer_length`), and xi_{k+1} = A xi_k + B u_k with u_k
    the command sent now. The split of a step by a delay that is not a multiple of dt is the
    COM plant's (sumo_acc.plants.com): the older command for the first r seconds, then the
    newer one. With no delay this is :func:`discrete_matrices`.
    """
    m, r = delay_split(delay, params.dt)
    big_l = m + (1 if r else 0)
    nx = 3 + big_l
    a = np.zeros((nx, nx))
    b = np.zeros(nx)
    if r:
        a_e, b_e = discrete_matrices(params, r)
        a_l, b_l = discrete_matrices(params, params.dt - r)
        a[:3, :3] = a_l @ a_e
        a[:3, 3 + m] = a_l @ b_e  # the older command w_{m+1}, over the first r seconds
    else:
        a_l, b_l = discrete_matrices(params)
        a[:3, :3] = a_l
    if m == 0:
        b[:3] = b_l  # the command sent now acts within this step
    else:
        a[:3, 3 + m - 1] = b_l  # the command sent m steps ago
    if big_l:
        b[3] = 1.0  # the buffer shifts: the command sent now becomes w_1
        for i in range(1, big_l):
            a[3 + i, 3 + i - 1] = 1.0
    return a, b


def buffered_state(x: np.ndarray, sent: np.ndarray, a0: float, length: int) -> np.ndarray:
    """The buffered state xi = [x, w_1..w_L] from the commands ``sent`` (oldest first) [m/s^2].

    Before the episode the buffer holds the initial acceleration ``a0`` (docs/formulation.md
    section "Actuation delay").
    """
    w = np.full(length, float(a0))
    recent = np.asarray(sent, dtype=float)[::-1][:length]
    w[: recent.size] = recent
    return np.concatenate([np.asarray(x, dtype=float), w])


class SolveInfo(NamedTuple):
    """How a solve ended (a NamedTuple: the MPC builds one every control step)."""

    success: bool
    iterations: int
    status: str
    cost: float


class CondensedProblem:
    """Cost, gradient and Hessian of the n-step single-shooting problem as dense linear algebra.

    ``delay`` [s]: the actuation delay the model carries (:func:`delayed_matrices`); x0 is
    then the buffered state xi_0 and :meth:`predict` returns buffered states.
    """

    def __init__(self, n: int, params: ACCParams, delay: float = 0.0) -> None:
        self.n = n
        self.params = p = params
        self.delay = float(delay)
        a_d, b_d = delayed_matrices(params, delay) if delay else discrete_matrices(params)
        nx = self.nx = a_d.shape[0]
        phi = np.empty((n, nx, nx))
        g = np.zeros((n, nx, n))
        power = np.eye(nx)
        for k in range(n):
            phi[k] = power
            if k > 0:
                g[k] = a_d @ g[k - 1]
                g[k][:, k - 1] = b_d
            power = a_d @ power
        self.phi = phi  # x_k = phi[k] @ x0 + g[k] @ U
        self.g = g
        eye = np.eye(n)
        jerk_scale = 1.0 / (p.tau * p.j_max)
        # z = [e / e_nmax; u / u_min; (u - a) / (tau j_max)] = M U + C x0
        self.M = np.vstack([g[:, 0, :] / p.e_nmax, eye / p.u_min, (eye - g[:, 2, :]) * jerk_scale])
        self.C = np.vstack([phi[:, 0, :] / p.e_nmax, np.zeros((n, nx)), -phi[:, 2, :] * jerk_scale])
        # Blocks of M: the input rows are diagonal, so the Hessian is built from the two dense ones.
        self._dense_rows = np.r_[0:n, 2 * n : 3 * n]
        self._m_dense = np.ascontiguousarray(self.M[self._dense_rows])
        self._u_scale2 = 1.0 / p.u_min**2
        self.w = np.concatenate([np.full(n, p.alpha), np.full(n, p.beta), np.full(n, p.gamma)])
        self.lb = np.full(n, p.u_min)
        self.ub = np.full(n, p.u_max)

    def predict(self, u: np.ndarray, x0: np.ndarray, lead: np.ndarray | None = None) -> np.ndarray:
        """Predicted states x_0..x_{n-1}, shape (n, nx) (nx = 3 without a delay).

        ``lead``: the lead accelerations a_lead,0..a_lead,n-1 the prediction assumes [m/s^2]
        (default none: zero, the paper's model).
        """
        x = self.phi @ x0 + self.g @ u
        return x if lead is None else x + self._lead_g @ np.asarray(lead, dtype=float)

    @functools.cached_property
    def _lead_g(self) -> np.ndarray:
        """H (n, nx, n): x_k's response to the lead accelerations, as g's to the inputs."""
        n, p = self.n, self.params
        col = delayed_lead_column(p, self.delay) if self.delay else lead_column(p)
        a_d = delayed_matrices(p, self.delay)[0] if self.delay else discrete_matrices(p)[0]
        h = np.zeros((n, self.nx, n))
        for k in range(1, n):
            h[k] = a_d @ h[k - 1]
            h[k][:, k - 1] = col
        return h

    @functools.cached_property
    def lead_matrix(self) -> np.ndarray:
        """E (3n, n): the cost terms' offset z = M U + C x0 + E W for lead accelerations W."""
        h, p = self._lead_g, self.params
        jerk_scale = 1.0 / (p.tau * p.j_max)
        zero = np.zeros((self.n, self.n))
        return np.vstack([h[:, 0, :] / p.e_nmax, zero, -h[:, 2, :] * jerk_scale])

    def cost(self, u: np.ndarray, x0: np.ndarray) -> float:
        """Episode cost sum_{k<n} c(x_k, u_k)."""
        z = self.M @ u + self.C @ x0
        return float(self.w @ np.sqrt(z * z + self.params.eps))

    def gradient(self, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
        """Gradient of :meth:`cost` with respect to u."""
        z = self.M @ u + self.C @ x0
        return self.M.T @ (self.w * z / np.sqrt(z * z + self.params.eps))

    def _newton_direction(self, dmat: np.ndarray, free: np.ndarray, grad: np.ndarray) -> np.ndarray:
        """Solve (M_F^T diag(dmat) M_F) d = -grad_F for the free inputs F by Cholesky.

        The input rows of M are diagonal, so the Hessian is the Gram matrix of the two dense
        blocks scaled by sqrt(dmat) (one symmetric rank-k product) plus a diagonal.
        """
        n = self.n
        all_free = bool(free.all())
        m = self._m_dense if all_free else self._m_dense[:, free]
        b = m * self._sqrt_rows(dmat)[:, None]
        h = b.T @ b
        diag = h.reshape(-1)[:: h.shape[0] + 1]  # a view of the diagonal
        diag += (
            dmat[n : 2 * n] * self._u_scale2 if all_free else dmat[n : 2 * n][free] * self._u_scale2
        )
        # The ridge keeps the factorisation defined where every term is in its linear regime;
        # the line search takes care of the step length.
        diag += 1e-12 + 1e-12 * float(diag.max())
        g = grad[free]
        lapack = flapack()
        chol, info = lapack.dpotrf(h, lower=False, overwrite_a=True, clean=False)
        if info != 0:
            return -g
        sol, info = lapack.dpotrs(chol, g, lower=False)
        return -sol if info == 0 else -g

    def _sqrt_rows(self, dmat: np.ndarray) -> np.ndarray:
        return np.sqrt(dmat[self._dense_rows])

    def _projected_direction(
        self, u: np.ndarray, grad: np.ndarray, dmat: np.ndarray, res: float
    ) -> np.ndarray:
        """Newton on the free inputs, steepest descent on those held at an active bound."""
        lb, ub = self.lb, self.ub
        act_tol = min(1e-3, res)
        active = ((u <= lb + act_tol) & (grad > 0)) | ((u >= ub - act_tol) & (grad < 0))
        free = ~active
        d = np.zeros(self.n)
        if free.any():
            d[free] = self._newton_direction(dmat, free, grad)
        if active.any():
            d[active] = -grad[active]
        return d

    def _arc_search(
        self, u: np.ndarray, d: np.ndarray, grad: np.ndarray, f: float, c: np.ndarray, eps: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float] | None:
        """Armijo backtracking along the projection arc; (U, z, r, f) there, or None."""
        w, M = self.w, self.M
        alpha = 1.0
        for _ in range(60):
            u_new = _box(u + alpha * d, self.lb, self.ub)
            z_new = M @ u_new + c
            r_new = np.sqrt(z_new * z_new + eps)
            f_new = float(w @ r_new)
            decrease = float(grad @ (u - u_new))
            if f - f_new >= 1e-4 * decrease and f_new <= f:
                return u_new, z_new, r_new, f_new
            alpha *= 0.5
        return None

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
        """Minimise the cost over lb <= U <= ub from ``u0`` (default 0); returns (U, y, info).

        Primal-dual Newton in the manner of Chan, Golub and Mulet (1999) for smoothed absolute
        values: besides U it carries one dual y_i in [-w_i, w_i] per cost term (at the optimum
        y_i = w_i z_i / sqrt(z_i^2 + eps)), whose linearisation keeps Newton's model accurate
        across the kinks where plain Newton crawls. Bounds by projected Newton (Bertsekas 1982)
        with an Armijo search on the cost along the projection arc. ``y0`` warm-starts the
        duals. Stops when the projected gradient's largest entry is below ``tol``, a first-order
        KKT residual. ``offset`` (shape (3n,)) is added to z = M U + C x0: a known
        disturbance, E W for lead accelerations W (:attr:`lead_matrix`).
        """
        eps = self.params.eps if eps is None else eps
        lb, ub, w, M = self.lb, self.ub, self.w, self.M
        c = self.C @ np.asarray(x0, dtype=float)
        if offset is not None:
            c = c + offset
        u = np.zeros(self.n) if u0 is None else np.clip(np.asarray(u0, dtype=float), lb, ub)
        z = M @ u + c
        r = np.sqrt(z * z + eps)
        f = float(w @ r)
        y = w * z / r if y0 is None else np.clip(np.asarray(y0, dtype=float), -w, w)
        for it in range(max_iter):
            grad = M.T @ (w * z / r)
            pg = u - _box(u - grad, lb, ub)
            res = float(np.abs(pg).max())
            if res < tol:
                return u, w * z / r, SolveInfo(True, it, "converged", f)
            dmat = (w - y * z / r) / r
            d = self._projected_direction(u, grad, dmat, res)
            found = self._arc_search(u, d, grad, f, c, eps)
            if found is None:
                # No decrease is left to find in double precision: converged if the residual
                # is already small, otherwise a genuine failure.
                ok = res < 1e3 * tol
                return u, w * z / r, SolveInfo(ok, it, "stalled" if ok else "line search failed", f)
            u_new, z_new, r_new, f_new = found
            if f - f_new <= 1e-15 * abs(f) and res < 1e3 * tol:
                return u_new, w * z_new / r_new, SolveInfo(True, it + 1, "stalled", f_new)
            # Dual Newton update for the step taken, kept inside |y| <= w.
            dz = z_new - z
            y = _box(w * z / r + dmat * dz, -w, w)
            u, z, r, f = u_new, z_new, r_new, f_new
        return u, y, SolveInfo(False, max_iter, "iteration limit", f)
