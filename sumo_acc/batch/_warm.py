"""Warm-up of a batch's worker processes: what their episodes compile, loaded once.

Imported by the local pool's fork server (multiprocessing ``forkserver`` preload) before it
forks any worker, so every worker starts with numba imported and the compiled kernels its
episodes call loaded from numba's disk cache (or, the first time, compiled once for all
workers instead of once in each). :data:`KINDS_VAR` lists what to warm (controller, plant and
scenario kinds, comma separated), set by :class:`sumo_acc.batch.runner.WorkerPool` from its
batches; nothing else is warmed, so a batch that compiles nothing pays nothing. No simulation is
started here: a forked worker must not inherit one (see docs/runner.md, "Workers").

A warm-up that fails is skipped: the worker then loads or compiles on first use, as it would
without a warm-up, and the episode reports any real error itself.
"""

from __future__ import annotations

import contextlib
import os

import numpy as np

KINDS_VAR = "SUMO_ACC_WARM"
_X0 = np.array([5.0, 5.0, 0.0])  # any state: one solve loads the kernel's one signature


def _newton(method: str, delay: float = 0.0) -> None:
    from sumo_acc.controllers._shooting import NewtonShooting
    from sumo_acc.params import ACCParams

    solver = NewtonShooting(5, ACCParams(), method=method, compiled=True, delay=delay)
    x0 = np.zeros(solver.newton.nx)
    x0[:3] = _X0
    solver.solve(x0)


def _ipo() -> None:
    # the nominal IPO's kernel, and the delayed IPO's (the buffered Riccati recursion and the
    # dense kernel that finishes its solves, docs/mpc.md "Actuation delay")
    _newton("riccati")
    _newton("riccati", delay=0.1)
    _newton("dense")


def _hfm() -> None:
    from sumo_acc.params import ACCParams
    from sumo_acc.plants import make_plant
    from sumo_acc.plants.base import EgoState
    from sumo_acc.plants.prius.params import HFMConfig

    plant = make_plant(HFMConfig(), ACCParams())
    plant.reset(EgoState(0.0, 10.0, 0.0))
    plant.step(0.5)


def _imports(*modules: str) -> None:
    for name in modules:
        __import__(name)


# kind -> warm-up: the MPC's default Newton method is the dense one (compiled once it pays),
# IPO's the Riccati recursion (docs/mpc.md, "Choosing a method")
WARMUPS = {
    "mpc": lambda: _newton("dense"),
    "ipo": _ipo,
    "hfm": _hfm,
    "sumo": lambda: _imports("sumo_acc.traffic", "libsumo"),
}


def warm(kinds: set[str]) -> None:
    """Run the warm-up of each kind in ``kinds`` (unknown kinds have none)."""
    for kind in sorted(kinds & set(WARMUPS)):
        with contextlib.suppress(Exception):
            WARMUPS[kind]()


warm(set(os.environ.get(KINDS_VAR, "").split(",")))
