"""One BLAS thread inside single_threaded_blas(), the pools restored after it."""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

from sumo_acc import threads


def _threads() -> list[int]:
    return [lib["num_threads"] for lib in threadpool_info()]


def test_one_thread_inside_and_the_pools_restored_after() -> None:
    np.ones((4, 4)) @ np.ones((4, 4))  # BLAS loaded
    with threadpool_limits(limits=2):
        before = _threads()
        for _ in range(2):  # the second time from the kept scan
            with threads.single_threaded_blas():
                assert set(_threads()) == {1}
            assert _threads() == before


def test_the_scan_is_kept_until_a_module_is_imported() -> None:
    first = threads._thread_pools()
    assert threads._thread_pools() is first
    assert threads._pools is not None
    threads._pools = (threads._pools[0] - 1, first)  # as if a module was imported since
    assert threads._thread_pools() is not first
