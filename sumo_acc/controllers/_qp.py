"""A tailored primal-dual interior-point solver for the gap-constrained MPC (docs/safety.md 4).

The problem is the condensed one of :class:`~sumo_acc.controllers._condensed.CondensedProblem`
with the safety margins as linear inequalities:

    min_U  w^T sqrt(z^2 + eps) [+ rho 1^T s],   z = M U + C xi_0 + offset
    s.t.   H U + c [+ s] >= 0,   u_min <= U <= u_max   [, s >= 0]

(the bracketed slack only in the infeasible case, with the exact L1 penalty rho). It is convex
and smooth; the feasible set is a polytope. The iteration (docs/safety.md section 4, "The
tailored solver") is a primal-feasible interior point: every iterate is strictly inside the
constraints, the direction is the primal-dual Newton direction of the log-barrier problem with
the cost's Hessian in the Chan-Golub-Mulet form (one dual y_i per smoothed absolute value, as
the nominal solver), and an Armijo search on the barrier function keeps it globally convergent.
The barrier weight mu falls once the barrier problem is solved to ``KAPPA * mu`` (Fiacco and
McCormick's monotone rule, as in IPOPT). The slack variables are eliminated from the Newton
system, so one iteration is one n x n Cholesky.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack

from sumo_acc.controllers._condensed import CondensedProblem

MU0 = 1e-1  # first barrier weight [cost units]
KAPPA = 10.0  # the barrier problem is solved when its KKT error is below KAPPA * mu
STEP_TO_BOUNDARY = 0.995  # fraction of the step to the nearest constraint that is taken
ARMIJO = 1e-4  # sufficient decrease of the barrier function
# Where rounding stops the iteration short of ``tol``, a KKT residual below this is accepted
# (IPOPT's "solved to acceptable level"); the status says so.
ACCEPTABLE = 1e-7
STALL_ITERATIONS = 4  # iterations at the last barrier weight without a smaller KKT residual
SMOOTH = 1.0  # extra smoothing of |z| per unit of barrier weight [-]


class QPResult(NamedTuple):
    """One solve: the plan [m/s^2], slacks [m], multipliers, and how it ended."""

    u: np.ndarray
    slack: np.ndarray  # zeros in hard mode
    lam_gap: np.ndarray  # multipliers of H U + c + s >= 0 [cost per m]
    lam_box: np.ndarray  # multipliers of the lower minus the upper input bound
    y: np.ndarray  # the cost terms' duals w z / sqrt(z^2 + eps) (the nominal solver's warm start)
    cost: float  # the cost without the penalty
    kkt: float  # largest entry of the KKT residual at the returned point
    success: bool
    status: str
    iterations: int
    wall_s: float


class _Point(NamedTuple):
    """An iterate: the inputs, the slacks, and the constraint values t > 0 with their duals."""

    u: np.ndarray
    s: np.ndarray
    t: np.ndarray  # [margin + s, u - lb, ub - u, s], shape (4n,)
    lam: np.ndarray  # the duals of t, shape (4n,)
    y: np.ndarray  # the cost terms' CGM duals, shape (3n,)


class GapQP:
    """The constrained condensed problem for one horizon, delay and constraint matrix ``H``."""

    def __init__(self, cond: CondensedProblem, gap_matrix: np.ndarray, rho: float) -> None:
        self.cond = cond
        self.n = n = cond.n
        self.H = np.asarray(gap_matrix, dtype=float)
        self.rho = float(rho)
        self.lb, self.ub = cond.lb, cond.ub
        self._mt = np.ascontiguousarray(cond.M.T)
        self._dense = cond._dense_rows  # the cost rows of M that are not diagonal in U
        self._m_dense = cond._m_dense
        self._u_scale2 = 1.0 / cond.params.u_min**2
        self._eye = np.eye(n)

    def solve(
        self,
        xi0: np.ndarray,
        c: np.ndarray,
        hard: bool,
        start: np.ndarray,
        offset: np.ndarray | None = None,
        y0: np.ndarray | None = None,
        tol: float = 1e-9,
        max_iter: int = 150,
    ) -> QPResult:
        """The constrained optimum from the margin offset ``c`` [m] (m = H U + c).

        ``hard``: the all-brake plan meets every margin (no slack); otherwise each margin gets
        a penalised slack. ``start``: a plan [m/s^2] the first iterate leans towards (the
        nominal one). ``offset`` (3n,) shifts the cost terms z as in
        :meth:`CondensedProblem.solve`. ``y0``: the cost terms' duals of ``start`` (the nominal
        solver's), which carry where its kinks are. Stops when the KKT residual's largest entry
        (stationarity, complementarity) is below ``tol``.
        """
        t0 = time.perf_counter()
        z0 = self.cond.C @ np.asarray(xi0, dtype=float)
        if offset is not None:
            z0 = z0 + offset
        c = np.asarray(c, dtype=float)
        if hard:  # a margin the all-brake plan meets only to rounding gets that rounding
            c = c + max(0.0, 1e-9 - float((self.H @ self.lb + c).min()))
        pt = self._start(np.asarray(start, dtype=float), c, z0, hard, y0)
        mu, status, it, kkt, stuck = MU0, "iteration limit", 0, np.inf, 0
        mu_end = tol / KAPPA
        for it in range(max_iter):  # noqa: B007 - the count is reported
            last, kkt = kkt, self._kkt(pt, z0, 0.0, hard)
            if kkt < tol:
                status = "converged"
                break
            # at the last barrier weight, rounding can leave no decrease to find (an input
            # 1e-10 from its bound): stop when the residual stops falling
            stuck = stuck + 1 if mu <= mu_end and kkt >= last else 0
            if stuck >= STALL_ITERATIONS:
                status = "stalled"
                break
            while self._kkt(pt, z0, mu, hard) < KAPPA * mu and mu > mu_end:
                mu = max(mu_end, min(0.2 * mu, mu**1.5))
            nxt = self._step(pt, z0, c, mu, hard)
            if nxt is None:
                status = "line search failed"
                break
            pt = nxt
        ok = kkt < tol or kkt < ACCEPTABLE
        if ok and status != "converged":
            status = f"acceptable ({status})"
        return self._result(pt, z0, hard, status, ok, it, time.perf_counter() - t0)

    def _terms(self, u: np.ndarray, z0: np.ndarray, mu: float = 0.0) -> tuple[np.ndarray, ...]:
        """The cost terms z and their smoothed magnitudes r = sqrt(z^2 + eps + (SMOOTH mu)^2).

        The extra smoothing follows the barrier weight down to the cost's own eps at mu = 0,
        as the epigraph barrier -mu log(v^2 - z^2) would: each barrier problem then has kinks
        no sharper than its own scale, and Newton is not left crawling across them.
        """
        z = self.cond.M @ u + z0
        return z, np.sqrt(z * z + (self.cond.params.eps + (SMOOTH * mu) ** 2))

    def _constraints(self, u: np.ndarray, s: np.ndarray, c: np.ndarray, hard: bool) -> np.ndarray:
        """The constraint values [margin + s, u - lb, ub - u, s] (hard mode: s = 0, a dummy 1)."""
        last = np.ones(self.n) if hard else s
        return np.concatenate([self.H @ u + c + s, u - self.lb, self.ub - u, last])

    def _start(self, plan, c: np.ndarray, z0: np.ndarray, hard: bool, y0) -> _Point:
        """A strictly feasible, centred first iterate between the all-brake plan and ``plan``."""
        n, lb, ub = self.n, self.lb, self.ub
        inner = np.clip(plan, lb + 0.05 * (ub - lb), ub - 0.05 * (ub - lb))
        m_lb = self.H @ lb + c
        beta = 0.1  # infeasible: the least violation is near the all-brake plan
        if hard:  # margins are affine and falling along lb -> inner: keep half of lb's
            slope = self.H @ (inner - lb)
            falling = slope < 0
            beta = min(0.99, float((0.5 * m_lb[falling] / -slope[falling]).min(initial=1.0)))
        u = lb + beta * (inner - lb)
        margin = self.H @ u + c
        s = np.zeros(n) if hard else _centred_slack(margin, self.rho, MU0)
        t = self._constraints(u, s, c, hard)
        lam = MU0 / t
        w = self.cond.w
        if y0 is None or len(y0) != len(w):
            z, r = self._terms(u, z0)
            y0 = w * z / r
        if hard:
            lam[3 * n :] = 0.0
        else:  # the penalty's multipliers (~rho) load the inputs' bounds: start them balanced
            z, r = self._terms(u, z0)
            rest = self._mt @ (w * z / r) - self.H.T @ lam[:n]
            lam[n : 2 * n] = np.maximum(lam[n : 2 * n], rest)
            lam[2 * n : 3 * n] = np.maximum(lam[2 * n : 3 * n], -rest)
        return _Point(u, s, t, lam, np.clip(y0, -w, w))

    def _residual(self, pt: _Point, z0: np.ndarray, mu: float) -> tuple[np.ndarray, np.ndarray]:
        """Stationarity of the Lagrangian in U and in s."""
        n, lam = self.n, pt.lam
        z, r = self._terms(pt.u, z0, mu)
        grad = self._mt @ (self.cond.w * z / r)
        r_u = grad - self.H.T @ lam[:n] - lam[n : 2 * n] + lam[2 * n : 3 * n]
        r_s = self.rho - lam[:n] - lam[3 * n :]
        return r_u, r_s

    def _kkt(self, pt: _Point, z0: np.ndarray, mu: float, hard: bool) -> float:
        """The largest entry of the (barrier, for mu > 0) KKT residual."""
        n = self.n
        r_u, r_s = self._residual(pt, z0, mu)
        comp = pt.t * pt.lam - mu
        # IPOPT's scaling: large multipliers (the penalty's rho) make the stationarity's
        # rounding large too
        scale = max(1.0, float(pt.lam.max()) / 100.0)
        if hard:
            return max(float(np.abs(r_u).max()) / scale, float(np.abs(comp[: 3 * n]).max()))
        stat = max(float(np.abs(r_u).max()), float(np.abs(r_s).max())) / scale
        return max(stat, float(np.abs(comp).max()) / scale)

    def _barrier(self, u: np.ndarray, s: np.ndarray, c: np.ndarray, z0, mu, hard) -> float:
        """The barrier function, or inf outside the constraints' interior."""
        t = self._constraints(u, s, c, hard)
        if t.min() <= 0:
            return np.inf
        _z, r = self._terms(u, z0, mu)
        pen = 0.0 if hard else self.rho * float(s.sum())
        return float(self.cond.w @ r) + pen - mu * float(np.log(t).sum())

    def _hessian(self, pt: _Point, z0, sig: np.ndarray, mu: float, hard: bool) -> np.ndarray:
        """The reduced primal-dual Newton matrix in U (the slacks eliminated)."""
        n, w = self.n, self.cond.w
        z, r = self._terms(pt.u, z0, mu)
        dmat = np.maximum(w - pt.y * z / r, 0.0) / r  # CGM: the linearised dual equation
        sq = sig[:n]
        if not hard:  # the slack's row eliminated: Sq Ss / (Sq + Ss)
            sq = sq * sig[3 * n :] / (sq + sig[3 * n :])
        cost_rows = self._m_dense * np.sqrt(dmat[self._dense])[:, None]
        rows = np.vstack([cost_rows, self.H * np.sqrt(sq)[:, None]])
        k = rows.T @ rows
        diag = k.reshape(-1)[:: n + 1]
        diag += dmat[n : 2 * n] * self._u_scale2 + sig[n : 2 * n] + sig[2 * n : 3 * n]
        # an absolute ridge only: a relative one would scale with the barrier terms of inputs
        # pinned at a bound (1/t -> inf) and swamp the free inputs' curvature
        diag += 1e-12
        return k

    def _direction(self, pt: _Point, z0: np.ndarray, mu: float, hard: bool):
        """Newton step (du, ds) of the barrier problem and the barrier gradient along it."""
        n = self.n
        sig = pt.lam / pt.t
        mu_t = mu / pt.t
        z, r = self._terms(pt.u, z0, mu)
        grad = self._mt @ (self.cond.w * z / r)
        g_u = grad - self.H.T @ mu_t[:n] - mu_t[n : 2 * n] + mu_t[2 * n : 3 * n]
        rhs = -g_u
        g_s = np.zeros(n)
        if not hard:
            g_s = self.rho - mu_t[:n] - mu_t[3 * n :]
            rhs = rhs + self.H.T @ (sig[:n] / (sig[:n] + sig[3 * n :]) * g_s)
        k = self._hessian(pt, z0, sig, mu, hard)
        chol, info = lapack.dpotrf(k, lower=False, overwrite_a=True, clean=False)
        if info != 0:
            return None
        du, info = lapack.dpotrs(chol, rhs, lower=False)
        if info != 0:
            return None
        ds = np.zeros(n)
        if not hard:
            ds = -(g_s + sig[:n] * (self.H @ du)) / (sig[:n] + sig[3 * n :])
        slope = float(g_u @ du + g_s @ ds)
        return du, ds, slope, z, r

    def _step(self, pt: _Point, z0, c, mu: float, hard: bool) -> _Point | None:
        """One damped Newton step: fraction to the boundary, then Armijo on the barrier."""
        n = self.n
        found = self._direction(pt, z0, mu, hard)
        if found is None:
            return None
        du, ds, slope, z, r = found
        dt = np.concatenate([self.H @ du + ds, du, -du, ds])
        m = 3 * n if hard else 4 * n
        alpha = _to_boundary(pt.t[:m], dt[:m])
        f0 = self._barrier(pt.u, pt.s, c, z0, mu, hard)
        for _ in range(40):
            u, s = pt.u + alpha * du, pt.s + alpha * ds
            f1 = self._barrier(u, s, c, z0, mu, hard)
            if f1 <= f0 + ARMIJO * alpha * min(slope, 0.0):
                break
            alpha *= 0.5
        else:
            return None
        t = self._constraints(u, s, c, hard)
        sig = pt.lam / pt.t
        dlam = mu / pt.t - pt.lam - sig * dt
        lam = pt.lam + _to_boundary(pt.lam[:m], dlam[:m]) * dlam
        if hard:
            lam[3 * n :] = 0.0
        dmat = np.maximum(self.cond.w - pt.y * z / r, 0.0) / r
        z1 = self.cond.M @ u + z0
        y = np.clip(self.cond.w * z / r + dmat * (z1 - z), -self.cond.w, self.cond.w)
        return _Point(u, s, t, lam, y)

    def _result(self, pt: _Point, z0, hard, status, ok, it, wall) -> QPResult:
        n = self.n
        _z, r = self._terms(pt.u, z0)
        kkt = self._kkt(pt, z0, 0.0, hard)
        lam = pt.lam
        slack = np.zeros(n) if hard else pt.s
        box = lam[n : 2 * n] - lam[2 * n : 3 * n]
        w = self.cond.w
        y = w * _z / r
        return QPResult(pt.u, slack, lam[:n], box, y, float(w @ r), kkt, ok, status, it, wall)


def _centred_slack(margin: np.ndarray, rho: float, mu: float) -> np.ndarray:
    """The slack s > 0 [m] on the central path for a margin [m]: mu/(m + s) + mu/s = rho.

    Then the gap row and the slack's bound have duals mu/(m + s) and mu/s summing to the
    penalty rho, as stationarity in s asks. The positive root of rho s^2 + b s - mu m = 0,
    b = rho m - 2 mu, in the form without cancellation.
    """
    b = rho * margin - 2.0 * mu
    root = np.sqrt(b * b + 4.0 * rho * mu * margin)
    with np.errstate(divide="ignore", invalid="ignore"):
        small = 2.0 * mu * margin / (b + root)
    return np.where(b > 0, small, (root - b) / (2.0 * rho))


def _to_boundary(t: np.ndarray, dt: np.ndarray) -> float:
    """The largest step <= 1 keeping ``t + a dt`` above (1 - STEP_TO_BOUNDARY) t."""
    neg = dt < 0
    if not neg.any():
        return 1.0
    return min(1.0, STEP_TO_BOUNDARY * float((-t[neg] / dt[neg]).min()))


__all__ = ["GapQP", "QPResult"]
