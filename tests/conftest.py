"""Shared fixtures: single-threaded BLAS (as the CLI runs) and common parameters."""

from __future__ import annotations

import pytest

from sumo_acc.params import ACCParams
from sumo_acc.threads import single_threaded_blas


@pytest.fixture(autouse=True, scope="session")
def _one_blas_thread():
    with single_threaded_blas():
        yield


@pytest.fixture(scope="session")
def params() -> ACCParams:
    return ACCParams()
