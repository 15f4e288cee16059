"""Batch definitions: the names of :mod:`.model`, :mod:`.reduction` and :mod:`.parsing`.

:mod:`.model` holds what a batch is and its result columns, :mod:`.reduction` the ``[quick]``
version, :mod:`.parsing` the TOML file; the names are re-exported here for the callers that
import them from this module.
"""

from sumo_acc.batch.model import (
    BatchSpec,
    ComponentEntry,
    ControllerEntry,
    Episode,
    PlantEntry,
    portable,
)
from sumo_acc.batch.parsing import load_batch, parse_batch

__all__ = [
    "BatchSpec",
    "ComponentEntry",
    "ControllerEntry",
    "Episode",
    "PlantEntry",
    "load_batch",
    "parse_batch",
    "portable",
]
