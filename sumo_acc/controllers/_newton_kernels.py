"""The primal-dual projected Newton of the COM shooting problem, compiled with numba.

Two kernels run the iterations of :meth:`sumo_acc.controllers._condensed.CondensedProblem.solve`
(docs/mpc.md section "The Newton iteration"):

- :func:`dense_solve`: the same iterations on the dense condensed matrices (a port, kept to
  show the compiled iterates equal the numpy ones);
- :func:`riccati_solve`: the same iterations in state space, every product with the condensed
  matrices replaced by a forward or backward sweep over the horizon and the Newton system solved
  by a Riccati recursion (docs/mpc.md section "The Newton step by a Riccati recursion"): O(n)
  work per iteration instead of O(n^3).

This module imports numba, so import it only when a compiled solver is built (the package and
the controller registry must not pay numba's import at start-up). ``cache=True`` keeps the
machine code on disk (numba's cache next to this file, or ``NUMBA_CACHE_DIR``), so worker
processes load it instead of compiling. Every kernel is also callable as plain Python through
``kernel.py_func`` (the helpers are ``register_jitable``: plain functions in Python, inlined
when compiled), which runs the same source uncompiled for tests and debugging.

Status codes returned by both kernels: see :data:`STATUS`.
"""

from __future__ import annotations

import ctypes

import numpy as np
from llvmlite import ir
from numba import njit
from numba.core import types
from numba.extending import intrinsic, overload, register_jitable

from sumo_acc.controllers._lapack import address

# Index = status code returned by the kernels; value = (status text, success).
STATUS = (
    ("converged", True),
    ("stalled", True),
    ("line search failed", False),
    ("iteration limit", False),
)
_CONVERGED, _STALLED, _LS_FAILED, _ITER_LIMIT = 0, 1, 2, 3
_IDLE_STEPS = 5  # riccati_nd_solve: steps without progress before it gives up


@register_jitable
def _box(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    return np.minimum(np.maximum(x, lo), hi)


# The routines the numpy version reaches through ``@`` and scipy.linalg.lapack, called with the
# arguments numpy passes, so the dense port's iterates are bitwise those of the numpy code.
# They are passed to the kernel as arguments (numba would not cache code with a global
# pointer), as plain addresses: the dispatcher types a tuple of ctypes functions slowly, at
# every call (longer than a warm-started solve at n = 50), a tuple of integers at once.
BLAS_LAPACK = (
    address("blas", "dgemv"),
    address("blas", "ddot"),
    address("blas", "dsyrk"),
    address("lapack", "dpotrf"),
    address("lapack", "dpotrs"),
)


def _ccall(addr: int, args: tuple) -> None:
    """Call the C routine at ``addr`` with the pointer arguments ``args`` (addresses).

    This is the plain-Python path (``py_func``, through ctypes); compiled code calls the
    address directly (:func:`_call_address`).
    """
    ctypes.CFUNCTYPE(None, *([ctypes.c_void_p] * len(args)))(addr)(*args)


def _ccall_double(addr: int, args: tuple) -> float:
    """:func:`_ccall` for a routine that returns a double."""
    fn = ctypes.CFUNCTYPE(ctypes.c_double, *([ctypes.c_void_p] * len(args)))(addr)
    return float(fn(*args))


def _call_address(returns_double: bool) -> object:
    """An intrinsic calling a C routine by address with pointer arguments given as integers."""

    @intrinsic
    def call(typingctx, addr, args):  # noqa: ARG001 - numba's intrinsic signature
        n = len(args)
        sig = (types.float64 if returns_double else types.void)(addr, args)

        def codegen(context, builder, signature, llargs):
            ptr = ir.IntType(8).as_pointer()
            result = ir.DoubleType() if returns_double else ir.VoidType()
            fn = builder.inttoptr(llargs[0], ir.FunctionType(result, [ptr] * n).as_pointer())
            values = [builder.inttoptr(builder.extract_value(llargs[1], i), ptr) for i in range(n)]
            out = builder.call(fn, values)
            return out if returns_double else context.get_dummy_value()

        return sig, codegen

    return call


_call_void, _call_double = _call_address(False), _call_address(True)


@overload(_ccall)
def _ccall_compiled(addr, args):  # noqa: ARG001 - numba's overload signature
    return lambda addr, args: _call_void(addr, args)


@overload(_ccall_double)
def _ccall_double_compiled(addr, args):  # noqa: ARG001 - numba's overload signature
    return lambda addr, args: _call_double(addr, args)


@register_jitable
def _scalars():
    """Fortran pass-by-reference arguments: (chars N T U L, ints, doubles 1 0, info)."""
    chars = np.array([ord("N"), ord("T"), ord("U"), ord("L")], dtype=np.uint8)
    return chars, np.zeros(4, dtype=np.int32), np.array([1.0, 0.0])


@register_jitable
def _dot(ddot, sc, x, y) -> float:
    """Return x @ y, as numpy computes it (ddot)."""
    ints = sc[1]
    ints[0], ints[2] = x.size, 1
    args = (
        ints[0:].ctypes.data,
        x.ctypes.data,
        ints[2:].ctypes.data,
        y.ctypes.data,
        ints[2:].ctypes.data,
    )
    return _ccall_double(ddot, args)


@register_jitable
def _matvec(gemv, sc, mat, x, y, trans_rows: bool) -> None:
    """Write mat @ x (trans_rows) or mat.T @ x for C-ordered mat into ``y``, as numpy calls dgemv.

    ``y``: preallocated and contiguous.
    """
    chars, ints, ones = sc
    rows, cols = mat.shape
    ints[0], ints[1], ints[2] = cols, rows, 1
    c = chars[1:] if trans_rows else chars[:1]
    _ccall(
        gemv,
        (
            c.ctypes.data,
            ints[0:].ctypes.data,
            ints[1:].ctypes.data,
            ones.ctypes.data,
            mat.ctypes.data,
            ints[0:].ctypes.data,
            x.ctypes.data,
            ints[2:].ctypes.data,
            ones[1:].ctypes.data,
            y.ctypes.data,
            ints[2:].ctypes.data,
        ),
    )


@register_jitable
def _clip(x: float, lo: float, hi: float) -> float:
    """np.minimum(np.maximum(x, lo), hi) for one number (NaN stays NaN, as in numpy)."""
    v = x if (x >= lo or x != x) else lo
    return v if (v <= hi or v != v) else hi


@register_jitable
def _terms(gemv, sc, M, u, c, eps, z, r) -> None:
    """Fill z = M @ u + c and r = sqrt(z * z + eps), in numpy's order of operations."""
    _matvec(gemv, sc, M, u, z, True)
    for i in range(z.size):
        z[i] = z[i] + c[i]
        r[i] = np.sqrt(z[i] * z[i] + eps)


@register_jitable
def _dense_system(lib, sc, m_dense, dense_rows, u_scale2, dmat, idx, k, ws):
    """The ridged reduced Hessian M_F^T diag(dmat) M_F of the first ``k`` free inputs ``idx``.

    As CondensedProblem._newton_direction builds it (the Gram matrix of the dense blocks scaled
    by sqrt(dmat), by dsyrk, plus the input rows' diagonal and the ridge), in the workspace
    ``ws`` (:func:`_workspace`); returns it as a (k, k) view.
    """
    n = dmat.size // 3
    rows = dense_rows.size
    srow, bbuf, hbuf = ws[0], ws[1], ws[2]
    for i in range(rows):
        srow[i] = np.sqrt(dmat[dense_rows[i]])
    b = bbuf[: rows * k].reshape((rows, k))
    for i in range(rows):
        s = srow[i]
        for j in range(k):
            b[i, j] = m_dense[i, idx[j]] * s
    h = hbuf[: k * k].reshape((k, k))
    _gram(lib[2], sc, b, h)
    hmax = -np.inf
    for i in range(k):
        h[i, i] += dmat[n + idx[i]] * u_scale2
        hmax = max(hmax, h[i, i])
    ridge = 1e-12 + 1e-12 * hmax
    for i in range(k):
        h[i, i] += ridge
    return h


@register_jitable
def _dense_direction_into(lib, sc, m_dense, dense_rows, u_scale2, dmat, idx, k, grad, d, ws):
    """Write -(M_F^T diag(dmat) M_F)^-1 grad_F into d_F (unchanged, -grad_F, if it fails)."""
    h = _dense_system(lib, sc, m_dense, dense_rows, u_scale2, dmat, idx, k, ws)
    g = ws[3][:k]
    for j in range(k):
        g[j] = grad[idx[j]]
    if _cholesky_solve(lib[3], lib[4], sc, h, g):
        for j in range(k):
            d[idx[j]] = -g[j]


@register_jitable
def _gram(dsyrk, sc, b, h) -> None:
    """Write b.T @ b into the preallocated (m, m) ``h`` as numpy computes it.

    dsyrk into one triangle, then mirrored.
    """
    chars, ints, ones = sc
    k, m = b.shape
    ints[0], ints[1] = m, k
    _ccall(
        dsyrk,
        (
            chars[3:].ctypes.data,
            chars[:1].ctypes.data,
            ints[0:].ctypes.data,
            ints[1:].ctypes.data,
            ones.ctypes.data,
            b.ctypes.data,
            ints[0:].ctypes.data,
            ones[1:].ctypes.data,
            h.ctypes.data,
            ints[0:].ctypes.data,
        ),
    )
    for i in range(m):
        for j in range(i + 1, m):
            h[j, i] = h[i, j]


@register_jitable
def _cholesky_solve(potrf, potrs, sc, h, g) -> bool:
    """Solve h s = g by LAPACK dpotrf/dpotrs ('U'), as scipy.linalg.lapack does; False if failed.

    Overwrites ``h`` with its factor and ``g`` with s.
    """
    chars, ints, _ = sc
    ints[0], ints[1], ints[3] = g.size, 1, 0
    args = (
        chars[2:].ctypes.data,
        ints[0:].ctypes.data,
        h.ctypes.data,
        ints[0:].ctypes.data,
        ints[3:].ctypes.data,
    )
    _ccall(potrf, args)
    if ints[3] != 0:
        return False
    _ccall(
        potrs,
        (
            chars[2:].ctypes.data,
            ints[0:].ctypes.data,
            ints[1:].ctypes.data,
            h.ctypes.data,
            ints[0:].ctypes.data,
            g.ctypes.data,
            ints[0:].ctypes.data,
            ints[3:].ctypes.data,
        ),
    )
    return ints[3] == 0


@register_jitable
def _workspace(n: int):
    """The dense iteration's buffers, allocated once per solve.

    (sqrt rows, B, H, rhs, then n-vectors u_new, grad, d, du, then 3n-vectors z, r, z_new,
    r_new, q, dmat, y, and the free inputs' indices).
    """
    return (
        np.empty(2 * n),
        np.empty(2 * n * n),
        np.empty(n * n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(3 * n),
        np.empty(n, dtype=np.int64),
    )


@register_jitable
def _residual_and_free(u, grad, lb, ub, d, idx):
    """The projected-gradient residual, d = -grad, and the free inputs; (res, their count).

    The active set and residual of CondensedProblem._projected_direction and solve.
    """
    n = u.size
    res = 0.0
    for i in range(n):
        pg = abs(u[i] - _clip(u[i] - grad[i], lb[i], ub[i]))
        if not pg <= res:  # keeps a NaN, as numpy's max does
            res = pg
    act_tol = min(1e-3, res)
    k = 0
    for i in range(n):
        g = grad[i]
        d[i] = -g
        if not ((u[i] <= lb[i] + act_tol and g > 0) or (u[i] >= ub[i] - act_tol and g < 0)):
            idx[k] = i
            k += 1
    return res, k


@register_jitable
def _arc_search(lib, sc, M, c, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new, du):
    """Armijo backtracking on the projection arc, as CondensedProblem._arc_search; (f, found)."""
    alpha = 1.0
    for _ in range(60):
        for i in range(u.size):
            u_new[i] = _clip(u[i] + alpha * d[i], lb[i], ub[i])
            du[i] = u[i] - u_new[i]
        _terms(lib[0], sc, M, u_new, c, eps, z_new, r_new)
        f_new = _dot(lib[1], sc, w, r_new)
        decrease = _dot(lib[1], sc, grad, du)
        if f - f_new >= 1e-4 * decrease and f_new <= f:
            return f_new, True
        alpha *= 0.5
    return f, False


@register_jitable
def _dense_iterate(
    M, c, w, lb, ub, m_dense, dense_rows, u_scale2, eps, tol, max_iter, u0, y0, lib, ric
):
    """The iterations of CondensedProblem.solve; (U, y, status code, iterations, f).

    Every floating-point operation is the numpy version's, in its order, on preallocated
    buffers; ``y0`` of size 0 means no dual warm start. ``ric`` = (A, B, scales) computes the
    Newton step by the refined Riccati recursion (:func:`_refined_riccati_into`) instead of the
    Cholesky; empty arrays: the Cholesky (the numpy version, bitwise).
    """
    n = u0.size
    sc = _scalars()
    ws = _workspace(n)
    u_new, grad, d, du = ws[4], ws[5], ws[6], ws[7]
    z, r, z_new, r_new, q, dmat, y, idx = (
        ws[8],
        ws[9],
        ws[10],
        ws[11],
        ws[12],
        ws[13],
        ws[14],
        ws[15],
    )
    u = np.empty(n)
    for i in range(n):
        u[i] = _clip(u0[i], lb[i], ub[i])
    _terms(lib[0], sc, M, u, c, eps, z, r)
    f = _dot(lib[1], sc, w, r)
    for i in range(3 * n):
        q[i] = w[i] * z[i] / r[i]
        y[i] = _clip(y0[i], -w[i], w[i]) if y0.size > 0 else q[i]
    for it in range(max_iter):
        _matvec(lib[0], sc, M, q, grad, False)
        res, k = _residual_and_free(u, grad, lb, ub, d, idx)
        if res < tol:
            return u, q, _CONVERGED, it, f
        for i in range(3 * n):
            dmat[i] = (w[i] - y[i] * z[i] / r[i]) / r[i]
        if k > 0 and ric[0].size > 0:
            _refined_riccati_into(lib[0], sc, M, ric, dmat, idx, k, grad, d)
        elif k > 0:
            _dense_direction_into(lib, sc, m_dense, dense_rows, u_scale2, dmat, idx, k, grad, d, ws)
        f_new, found = _arc_search(
            lib, sc, M, c, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new, du
        )
        if not found:
            return u, q, _STALLED if res < 1e3 * tol else _LS_FAILED, it, f
        if f - f_new <= 1e-15 * abs(f) and res < 1e3 * tol:
            for i in range(3 * n):
                q[i] = w[i] * z_new[i] / r_new[i]
            return u_new, q, _STALLED, it + 1, f_new
        for i in range(3 * n):
            y[i] = _clip(q[i] + dmat[i] * (z_new[i] - z[i]), -w[i], w[i])
            q[i] = w[i] * z_new[i] / r_new[i]
        u, u_new, z, z_new, r, r_new, f = u_new, u, z_new, z, r_new, r, f_new
    return u, y, _ITER_LIMIT, max_iter, f


@njit(cache=True)
def dense_solve(
    M, c, w, lb, ub, m_dense, dense_rows, u_scale2, eps, tol, max_iter, u0, y0, have_y, lib, ric
):
    """CondensedProblem.solve on the dense matrices; returns (U, y, status code, iterations, f).

    ``c`` = C x0; ``y0`` is used only if ``have_y``; ``lib`` = :data:`BLAS_LAPACK`; ``ric``:
    see :func:`_dense_iterate` (empty: the Cholesky step). With the Cholesky step every
    operation is the numpy version's, in its order, so the iterates are bitwise the same.
    """
    y = y0 if have_y else y0[:0]
    return _dense_iterate(
        M, c, w, lb, ub, m_dense, dense_rows, u_scale2, eps, tol, max_iter, u0, y, lib, ric
    )


@njit(cache=True)
def dense_step(M, C, m_dense, dense_rows, consts, x0, offset, u0, y0, lib, ric):
    """One receding-horizon step of the dense method: the whole MPC solve in one call.

    c = C x0 (+ ``offset`` unless it is empty) as numpy computes it, the iterations of
    :func:`dense_solve` from the warm start (``u0``, ``y0``; an empty ``y0``: none), then the
    warm start of the next step (the plan and each block of duals shifted by one step, as
    NewtonShooting.shifted). ``consts`` = [w (3n), lb (n), ub (n), u_scale2, eps, tol,
    max_iter]; ``ric``: the Newton step (:func:`_dense_iterate`). Returns (U, y, status code,
    iterations, f, next U, next y, U finite).
    """
    n = u0.size
    w, lb, ub = consts[: 3 * n], consts[3 * n : 4 * n], consts[4 * n : 5 * n]
    u_scale2, eps, tol, max_iter = (
        consts[5 * n],
        consts[5 * n + 1],
        consts[5 * n + 2],
        consts[5 * n + 3],
    )
    c = np.empty(3 * n)
    _matvec(lib[0], _scalars(), C, x0, c, True)
    if offset.size > 0:
        for i in range(3 * n):
            c[i] = c[i] + offset[i]
    u, y, code, it, f = _dense_iterate(
        M, c, w, lb, ub, m_dense, dense_rows, u_scale2, eps, tol, int(max_iter), u0, y0, lib, ric
    )
    u_next, y_next = np.empty(n), np.empty(3 * n)
    finite = True
    for k in range(n):
        j = min(k + 1, n - 1)
        u_next[k] = u[j]
        finite = finite and np.isfinite(u[k])
        for b in range(3):
            y_next[b * n + k] = y[b * n + j]
    return u, y, code, it, f, u_next, y_next, finite


@register_jitable
def _rollout(a, b, x0, u, sc, w, eps, z, r) -> float:
    """Fill z = M U + C x0 by simulating x_{k+1} = A x_k + B u_k and r = sqrt(z^2 + eps).

    Returns the cost sum_i w_i r_i.

    ``sc`` = (1/e_nmax, 1/u_min, 1/(tau j_max)): z_k = (e_k/e_nmax, u_k/u_min, j_k/j_max).
    """
    n = u.size
    e, v, acc = x0[0], x0[1], x0[2]
    f = 0.0
    for k in range(n):
        uk = u[k]
        z[k] = e * sc[0]
        z[n + k] = uk * sc[1]
        z[2 * n + k] = (uk - acc) * sc[2]
        for i in (k, n + k, 2 * n + k):
            r[i] = np.sqrt(z[i] * z[i] + eps)
            f += w[i] * r[i]
        e, v, acc = (
            a[0, 0] * e + a[0, 1] * v + a[0, 2] * acc + b[0] * uk,
            a[1, 0] * e + a[1, 1] * v + a[1, 2] * acc + b[1] * uk,
            a[2, 0] * e + a[2, 1] * v + a[2, 2] * acc + b[2] * uk,
        )
    return f


@register_jitable
def _adjoint(a, b, q, sc, grad) -> None:
    """Fill grad = M^T q by the adjoint sweep of docs/mpc.md (section "The problem")."""
    n = grad.size
    l0, l1, l2 = 0.0, 0.0, 0.0
    for k in range(n - 1, -1, -1):
        qj = q[2 * n + k]
        grad[k] = sc[1] * q[n + k] + sc[2] * qj + b[0] * l0 + b[1] * l1 + b[2] * l2
        l0, l1, l2 = (
            a[0, 0] * l0 + a[1, 0] * l1 + a[2, 0] * l2 + sc[0] * q[k],
            a[0, 1] * l0 + a[1, 1] * l1 + a[2, 1] * l2,
            a[0, 2] * l0 + a[1, 2] * l1 + a[2, 2] * l2 - sc[2] * qj,
        )


@register_jitable
def _congruence(a: np.ndarray, p00, p01, p02, p11, p12, p22):
    """The upper triangle of A^T P A for symmetric 3x3 P given by its upper triangle.

    Scalar code: the sweeps are latency-bound, and independent scalar chains let the CPU
    overlap them where loops over 3x3 arrays would serialise.
    """
    a00, a01, a02 = a[0, 0], a[0, 1], a[0, 2]
    a10, a11, a12 = a[1, 0], a[1, 1], a[1, 2]
    a20, a21, a22 = a[2, 0], a[2, 1], a[2, 2]
    # T = P A, column by column
    t00 = p00 * a00 + p01 * a10 + p02 * a20
    t10 = p01 * a00 + p11 * a10 + p12 * a20
    t20 = p02 * a00 + p12 * a10 + p22 * a20
    t01 = p00 * a01 + p01 * a11 + p02 * a21
    t11 = p01 * a01 + p11 * a11 + p12 * a21
    t21 = p02 * a01 + p12 * a11 + p22 * a21
    t02 = p00 * a02 + p01 * a12 + p02 * a22
    t12 = p01 * a02 + p11 * a12 + p12 * a22
    t22 = p02 * a02 + p12 * a12 + p22 * a22
    return (
        a00 * t00 + a10 * t10 + a20 * t20,
        a00 * t01 + a10 * t11 + a20 * t21,
        a00 * t02 + a10 * t12 + a20 * t22,
        a01 * t01 + a11 * t11 + a21 * t21,
        a01 * t02 + a11 * t12 + a21 * t22,
        a02 * t02 + a12 * t12 + a22 * t22,
    )


@register_jitable
def _ridge(a: np.ndarray, b: np.ndarray, sc: np.ndarray, dmat: np.ndarray, free: np.ndarray):
    """The dense solver's ridge 1e-12 (1 + max diag H_FF), diag H by a backward sweep.

    diag H_kk = R_k + B^T W_{k+1} B with W_k = Q_k + A^T W_{k+1} A, W_n = 0 (docs/mpc.md).
    """
    n = free.size
    b0, b1, b2 = b[0], b[1], b[2]
    w00, w01, w02, w11, w12, w22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    hmax = -np.inf
    for k in range(n - 1, -1, -1):
        if free[k]:
            bwb = (
                b0 * (w00 * b0 + 2.0 * (w01 * b1 + w02 * b2))
                + b1 * (w11 * b1 + 2.0 * w12 * b2)
                + b2 * w22 * b2
            )
            hmax = max(hmax, sc[1] ** 2 * dmat[n + k] + sc[2] ** 2 * dmat[2 * n + k] + bwb)
        w00, w01, w02, w11, w12, w22 = _congruence(a, w00, w01, w02, w11, w12, w22)
        w00 += sc[0] ** 2 * dmat[k]
        w22 += sc[2] ** 2 * dmat[2 * n + k]
    return 1e-12 + 1e-12 * hmax


@register_jitable
def _riccati_direction(
    a: np.ndarray,
    b: np.ndarray,
    sc: np.ndarray,
    dmat: np.ndarray,
    q: np.ndarray,
    free: np.ndarray,
    d: np.ndarray,
) -> bool:
    """Write the Newton step of the free inputs into ``d``; False if the recursion breaks down.

    Backward Riccati sweep on the stage quadratics of docs/mpc.md, with the active inputs held
    at zero, then a forward sweep for the step; equal to the dense reduced Newton system.
    """
    return _riccati_sweeps(a, b, sc, dmat, q, q[:0], _ridge(a, b, sc, dmat, free), free, d)


@register_jitable
def _riccati_sweeps(a, b, sc, dmat, q, g, ridge, free, d) -> bool:
    """:func:`_riccati_direction` for the linear terms of ``q``, or of ``g`` if ``q`` is empty.

    With ``q`` (3n) the stage linear terms are those of docs/mpc.md; with ``g`` (n) they are
    g_k on the inputs and none on the states, so the step solves (H_FF + ridge I) d_F = -g_F for
    any right-hand side (the refined step of :func:`_refined_riccati_into`).
    """
    n = free.size
    use_q = q.size > 0
    ce2, cu2, cj2 = sc[0] ** 2, sc[1] ** 2, sc[2] ** 2
    b0, b1, b2 = b[0], b[1], b[2]
    p00, p01, p02, p11, p12, p22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    v0, v1, v2 = 0.0, 0.0, 0.0  # the value function's linear term p_{k+1}
    gain = np.zeros((n, 3))
    ff = np.zeros(n)
    for k in range(n - 1, -1, -1):
        dj, qj = dmat[2 * n + k], (q[2 * n + k] if use_q else 0.0)
        s00, s01, s02, s11, s12, s22 = _congruence(a, p00, p01, p02, p11, p12, p22)
        t0 = a[0, 0] * v0 + a[1, 0] * v1 + a[2, 0] * v2
        t1 = a[0, 1] * v0 + a[1, 1] * v1 + a[2, 1] * v2
        t2 = a[0, 2] * v0 + a[1, 2] * v1 + a[2, 2] * v2
        if free[k]:
            pb0 = p00 * b0 + p01 * b1 + p02 * b2
            pb1 = p01 * b0 + p11 * b1 + p12 * b2
            pb2 = p02 * b0 + p12 * b1 + p22 * b2
            ruu = cu2 * dmat[n + k] + cj2 * dj + ridge + b0 * pb0 + b1 * pb1 + b2 * pb2
            if not ruu > 0.0:  # also catches NaN
                return False
            if use_q:
                ru = sc[1] * q[n + k] + sc[2] * qj + b0 * v0 + b1 * v1 + b2 * v2
            else:
                ru = g[k] + b0 * v0 + b1 * v1 + b2 * v2
            h0 = a[0, 0] * pb0 + a[1, 0] * pb1 + a[2, 0] * pb2
            h1 = a[0, 1] * pb0 + a[1, 1] * pb1 + a[2, 1] * pb2
            h2 = a[0, 2] * pb0 + a[1, 2] * pb1 + a[2, 2] * pb2 - cj2 * dj
            g0, g1, g2, fk = -h0 / ruu, -h1 / ruu, -h2 / ruu, -ru / ruu
            gain[k, 0], gain[k, 1], gain[k, 2], ff[k] = g0, g1, g2, fk
            s00, s01, s02 = s00 + g0 * h0, s01 + g0 * h1, s02 + g0 * h2
            s11, s12, s22 = s11 + g1 * h1, s12 + g1 * h2, s22 + g2 * h2
            t0, t1, t2 = t0 + h0 * fk, t1 + h1 * fk, t2 + h2 * fk
        p00, p01, p02, p11, p12, p22 = s00 + ce2 * dmat[k], s01, s02, s11, s12, s22 + cj2 * dj
        if use_q:
            v0, v1, v2 = t0 + sc[0] * q[k], t1, t2 - sc[2] * qj
        else:
            v0, v1, v2 = t0, t1, t2
    x0, x1, x2 = 0.0, 0.0, 0.0
    for k in range(n):
        du = 0.0
        if free[k]:
            du = ff[k] + gain[k, 0] * x0 + gain[k, 1] * x1 + gain[k, 2] * x2
            d[k] = du
        x0, x1, x2 = (
            a[0, 0] * x0 + a[0, 1] * x1 + a[0, 2] * x2 + b0 * du,
            a[1, 0] * x0 + a[1, 1] * x1 + a[1, 2] * x2 + b1 * du,
            a[2, 0] * x0 + a[2, 1] * x1 + a[2, 2] * x2 + b2 * du,
        )
    return True


@register_jitable
def _refined_riccati_into(gemv, sc, M, ric, dmat, idx, k, grad, d) -> None:
    """Write -(H_FF + ridge I)^-1 grad_F into d_F by the Riccati recursion (unchanged if it fails).

    The step of the ``"dense-riccati"`` method (docs/mpc.md section "The refined Riccati
    step"): the recursion on the dense iteration's own gradient, then one step of iterative
    refinement whose residual is formed with the condensed matrix M (two dgemv), since the
    recursion alone is less accurate than the Cholesky (its Riccati matrices grow along the
    horizon). ``ric`` = (A, B, (1/e_nmax, 1/u_min, 1/(tau j_max))).
    """
    a, b, scr = ric
    n = grad.size
    free = np.zeros(n, dtype=np.bool_)
    for j in range(k):
        free[idx[j]] = True
    ridge = _ridge(a, b, scr, dmat, free)
    step, corr, hs, mz = np.zeros(n), np.zeros(n), np.empty(n), np.empty(3 * n)
    if not _riccati_sweeps(a, b, scr, dmat, dmat[:0], grad, ridge, free, step):
        return
    _matvec(gemv, sc, M, step, mz, True)  # M s (s = 0 on the active inputs)
    for i in range(3 * n):
        mz[i] *= dmat[i]
    _matvec(gemv, sc, M, mz, hs, False)  # M^T D M s
    for j in range(n):  # grad + (H + ridge I) s: the correction solves H e = -(that)
        hs[j] = grad[j] + hs[j] + ridge * step[j] if free[j] else 0.0
    if _riccati_sweeps(a, b, scr, dmat, dmat[:0], hs, ridge, free, corr):
        for j in range(n):
            step[j] += corr[j]
    for j in range(k):
        d[idx[j]] = step[idx[j]]


@register_jitable
def _stationarity(u, grad, lb, ub, free, d) -> float:
    """Projected-gradient residual; marks the free inputs and sets d = -grad (all in one pass)."""
    n = u.size
    res = 0.0
    for k in range(n):
        pg = abs(u[k] - min(max(u[k] - grad[k], lb[k]), ub[k]))
        if not pg <= res:  # keeps a NaN, as numpy's max does
            res = pg
    act_tol = min(1e-3, res)
    for k in range(n):
        g = grad[k]
        free[k] = not ((u[k] <= lb[k] + act_tol and g > 0) or (u[k] >= ub[k] - act_tol and g < 0))
        d[k] = -g
    return res


@register_jitable
def _line_search(a, b, x0, sc, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new):
    """Armijo backtracking on the projection arc; returns (f_new, found)."""
    n = u.size
    alpha = 1.0
    for _ in range(60):
        decrease = 0.0
        for k in range(n):
            u_new[k] = min(max(u[k] + alpha * d[k], lb[k]), ub[k])
            decrease += grad[k] * (u[k] - u_new[k])
        f_new = _rollout(a, b, x0, u_new, sc, w, eps, z_new, r_new)
        if f - f_new >= 1e-4 * decrease and f_new <= f:
            return f_new, True
        alpha *= 0.5
    return f, False


@njit(cache=True)
def riccati_solve(a, b, x0, sc, w, lb, ub, eps, tol, max_iter, u0, y0, have_y):
    """The iterations of :func:`dense_solve` in state space (docs/mpc.md); same returns.

    ``a``, ``b``: the discrete COM (3x3, 3); ``sc`` = (1/e_nmax, 1/u_min, 1/(tau j_max)).
    Elementwise work is written as fused loops over preallocated buffers: at n = 50 numpy-style
    temporaries cost more than the arithmetic.
    """
    n = u0.size
    u, u_new, grad, d = _box(u0, lb, ub), np.empty(n), np.empty(n), np.empty(n)
    z, r, z_new, r_new = np.empty(3 * n), np.empty(3 * n), np.empty(3 * n), np.empty(3 * n)
    q, dmat, free = np.empty(3 * n), np.empty(3 * n), np.empty(n, dtype=np.bool_)
    f = _rollout(a, b, x0, u, sc, w, eps, z, r)
    y = _box(y0, -w, w) if have_y else w * z / r
    for it in range(max_iter):
        for i in range(3 * n):
            q[i] = w[i] * z[i] / r[i]
            dmat[i] = (w[i] - y[i] * z[i] / r[i]) / r[i]
        _adjoint(a, b, q, sc, grad)
        res = _stationarity(u, grad, lb, ub, free, d)
        if res < tol:
            return u, q, _CONVERGED, it, f
        # d keeps the gradient step on the active inputs (and if the recursion breaks down)
        _riccati_direction(a, b, sc, dmat, q, free, d)
        f_new, found = _line_search(
            a, b, x0, sc, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new
        )
        if not found:
            return u, q, _STALLED if res < 1e3 * tol else _LS_FAILED, it, f
        if f - f_new <= 1e-15 * abs(f) and res < 1e3 * tol:
            return u_new, w * z_new / r_new, _STALLED, it + 1, f_new
        for i in range(3 * n):
            y[i] = min(max(q[i] + dmat[i] * (z_new[i] - z[i]), -w[i]), w[i])
        u, u_new, z, z_new, r, r_new, f = u_new, u, z_new, z, r_new, r, f_new
    return u, y, _ITER_LIMIT, max_iter, f


# The same iterations for a state of any dimension nx: the COM with its command buffer under an
# actuation delay (docs/mpc.md section "Actuation delay"). The cost reads e = x[0] and a = x[2]
# only, so every stage quadratic is the 3-state one padded with zeros; the 3-state kernels above
# stay as they are (they are the nominal MPC's and IPO's, and their rounding is tested).


@register_jitable
def _affine_nd(a, b, x, u, out) -> None:
    """Write A x + B u into ``out`` for a state of any dimension (no allocation)."""
    nx = x.size
    for i in range(nx):
        s = b[i] * u
        for j in range(nx):
            s += a[i, j] * x[j]
        out[i] = s


@register_jitable
def _rollout_nd(a, b, x0, u, sc, w, eps, z, r) -> float:
    """:func:`_rollout` for the buffered state; returns the cost."""
    n = u.size
    x, nxt = x0.copy(), np.empty(x0.size)
    f = 0.0
    for k in range(n):
        uk = u[k]
        z[k] = x[0] * sc[0]
        z[n + k] = uk * sc[1]
        z[2 * n + k] = (uk - x[2]) * sc[2]
        for i in (k, n + k, 2 * n + k):
            r[i] = np.sqrt(z[i] * z[i] + eps)
            f += w[i] * r[i]
        _affine_nd(a, b, x, uk, nxt)
        x, nxt = nxt, x
    return f


@register_jitable
def _adjoint_nd(a, b, q, sc, grad) -> None:
    """:func:`_adjoint` for the buffered state: grad = M^T q."""
    n, nx = grad.size, b.size
    lam, nxt = np.zeros(nx), np.empty(nx)
    for k in range(n - 1, -1, -1):
        qj = q[2 * n + k]
        s = sc[1] * q[n + k] + sc[2] * qj
        for i in range(nx):
            s += b[i] * lam[i]
        grad[k] = s
        for j in range(nx):
            t = 0.0
            for i in range(nx):
                t += a[i, j] * lam[i]
            nxt[j] = t
        nxt[0] += sc[0] * q[k]
        nxt[2] -= sc[2] * qj
        lam, nxt = nxt, lam


@register_jitable
def _congruence_nd(a, p, out) -> None:
    """Write A^T P A (P symmetric) into ``out``."""
    nx = a.shape[0]
    t = np.zeros((nx, nx))
    for i in range(nx):
        for j in range(nx):
            s = 0.0
            for m in range(nx):
                s += p[i, m] * a[m, j]
            t[i, j] = s
    for i in range(nx):
        for j in range(nx):
            s = 0.0
            for m in range(nx):
                s += a[m, i] * t[m, j]
            out[i, j] = s


@register_jitable
def _quad_nd(p, x, y) -> float:
    """x^T P y."""
    s = 0.0
    for i in range(x.size):
        for j in range(y.size):
            s += x[i] * p[i, j] * y[j]
    return s


@register_jitable
def _ridge_nd(a, b, sc, dmat, free) -> float:
    """:func:`_ridge` for the buffered state."""
    n, nx = free.size, b.size
    wm, nxt = np.zeros((nx, nx)), np.zeros((nx, nx))
    hmax = -np.inf
    for k in range(n - 1, -1, -1):
        if free[k]:
            hk = sc[1] ** 2 * dmat[n + k] + sc[2] ** 2 * dmat[2 * n + k] + _quad_nd(wm, b, b)
            hmax = max(hmax, hk)
        _congruence_nd(a, wm, nxt)
        nxt[0, 0] += sc[0] ** 2 * dmat[k]
        nxt[2, 2] += sc[2] ** 2 * dmat[2 * n + k]
        wm, nxt = nxt, wm
    return 1e-12 + 1e-12 * hmax


@register_jitable
def _riccati_direction_nd(a, b, sc, dmat, q, free, d) -> bool:
    """:func:`_riccati_direction` for the buffered state (docs/mpc.md); False on breakdown."""
    n, nx = free.size, b.size
    ridge = _ridge_nd(a, b, sc, dmat, free)
    pm, sm = np.zeros((nx, nx)), np.zeros((nx, nx))
    v, t, pb, h = np.zeros(nx), np.zeros(nx), np.zeros(nx), np.zeros(nx)
    gain, ff = np.zeros((n, nx)), np.zeros(n)
    for k in range(n - 1, -1, -1):
        dj, qj = dmat[2 * n + k], q[2 * n + k]
        _congruence_nd(a, pm, sm)
        for j in range(nx):
            s = 0.0
            for i in range(nx):
                s += a[i, j] * v[i]
            t[j] = s
        if free[k]:
            for i in range(nx):
                s = 0.0
                for j in range(nx):
                    s += pm[i, j] * b[j]
                pb[i] = s
            ruu = sc[1] ** 2 * dmat[n + k] + sc[2] ** 2 * dj + ridge + np.dot(b, pb)
            if not ruu > 0.0:  # also catches NaN
                return False
            ru = sc[1] * q[n + k] + sc[2] * qj + np.dot(b, v)
            for j in range(nx):
                s = 0.0
                for i in range(nx):
                    s += a[i, j] * pb[i]
                h[j] = s
            h[2] -= sc[2] ** 2 * dj
            fk = -ru / ruu
            ff[k] = fk
            for i in range(nx):
                gain[k, i] = -h[i] / ruu
                t[i] += h[i] * fk
                for j in range(nx):
                    sm[i, j] += gain[k, i] * h[j]
        pm, sm = sm, pm
        pm[0, 0] += sc[0] ** 2 * dmat[k]
        pm[2, 2] += sc[2] ** 2 * dj
        v, t = t, v
        v[0] += sc[0] * q[k]
        v[2] -= sc[2] * qj
    x, nxt = np.zeros(nx), np.empty(nx)
    for k in range(n):
        du = 0.0
        if free[k]:
            du = ff[k] + np.dot(gain[k], x)
            d[k] = du
        _affine_nd(a, b, x, du, nxt)
        x, nxt = nxt, x
    return True


@register_jitable
def _line_search_nd(a, b, x0, sc, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new):
    """:func:`_line_search` with :func:`_rollout_nd`."""
    n = u.size
    alpha = 1.0
    for _ in range(60):
        decrease = 0.0
        for k in range(n):
            u_new[k] = min(max(u[k] + alpha * d[k], lb[k]), ub[k])
            decrease += grad[k] * (u[k] - u_new[k])
        f_new = _rollout_nd(a, b, x0, u_new, sc, w, eps, z_new, r_new)
        if f - f_new >= 1e-4 * decrease and f_new <= f:
            return f_new, True
        alpha *= 0.5
    return f, False


@njit(cache=True)
def riccati_nd_solve(a, b, x0, sc, w, lb, ub, eps, tol, max_iter, u0, y0, have_y):
    """:func:`riccati_solve` for a state of any dimension (the buffered state); same returns."""
    n = u0.size
    u, u_new, grad, d = _box(u0, lb, ub), np.empty(n), np.empty(n), np.empty(n)
    z, r, z_new, r_new = np.empty(3 * n), np.empty(3 * n), np.empty(3 * n), np.empty(3 * n)
    q, dmat, free = np.empty(3 * n), np.empty(3 * n), np.empty(n, dtype=np.bool_)
    f = _rollout_nd(a, b, x0, u, sc, w, eps, z, r)
    y = _box(y0, -w, w) if have_y else w * z / r
    idle = 0  # consecutive steps without a decrease above rounding
    for it in range(max_iter):
        for i in range(3 * n):
            q[i] = w[i] * z[i] / r[i]
            dmat[i] = (w[i] - y[i] * z[i] / r[i]) / r[i]
        _adjoint_nd(a, b, q, sc, grad)
        res = _stationarity(u, grad, lb, ub, free, d)
        if res < tol:
            return u, q, _CONVERGED, it, f
        _riccati_direction_nd(a, b, sc, dmat, q, free, d)
        f_new, found = _line_search_nd(
            a, b, x0, sc, w, lb, ub, eps, u, d, grad, f, u_new, z_new, r_new
        )
        if not found:
            return u, q, _STALLED if res < 1e3 * tol else _LS_FAILED, it, f
        if f - f_new <= 1e-15 * abs(f):
            if res < 1e3 * tol:
                return u_new, w * z_new / r_new, _STALLED, it + 1, f_new
            # The recursion's step has lost its accuracy (rounding in the buffer's long
            # chains): report it rather than idle to the iteration limit; the caller
            # finishes with the dense method (NewtonSolver.solve).
            idle += 1
            if idle >= _IDLE_STEPS:
                return u_new, w * z_new / r_new, _LS_FAILED, it + 1, f_new
        else:
            idle = 0
        for i in range(3 * n):
            y[i] = min(max(q[i] + dmat[i] * (z_new[i] - z[i]), -w[i]), w[i])
        u, u_new, z, z_new, r, r_new, f = u_new, u, z_new, z, r_new, r, f_new
    return u, y, _ITER_LIMIT, max_iter, f
