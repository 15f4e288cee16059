"""Where the project's data lives (networks, routes, drive cycles, shipped agents).

The data folders sit at the top of the repository, beside the package. ``SUMO_ACC_HOME`` overrides
the location (for example for an installed copy that keeps its data elsewhere).
"""

from __future__ import annotations

import os
from pathlib import Path


def project_root() -> Path:
    """Return the project's top folder (the one holding ``networks/``, ``routes/``, ``agents/``)."""
    env = os.environ.get("SUMO_ACC_HOME")
    if env:
        return Path(env).resolve()
    return Path(__file__).resolve().parent.parent


def data_dir(name: str) -> Path:
    """Return a top-level data folder such as ``routes`` or ``agents``."""
    return project_root() / name
