"""BLAS threading: one thread per process.

The solvers multiply matrices of at most a few hundred rows, where BLAS threads cost more than
they save, and on a shared machine they fight each other (a 200-step IPO solve measured 0.35 s
single-threaded against 12 s with two OpenBLAS threads on a loaded 2-core machine). Parallelism
in this project is by processes, so each process limits BLAS to one thread.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from threadpoolctl import threadpool_limits


@contextlib.contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Limit BLAS/OpenMP pools to one thread inside the block."""
    with threadpool_limits(limits=1):
        yield
