"""BLAS threading: one thread per process.

The solvers multiply matrices of at most a few hundred rows, where BLAS threads cost more than
they save, and on a shared machine they fight each other (a 200-step IPO solve measured 0.35 s
single-threaded against 12 s with two OpenBLAS threads on a loaded 2-core machine). Parallelism
in this project is by processes, so each process limits BLAS to one thread.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

from threadpoolctl import ThreadpoolController

_pools: tuple[int, ThreadpoolController] | None = None  # (modules when scanned, the scan)


def _thread_pools() -> ThreadpoolController:
    """The loaded libraries' thread pools, scanned again only after new imports.

    A scan (threadpoolctl walks every loaded shared library) costs about 1.5 ms, which a batch
    worker would otherwise pay once per episode; a new library comes with a new import.
    """
    global _pools
    if _pools is None or _pools[0] != len(sys.modules):
        _pools = (len(sys.modules), ThreadpoolController())
    return _pools[1]


@contextlib.contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Limit BLAS/OpenMP pools to one thread inside the block."""
    with _thread_pools().limit(limits=1):
        yield
