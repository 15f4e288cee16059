"""Batches of episodes: definitions (TOML), a resumable parallel runner, a Parquet results store.

``load_batch(path)`` validates a batch file; ``run_batch(spec, out)`` runs or resumes it on a
local process pool or a Dask cluster. See :mod:`sumo_acc.batch.parsing` (docs/batch.md) for the
file format and :mod:`sumo_acc.batch.store` for the results layout.
"""

from sumo_acc._lazy import lazy_attributes

# Lazy (PEP 562): a one-episode CLI run reaches the batch engine without importing pandas or
# pyarrow, which only the results store and the pool's tables need.
_WHERE = {
    "BatchReport": "sumo_acc.batch.runner",
    "WorkerPool": "sumo_acc.batch.runner",
    "default_workers": "sumo_acc.batch.runner",
    "execute": "sumo_acc.batch.runner",
    "run_batch": "sumo_acc.batch.runner",
    "run_batches": "sumo_acc.batch.runner",
    "run_in_memory": "sumo_acc.batch.runner",
    "SCENARIO_KINDS": "sumo_acc.batch.scenarios",
    "ScenarioCase": "sumo_acc.batch.case",
    "ScenarioKind": "sumo_acc.batch.case",
    "BatchSpec": "sumo_acc.batch.spec",
    "Episode": "sumo_acc.batch.spec",
    "load_batch": "sumo_acc.batch.spec",
    "parse_batch": "sumo_acc.batch.spec",
    "ResultStore": "sumo_acc.batch.store",
    "load_episodes": "sumo_acc.batch.store",
    "load_trajectory": "sumo_acc.batch.store",
}
__getattr__ = lazy_attributes(__name__, _WHERE)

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
    "run_batches",
    "run_in_memory",
]
