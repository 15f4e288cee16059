"""scipy's LAPACK and BLAS without ``scipy.linalg``: the same routines (controllers._lapack)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from sumo_acc.controllers import _lapack

ROUTINES = [
    ("blas", "dgemv"),
    ("blas", "ddot"),
    ("blas", "dsyrk"),
    ("lapack", "dpotrf"),
    ("lapack", "dpotrs"),
]


@pytest.mark.parametrize(("lib", "name"), ROUTINES)
def test_address_is_numbas(lib, name):
    from numba.extending import get_cython_function_address

    assert _lapack.address(lib, name) == get_cython_function_address(
        f"scipy.linalg.cython_{lib}", name
    )


def test_flapack_is_the_module_scipy_linalg_lapack_exports():
    from scipy.linalg import lapack

    assert _lapack.flapack().dpotrf is lapack.dpotrf
    assert _lapack.flapack().dpotrs is lapack.dpotrs


def test_cholesky_solve_without_scipy_linalg_is_bitwise_scipys():
    # In a fresh interpreter that never imports scipy.linalg; the reference here, with it.
    code = (
        "import json, sys\n"
        "import numpy as np\n"
        "from sumo_acc.controllers._lapack import flapack\n"
        "rng = np.random.default_rng(3)\n"
        "out = []\n"
        "for n in (1, 7, 50):\n"
        "    b = rng.standard_normal((2 * n, n))\n"
        "    h, g = b.T @ b + 1e-3 * np.eye(n), rng.standard_normal(n)\n"
        "    chol, info = flapack().dpotrf(h, lower=False, overwrite_a=True, clean=False)\n"
        "    sol, info2 = flapack().dpotrs(chol, g, lower=False)\n"
        "    out.append([sol.tobytes().hex(), int(info), int(info2)])\n"
        "assert 'scipy.linalg' not in sys.modules, 'scipy.linalg was imported'\n"
        "print(json.dumps(out))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    from scipy.linalg import lapack

    rng = np.random.default_rng(3)
    expected = []
    for n in (1, 7, 50):
        b = rng.standard_normal((2 * n, n))
        h, g = b.T @ b + 1e-3 * np.eye(n), rng.standard_normal(n)
        chol, info = lapack.dpotrf(h, lower=False, overwrite_a=True, clean=False)
        sol, info2 = lapack.dpotrs(chol, g, lower=False)
        expected.append([sol.tobytes().hex(), int(info), int(info2)])
    assert json.loads(proc.stdout) == expected


def test_unknown_extension_is_an_import_error():
    with pytest.raises(ImportError, match="no extension module"):
        _lapack._linalg_extension("no_such_extension")
