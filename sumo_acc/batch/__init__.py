"""Batches of episodes: definitions (TOML), a resumable parallel runner, a Parquet results store.

``load_batch(path)`` validates a batch file; ``run_batch(spec, out)`` runs or resumes it on a
local process pool or a Dask cluster. See :mod:`sumo_acc.batch.parsing` (docs/batch.md) for the
file format and :mod:`sumo_acc.batch.store` for the results layout.
"""

from sumo_acc.batch.runner import (
    BatchReport,
    WorkerPool,
    default_workers,
    execute,
    run_batch,
)
from sumo_acc.batch.scenarios import SCENARIO_KINDS, ScenarioCase, ScenarioKind
from sumo_acc.batch.spec import BatchSpec, Episode, load_batch, parse_batch
from sumo_acc.batch.store import ResultStore, load_episodes, load_trajectory

__all__ = [
    "SCENARIO_KINDS",
    "BatchReport",
    "BatchSpec",
    "Episode",
    "ResultStore",
    "ScenarioCase",
    "ScenarioKind",
    "WorkerPool",
    "default_workers",
    "execute",
    "load_batch",
    "load_episodes",
    "load_trajectory",
    "parse_batch",
    "run_batch",
]
