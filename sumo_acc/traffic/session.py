"""One SUMO simulation per session, through libsumo or traci, as a context manager.

Two backends reach SUMO with the same API (``docs/traffic.md``, "Backends"):

- **libsumo** runs SUMO inside the Python process: fast (no socket, no TraCI messages) but one
  simulation per process and not thread-safe, so parallel runs use processes.
- **traci** starts one ``sumo`` (or ``sumo-gui``) process per session and talks to it over a
  socket, on a connection with the session's own label: any number of sessions in one process
  (gymnasium's sync vector env, SB3's ``DummyVecEnv`` and ``EvalCallback``), each step slower.

``backend="auto"`` (the default) takes libsumo unless a libsumo session is already open in the
process, then traci. Both send the same commands to the same SUMO with the same doubles, so an
episode's results do not depend on the backend (tested to 1e-9). :meth:`SumoSession.load`
returns the handle (the libsumo module or a traci connection: ``vehicle``, ``simulation``,
``lane``, ``simulationStep``, ``TraCIException``) and reloads the running simulation for each
episode (``load``) instead of restarting SUMO.

SUMO is the ``eclipse-sumo`` wheel: ``SUMO_HOME`` and the binaries come from the ``sumo`` package.
"""

from __future__ import annotations

import atexit
import contextlib
import functools
import io
import itertools
import os
import subprocess
import sys
import weakref
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, Literal

from sumo_acc.errors import UserInputError

Backend = Literal["libsumo", "traci", "auto"]
BACKENDS: tuple[str, ...] = ("auto", "libsumo", "traci")


class SessionBusyError(RuntimeError):
    """A second libsumo simulation was asked for in a process that already runs one."""


_active: list[SumoSession] = []  # the process's one running libsumo session (a singleton)
_labels = itertools.count()  # traci connection labels, unique in the process
# open traci sessions: closed at exit, else their SUMO reports the dropped socket as an error
_traci_open: weakref.WeakSet[SumoSession] = weakref.WeakSet()


@atexit.register
def _close_traci_sessions() -> None:
    for session in list(_traci_open):
        session.close()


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


def check_backend(backend: str, where: str) -> None:
    """One-line :class:`UserInputError` unless ``backend`` is one of :data:`BACKENDS`."""
    if backend not in BACKENDS:
        raise UserInputError(f"{where} must be one of {', '.join(BACKENDS)}, got {backend!r}")


def check_display(where: str = "--gui", instead: str = "") -> None:
    """Refuse sumo-gui where no display exists (Linux without ``DISPLAY``/``WAYLAND_DISPLAY``).

    ``instead`` says what to do without one (default: run without ``where`` and replay later).
    """
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        hint = instead or (
            f"run without {where} with --sumo-option fcd-output=FILE and replay it where a "
            "display exists (sumo-acc replay; docs/traffic.md, 'Watching an episode')"
        )
        raise UserInputError(f"{where} needs a display for sumo-gui and DISPLAY is not set; {hint}")


class TraciHandle:
    """A traci connection with libsumo's module-level API (what the scenes call)."""

    def __init__(self, connection: Any) -> None:
        import traci

        self.TraCIException = traci.TraCIException
        self.connection = connection
        self.vehicle = connection.vehicle
        self.simulation = connection.simulation
        self.lane = connection.lane
        self.simulationStep = connection.simulationStep

    def __getattr__(self, name: str) -> Any:
        return getattr(self.connection, name)


class SumoSession:
    """A running SUMO simulation on one backend (see the module docstring).

    ``with SumoSession() as s: s.load(args)`` starts SUMO on the first :meth:`load` and reloads it
    on later ones; leaving the block (or :meth:`close`) ends it. ``backend`` is chosen at the
    first :meth:`load` (``"auto"``: libsumo if free, else traci); an explicit ``"libsumo"`` while
    another libsumo session is open raises :class:`SessionBusyError`. ``gui=True`` runs
    ``sumo-gui`` (through traci), started and closed with the episode.
    """

    def __init__(self, backend: Backend | str = "auto", gui: bool = False) -> None:
        check_backend(backend, "SUMO backend")
        if gui and backend == "libsumo":
            raise UserInputError("sumo-gui runs through traci: use backend 'traci' or 'auto'")
        self.requested = backend
        self.gui = gui
        self.backend = ""  # the one in use: 'libsumo' or 'traci' ('' before the first load)
        self._handle: Any = None
        self.args: tuple[str, ...] = ()

    @property
    def running(self) -> bool:
        """True between the first :meth:`load` and :meth:`close`."""
        return self._handle is not None

    def load(self, args: Sequence[str]) -> Any:
        """(Re)start the simulation with SUMO command-line ``args``; return the backend's handle."""
        os.environ.setdefault("SUMO_HOME", str(sumo_home()))
        if self._handle is not None:
            if self.backend == "libsumo":
                self._handle.simulation.load(list(args))
            else:
                self._handle.connection.load(list(args))
        elif self._choose() == "libsumo":
            ls = libsumo()
            ls.start([str(sumo_binary("sumo")), *args])
            self.backend, self._handle = "libsumo", ls
            _active.append(self)
        else:
            self._handle = self._start_traci(args)
            self.backend = "traci"
            _traci_open.add(self)
        self.args = tuple(args)
        return self._handle

    def _choose(self) -> str:
        busy = bool(_active)
        if self.requested == "libsumo" and busy:
            raise SessionBusyError(
                "libsumo allows one simulation per process and another SumoSession is open; "
                "close it first, use the traci backend or run in a separate process"
            )
        if self.requested == "traci" or self.gui or busy:
            return "traci"
        return "libsumo"

    def _start_traci(self, args: Sequence[str]) -> TraciHandle:
        """Start ``sumo`` (``sumo-gui``) on a free port and connect with the session's label."""
        import traci
        from traci.main import getFreeSocketPort

        binary = "sumo-gui" if self.gui else "sumo"
        # running at once, closing at the end, slowed by 100 ms a step so that it can be watched
        extra = ["--start", "--quit-on-end", "--delay", "100"] if self.gui else []
        label = f"sumo_acc-{os.getpid()}-{next(_labels)}"
        for _ in range(3):  # a port taken between the pick and SUMO's bind: pick another
            port = getFreeSocketPort()
            # SUMO's stdout (loading notes) goes to stderr: stdout stays the command's output
            proc = subprocess.Popen(
                [str(sumo_binary(binary)), *extra, *args, "--remote-port", str(port)],
                stdout=subprocess.DEVNULL if _no_stderr() else sys.stderr,
                env=sumo_env(),
            )
            try:
                with contextlib.redirect_stdout(io.StringIO()):  # traci prints its retries
                    conn = traci.connect(
                        port, numRetries=200, proc=proc, waitBetweenRetries=0.02, label=label
                    )
            except traci.TraCIException:  # SUMO quit: a taken port, or an error it printed
                proc.wait()
                continue
            return TraciHandle(conn)
        raise RuntimeError(f"{binary} quit before traci could connect (its error is above)")

    def close(self) -> None:
        """End the simulation (idempotent)."""
        handle, self._handle = self._handle, None
        if handle is None:
            return
        if self.backend == "libsumo":
            _active.remove(self)
            handle.close()
        else:
            _traci_open.discard(self)
            with contextlib.suppress(Exception):  # SUMO may have quit already (window closed)
                handle.connection.close()

    def __enter__(self) -> SumoSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _no_stderr() -> bool:
    """True if this process's stderr has no file descriptor a subprocess could write to."""
    try:
        sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        return True
    return False


def session_open() -> bool:
    """True if this process has a running libsumo simulation."""
    return bool(_active)
