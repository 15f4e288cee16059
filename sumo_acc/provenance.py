"""What a result needs to be reproducible: library versions and the git revision."""

from __future__ import annotations

import functools
import platform
import subprocess

from sumo_acc.paths import project_root

_PACKAGES = (
    "sumo-acc",
    "numpy",
    "pandas",
    "casadi",
    "gymnasium",
    "stable-baselines3",
    "torch",
    "eclipse-sumo",
    "libsumo",
)


@functools.cache
def versions() -> dict[str, str]:
    """Versions of Python and the libraries that shape results."""
    from importlib import (
        metadata,
    )  # slow to import (email parsing): only where a result is recorded

    out = {"python": platform.python_version()}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


@functools.cache
def git_revision() -> str:
    """The repository's HEAD commit (with ``-dirty`` if the tree has changes), or ``unknown``."""
    root = project_root()
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return rev + ("-dirty" if dirty else "")


def provenance() -> dict[str, object]:
    """Versions and revision in one mapping, for result files."""
    return {"git_revision": git_revision(), "versions": versions()}
