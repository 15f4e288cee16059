"""One libsumo simulation per process, as a context manager.

libsumo runs SUMO inside the Python process: it is fast (no socket, no TraCI messages) but allows
one simulation per process and is not thread-safe, so parallel runs use processes (SB3's
``SubprocVecEnv``, a process pool). :class:`SumoSession` enforces that and reloads the running
simulation for each episode (``simulation.load``) instead of restarting SUMO.

SUMO is the ``eclipse-sumo`` wheel: ``SUMO_HOME`` and the binaries come from the ``sumo`` package.
"""

from __future__ import annotations

import contextlib
import functools
import io
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType


class SessionBusyError(RuntimeError):
    """A second libsumo simulation was asked for in a process that already runs one."""


_active: list[SumoSession] = []  # the process's one running session (libsumo is a singleton)


def sumo_home() -> Path:
    """``SUMO_HOME`` of the installed eclipse-sumo wheel."""
    import sumo

    return Path(sumo.SUMO_HOME)


def sumo_binary(name: str) -> Path:
    """Path of a SUMO tool (``sumo``, ``sumo-gui``, ``netconvert``) from the eclipse-sumo wheel."""
    exe = name + (".exe" if sys.platform == "win32" else "")
    return sumo_home() / "bin" / exe


def sumo_env() -> dict[str, str]:
    """The process environment with ``SUMO_HOME`` set (for subprocesses such as netconvert)."""
    return {**os.environ, "SUMO_HOME": str(sumo_home())}


@functools.cache
def libsumo() -> ModuleType:
    """Import libsumo once, dropping its import-time pyarrow notice (printed to stdout).

    The notice concerns parquet output, which this project does not use from SUMO.
    """
    with contextlib.redirect_stdout(io.StringIO()):
        import libsumo as module
    return module


class SumoSession:
    """A running libsumo simulation.

    ``with SumoSession() as s: s.load(args)`` starts SUMO on the first :meth:`load` and reloads it
    on later ones; leaving the block (or :meth:`close`) ends it. A second open session in the same
    process is refused (libsumo holds one simulation per process).
    """

    def __init__(self) -> None:
        self._running = False
        self.args: tuple[str, ...] = ()

    @property
    def running(self) -> bool:
        """True between the first :meth:`load` and :meth:`close`."""
        return self._running

    def load(self, args: Sequence[str]) -> ModuleType:
        """(Re)start the simulation with SUMO command-line ``args``; return the libsumo module."""
        ls = libsumo()
        if _active and _active[0] is not self:
            raise SessionBusyError(
                "libsumo allows one simulation per process and another SumoSession is open; "
                "close it first or run in a separate process"
            )
        os.environ.setdefault("SUMO_HOME", str(sumo_home()))
        if self._running:
            ls.simulation.load(list(args))
        else:
            ls.start([str(sumo_binary("sumo")), *args])
            self._running = True
            _active.append(self)
        self.args = tuple(args)
        return ls

    def close(self) -> None:
        """End the simulation (idempotent)."""
        if self._running:
            self._running = False
            _active.remove(self)
            libsumo().close()

    def __enter__(self) -> SumoSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def session_open() -> bool:
    """True if this process has a running libsumo simulation."""
    return bool(_active)
