"""The fork server's warm-up loads exactly what the batch's kinds compile, and nothing else."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

_PROBE = (
    "import json, sys\n"
    "import sumo_acc.batch._warm\n"
    "out = {'numba': 'numba' in sys.modules}\n"
    "if out['numba']:\n"
    "    from sumo_acc.controllers import _newton_kernels as k\n"
    "    from sumo_acc.plants.prius import jit\n"
    "    out['dense'] = len(k.dense_solve.signatures)\n"
    "    out['riccati'] = len(k.riccati_solve.signatures)\n"
    "    out['riccati_nd'] = len(k.riccati_nd_solve.signatures)\n"
    "    out['hfm'] = any(len(f.signatures) for f in jit._COMPILED.values())\n"
    "print(json.dumps(out))\n"
)


def _probe(kinds: str) -> dict:
    env = dict(os.environ, SUMO_ACC_WARM=kinds)
    proc = subprocess.run(
        [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "kinds, loaded",
    [
        ("mpc,com", {"dense": 1, "riccati": 0, "riccati_nd": 0, "hfm": False}),
        # IPO: the nominal recursion, and the delayed IPO's buffered one with its dense finish
        ("ipo,hfm,drl", {"dense": 1, "riccati": 1, "riccati_nd": 1, "hfm": True}),
    ],
)
def test_warm_up_loads_the_kernels_of_the_kinds(kinds, loaded):
    found = _probe(kinds)
    assert found.pop("numba") and found == loaded


def test_a_batch_that_compiles_nothing_imports_no_numba():
    assert _probe("drl,com,linear") == {"numba": False}
