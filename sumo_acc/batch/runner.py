"""Running a batch: a local process pool or a Dask cluster, resumable, one writer.

Workers only compute: each runs :func:`execute` on one :class:`~sumo_acc.batch.spec.Episode`
and returns its result row and per-step log; the calling process alone writes the results
(:class:`~sumo_acc.batch.store.ResultStore`), one atomic part file per finished episode. So the
same code serves a process pool on this machine and a cluster without a shared file system.

Parallelism is by processes (libsumo runs one simulation per process and is not thread-safe):
the local pool uses the ``forkserver`` start method where the platform has it (else ``spawn``),
and within one process episodes run one at a time behind a lock even if a Dask worker has
several threads. Each process builds a controller once and reuses it for every episode with the
same specification (MPC and IPO build their IPOPT solvers in the constructor).

An episode that raises is recorded with ``status = "failed"`` and its error, and the batch goes
on. A local worker that dies (a crash in a native library, a kill) costs only the episode it was
running: that one runs again in a new worker (its row says ``attempt = 2``) and is stored as
failed if it dies twice; the other workers go on undisturbed. Workers end with the batch process
(see docs/batch.md).
"""

from __future__ import annotations

import collections
import contextlib
import datetime as _dt
import json
import math
import multiprocessing
import multiprocessing.connection as mp_connection
import os
import pickle
import platform
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, Any

from sumo_acc.batch._lifetime import die_with
from sumo_acc.batch.cache import cached_controller
from sumo_acc.batch.scenarios import SCENARIO_KINDS
from sumo_acc.batch.spec import BatchSpec, Episode
from sumo_acc.errors import UserInputError
from sumo_acc.provenance import git_revision, versions
from sumo_acc.threads import single_threaded_blas

if TYPE_CHECKING:  # pandas and the store only where tables are built (not a one-episode run)
    import pandas as pd
    import pyarrow as pa

    from sumo_acc.batch.store import ResultStore
    from sumo_acc.loop import EpisodeResult

_lock = threading.Lock()
_WARM_VAR = "SUMO_ACC_WARM"  # sumo_acc.batch._warm.KINDS_VAR (that module warms on import)


def _scalar(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        if all(isinstance(v, (str, int, float)) for v in value):
            return ",".join(str(v) for v in value)
        return json.dumps(value, default=str)
    if isinstance(value, dict):
        return json.dumps(value, default=str)
    if hasattr(value, "item") and callable(value.item):
        return value.item()
    return value


@dataclass
class Outcome:
    """What a worker sends back for one episode."""

    record: dict[str, Any]
    # the per-step log, when the batch keeps it; from a pool worker, its file's bytes
    trajectory: pa.Table | bytes | None
    # the whole result (list-valued summary entries, diagnostics): in-process runs only, never
    # sent between processes
    result: EpisodeResult | None = None
    # a platoon episode's rows, one per vehicle (docs/batch.md "Platoons"); None for one ego
    vehicles: list[dict[str, Any]] | None = None


def execute(episode: Episode, keep_result: bool = False, raise_errors: bool = False) -> Outcome:
    """Run one episode in this process and return its row.

    An episode's error is recorded in its row (``status = "failed"``), or raised with
    ``raise_errors`` (a one-episode command reports it as the command's error).
    ``keep_result`` keeps the whole result in the outcome, for a caller in this process, whose
    row then has no provenance columns (the caller records provenance once). BLAS runs
    single-threaded inside (parallelism is by processes; see sumo_acc.threads).
    """
    with _lock, single_threaded_blas():
        torch = sys.modules.get("torch")  # a DRL policy: one intra-op thread as well
        if torch is not None and torch.get_num_threads() != 1:
            torch.set_num_threads(1)
        return _execute(episode, keep_result, raise_errors)


def summary_cells(summary: Mapping[str, Any], taken: set[str]) -> dict[str, Any]:
    """A result summary as row cells: ``collisions`` and ``solver_failures`` counts, scalars.

    Summary keys never overwrite the configuration columns ``taken`` (e.g. a scene's
    "scenario"): such a key is stored as ``summary_<key>``.
    """
    out = dict(summary)
    out["collisions"] = int(bool(out.pop("collision", False)))
    out["solver_failures"] = int(out.get("solver_failures", 0))
    return {(f"summary_{k}" if k in taken else k): _scalar(v) for k, v in out.items()}


def _run_kind(episode: Episode) -> tuple[Any, float]:
    """The episode's result and the controller build time [s]."""
    kind = SCENARIO_KINDS[episode.case.kind]
    if kind.run is not None:  # N vehicles: the kind builds one controller per car
        result = kind.run(episode)
        return result, result.build_s
    assert kind.episode is not None
    ctrl, build = cached_controller(episode.controller.spec, episode.params)
    return kind.episode(episode.case, ctrl, episode.plant.spec, episode.params, episode.seed), build


def _vehicle_rows(episode: Episode, result: Any) -> list[dict[str, Any]] | None:
    """One row per vehicle of a platoon result: the keys, its configuration, its summary."""
    pairs = getattr(result, "vehicles", None)
    if pairs is None:
        return None
    rows = []
    for config, summary in pairs:
        row = {**episode.keys(), **config, "seed": episode.seed}
        rows.append(row | summary_cells(summary, set(row)))
    return rows


def _log_table(result: Any) -> pa.Table:
    """An episode's per-step log as Arrow: by column where the result keeps it so, else rows."""
    from sumo_acc.batch.store import columns_table, trajectory_table
    from sumo_acc.loop import EpisodeResult

    if isinstance(result, EpisodeResult):
        return columns_table(result.log_columns())
    return trajectory_table(result.rows)  # a platoon's rows, one per (vehicle, step)


def _execute(episode: Episode, keep_result: bool, raise_errors: bool) -> Outcome:
    t0 = time.perf_counter()
    started = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    record: dict[str, Any] = episode.config()
    config_keys = set(record)
    record.update(
        {"status": "failed", "error": "", "collisions": 0, "solver_failures": 0, "steps": 0}
    )
    traj = result = vehicles = None
    build = 0.0
    try:
        result, build = _run_kind(episode)
    except Exception as exc:  # noqa: BLE001 - an episode's failure is data, not a crash
        if raise_errors:
            raise
        record["error"] = f"{type(exc).__name__}: {exc}"
        record["traceback"] = traceback.format_exc(limit=8)
    else:
        record.update(summary_cells(result.summary, config_keys))
        record["episode_wall_s"] = result.summary.get("wall_s", math.nan)
        record["error"] = ""
        vehicles = _vehicle_rows(episode, result)
        if episode.trajectory:  # Arrow, not a DataFrame: the store writes it as it comes
            traj = _log_table(result)
    record["attempt"] = 1  # the local pool counts runs after a worker death
    record["build_s"] = build
    record["wall_s"] = time.perf_counter() - t0
    record["started_utc"] = started
    record["pid"] = os.getpid()
    record["host"] = platform.node()
    if not keep_result:  # a stored row; in-process runs' callers record provenance themselves
        record["git_revision"] = git_revision()  # (reading the versions takes ~0.1-0.8 s)
        record["versions"] = json.dumps(versions(), sort_keys=True)
    return Outcome(record, traj, result if keep_result else None, vehicles)


def default_workers() -> int:
    """Local pool size: the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def _mp_context() -> multiprocessing.context.BaseContext:
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    ctx = multiprocessing.get_context("forkserver")
    # The fork server imports the episode code once, and loads the compiled kernels the
    # batch's episodes call (sumo_acc.batch._warm); each worker forked from it starts with
    # them (no simulation is started before the fork, so nothing fork-unsafe is inherited)
    # instead of paying the imports and numba's cache loads (or compiles) in every worker.
    ctx.set_forkserver_preload([__name__, "pyarrow", "sumo_acc.batch._warm"])
    return ctx


def warm_kinds(specs: Iterable[BatchSpec]) -> set[str]:
    """The controller, plant and scenario kinds of ``specs`` (what a worker pool warms up)."""
    kinds: set[str] = set()
    for spec in specs:
        kinds |= {c.kind for c in spec.controllers} | {p.kind for p in spec.plants}
        kinds |= {kind for _, kind, _ in spec.scenarios}
    return kinds


@contextlib.contextmanager
def _environ(name: str, value: str) -> Iterator[None]:
    """``os.environ[name] = value`` inside the block (what a process started there inherits)."""
    old = os.environ.get(name)
    os.environ[name] = value
    try:
        yield
    finally:
        if old is None:
            del os.environ[name]
        else:
            os.environ[name] = old


# ---------------------------------------------------------------- executors


def _serial(episodes: list[Episode]) -> Iterator[tuple[Episode, Outcome]]:
    for ep in episodes:
        yield ep, execute(ep)


def _worker_main(conn: Connection, batch_pid: int) -> None:
    """A pool worker: run the episodes sent on ``conn``, one at a time, until told to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    die_with(batch_pid)
    try:
        while (episode := conn.recv()) is not None:
            outcome = execute(episode)
            try:
                conn.send(_encoded(outcome, episode.id))
            except (TypeError, ValueError, AttributeError, pickle.PicklingError) as exc:
                # pickling fails before anything is written: send the failure instead
                error = f"cannot send the result: {type(exc).__name__}: {exc}"
                conn.send(_died(episode, error))
    except (EOFError, OSError):  # the parent closed its end or is gone: nothing left to do
        return


def _encoded(outcome: Outcome, episode_id: str) -> Outcome:
    """``outcome`` with its log as the bytes of its file (what the main process writes).

    Encoding here costs the worker what it would cost the batch process, and the pickled
    bytes cost less than the pickled table on both ends (docs/runner.md, "Results").
    """
    if outcome.trajectory is not None and len(outcome.trajectory):
        from sumo_acc.batch.store import encode_trajectory

        outcome.trajectory = encode_trajectory(outcome.trajectory, episode_id)
    return outcome


class _Worker:
    """One worker process, its end of the pipe and the episode it is running."""

    def __init__(self, ctx: multiprocessing.context.BaseContext) -> None:
        self.conn, child = ctx.Pipe(duplex=True)
        self.process = ctx.Process(  # type: ignore[attr-defined]
            target=_worker_main, args=(child, os.getpid()), daemon=True
        )
        self.process.start()
        child.close()
        self.episode: Episode | None = None

    def stop(self, timeout: float) -> None:
        """Ask an idle worker to exit; kill it after ``timeout`` s (or at once if busy)."""
        if self.episode is None and self.process.is_alive():
            with contextlib.suppress(OSError):
                self.conn.send(None)
            self.process.join(timeout)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(5)
        self.conn.close()


class _Starter:
    """A thread starting ``n`` workers (each start waits for the fork server to serve it)."""

    def __init__(self, ctx: multiprocessing.context.BaseContext, n: int) -> None:
        self._ctx, self._n = ctx, n
        self._workers: list[_Worker] = []
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="sumo-acc-pool-start", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            for _ in range(self._n):
                self._workers.append(_Worker(self._ctx))
        except BaseException as exc:  # noqa: BLE001 - raised in the pool's own thread
            self._error = exc

    def result(self) -> tuple[list[_Worker], BaseException | None]:
        """The started workers, once all are, and the error that stopped the thread, if any."""
        self._thread.join()
        return self._workers, self._error


class WorkerPool:
    """Local worker processes, kept across batches so each keeps its built controllers.

    A context manager: ``with WorkerPool(2) as pool: run_batch(a, out, pool=pool); ...``. Each
    worker runs one episode at a time over its own pipe, so the pool always knows which episode
    a dead worker was running: only that one is charged an attempt (see docs/batch.md, "Worker
    deaths"); workers end with the batch process (:mod:`sumo_acc.batch._lifetime`).
    """

    def __init__(self, workers: int, warm: Iterable[str] = ()) -> None:
        if workers < 1:
            raise UserInputError(f"a worker pool needs at least 1 worker, got {workers}")
        self.workers = int(workers)
        self.warm = ",".join(sorted(warm))  # kinds the fork server warms up (sumo_acc.batch._warm)
        self._pool: list[_Worker] = []
        self._ctx: multiprocessing.context.BaseContext | None = None
        self._starting: _Starter | None = None
        self._start_lock = threading.Lock()  # another thread may ask running() meanwhile

    def start(self) -> None:
        """Start every worker now; they boot while this process does other work.

        Starting a worker waits until the fork server has booted (imported the episode code,
        loaded the kernels), so a thread of this process waits for that instead, and the pool
        takes the started workers at its next use (docs/runner.md, "Workers").
        """
        if self._starting is None and len(self._pool) < self.workers:
            ctx = self._context()
            if ctx.get_start_method() == "forkserver":
                from multiprocessing import forkserver

                with _environ(_WARM_VAR, self.warm):  # read by the fork server as it starts
                    forkserver.ensure_running()
            self._starting = _Starter(ctx, self.workers - len(self._pool))

    def _started(self) -> None:
        """Take the workers :meth:`start` started (waiting for them); raise what it raised."""
        with self._start_lock:
            starting, self._starting = self._starting, None
            if starting is not None:
                workers, error = starting.result()
                self._pool += workers
                if error is not None:
                    raise error

    def _context(self) -> multiprocessing.context.BaseContext:
        if self._ctx is None:
            self._ctx = _mp_context()
        return self._ctx

    def _start_worker(self) -> _Worker:
        ctx = self._context()
        with _environ(_WARM_VAR, self.warm):  # read by the fork server when it starts
            self._pool.append(_Worker(ctx))
        return self._pool[-1]

    def running(self) -> dict[int, str]:
        """The episode id each busy worker is running, by worker pid."""
        self._started()
        running = {}
        for w in list(self._pool):  # a copy: another thread may look while the pool changes
            episode, pid = w.episode, w.process.pid
            if episode is not None and pid is not None:
                running[pid] = episode.id
        return running

    def _busy(self) -> int:
        """How many workers are running an episode."""
        return sum(w.episode is not None for w in self._pool)

    def pids(self) -> list[int]:
        """The pids of the worker processes started so far and not yet stopped."""
        self._started()
        return [w.process.pid for w in self._pool if w.process.pid is not None]

    def _idle_worker(self) -> _Worker:
        """A live idle worker, starting one if the pool is not full (dead ones replaced)."""
        self._started()
        for w in list(self._pool):
            if w.episode is None and not w.process.is_alive():
                w.stop(0)
                self._pool.remove(w)
        for w in self._pool:
            if w.episode is None:
                return w
        return self._start_worker()

    def run(
        self, episodes: Iterable[Episode], deaths: list[dict[str, Any]] | None = None
    ) -> Iterator[tuple[Episode, Outcome]]:
        """Run ``episodes``; yield each with its outcome as it finishes.

        An episode whose worker dies is run again in a new worker once; a second death stores
        it as failed. Each death is appended to ``deaths`` (pid, exit code, episode, attempt).
        """
        attempts: collections.Counter[str] = collections.Counter()
        pending = collections.deque(episodes)
        finished = False
        try:
            while pending or self._busy():
                self._refill(pending)
                for worker in self._ready():
                    yield from self._collect(worker, pending, attempts, deaths)
            finished = True
        finally:
            if not finished:  # interrupted: stop the episodes still running
                self.restart()

    def _refill(self, pending: collections.deque[Episode]) -> None:
        """Give every idle worker (starting them as needed) the next pending episode."""
        while pending and self._busy() < self.workers:
            worker = self._idle_worker()
            worker.episode = pending.popleft()
            with contextlib.suppress(OSError):  # a worker already dead: found by _ready
                worker.conn.send(worker.episode)

    def _ready(self) -> list[_Worker]:
        """The busy workers that have a result or have died (blocks until there is one)."""
        busy = [w for w in self._pool if w.episode is not None]
        handles = [w.conn for w in busy] + [w.process.sentinel for w in busy]
        ready = set(mp_connection.wait(handles))
        return [w for w in busy if w.conn in ready or w.process.sentinel in ready]

    def _collect(
        self,
        worker: _Worker,
        pending: collections.deque[Episode],
        attempts: collections.Counter[str],
        deaths: list[dict[str, Any]] | None,
    ) -> Iterator[tuple[Episode, Outcome]]:
        """Take the result of a ready worker, or charge its episode if it died."""
        episode = worker.episode
        assert episode is not None
        try:
            if worker.conn.poll():  # a result sent before a death still counts
                outcome = worker.conn.recv()
                worker.episode = None
                outcome.record["attempt"] = attempts[episode.id] + 1
                self._refill(pending)  # the worker runs on while the caller stores this one
                yield episode, outcome
                return
        except (EOFError, OSError):
            pass  # died while sending
        worker.process.join(5)
        attempts[episode.id] += 1
        death = {
            "pid": worker.process.pid,
            "exitcode": worker.process.exitcode,
            "episode_id": episode.id,
            "attempt": attempts[episode.id],
        }
        if deaths is not None:
            deaths.append(death)
        print(
            f"worker {death['pid']} died (exit code {death['exitcode']}) running episode "
            f"{episode.id}" + ("; running it again" if attempts[episode.id] < 2 else ""),
            file=sys.stderr,
        )
        worker.episode = None
        worker.stop(0)
        self._pool.remove(worker)
        if attempts[episode.id] >= 2:
            error = "worker process died while running this episode (twice)"
            yield episode, _died(episode, error, attempt=2)
        else:
            pending.appendleft(episode)

    def restart(self) -> None:
        """Kill the processes (after an interruption); the next use starts new ones."""
        self._started()
        for w in self._pool:
            if w.process.is_alive():
                w.process.kill()
        for w in self._pool:
            w.process.join(5)
            w.conn.close()
        self._pool = []

    def close(self) -> None:
        """Let the workers finish and exit."""
        self._started()
        for w in self._pool:
            w.stop(10)
        self._pool = []

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        if exc[0] is None:
            self.close()
        else:
            self.restart()


def release_fork_server() -> threading.Thread | None:
    """Let multiprocessing's fork server exit now, in a thread; the next pool starts a new one.

    The fork server holds this process's stdout and stderr and ends only when this process
    does, and its own exit (unloading the episode code) then delays whoever waits for those
    pipes: ``reproduce`` calls this when its last pool has closed, so that exit runs beside the
    report instead of after it (docs/runner.md, "The main process"). Returns the thread (None
    without a fork server).
    """
    from multiprocessing import forkserver

    server = getattr(forkserver, "_forkserver", None)
    if getattr(server, "_forkserver_pid", None) is None:
        return None

    def stop() -> None:  # closes the server's "alive" pipe, then waits for its exit
        with contextlib.suppress(Exception):
            server._stop()  # type: ignore[union-attr]

    thread = threading.Thread(target=stop, name="sumo-acc-fork-server-exit", daemon=True)
    thread.start()
    return thread


def _died(ep: Episode, error: str, attempt: int = 1) -> Outcome:
    """The row of an episode that produced no result of its own (``status = "failed"``)."""
    record = ep.config()
    record.update(
        {
            "status": "failed",
            "collisions": 0,
            "solver_failures": 0,
            "steps": 0,
            "attempt": attempt,
            "error": error,
            "git_revision": git_revision(),
            "versions": json.dumps(versions(), sort_keys=True),
        }
    )
    return Outcome(record, None)


def _dask(episodes: list[Episode], address: Any) -> Iterator[tuple[Episode, Outcome]]:
    """Submit every episode to a Dask scheduler; yield results as they arrive."""
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise UserInputError(
            "--scheduler needs dask.distributed: pip install 'sumo-acc[dask]'"
        ) from None
    try:
        client = Client(address, timeout="10s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise UserInputError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        futures = {
            client.submit(execute, ep, key=f"sumo-acc-{ep.batch}-{ep.id}", pure=False): ep
            for ep in episodes
        }
        try:
            for fut in as_completed(list(futures), loop=client.loop):
                ep = futures[fut]
                try:
                    out = fut.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker: record, go on
                    out = _died(ep, f"dask: {type(exc).__name__}: {exc}")
                yield ep, out
        finally:
            client.cancel(list(futures))
    finally:
        client.close()


# ---------------------------------------------------------------- the batch


@dataclass
class BatchReport:
    """What a run of a batch did."""

    name: str
    planned: int
    skipped: int  # already done before this run
    ran: int
    failed: int  # episodes recorded as failed in this run
    wall_s: float
    table: pd.DataFrame
    out_dir: str


def run_batch(
    spec: BatchSpec,
    out: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    retry_failed: bool = False,
    on_result: Callable[[Episode, Outcome], None] | None = None,
    pool: WorkerPool | None = None,
) -> BatchReport:
    """Run (or resume) ``spec``, storing results under ``out/<spec.name>/``.

    ``workers=0`` runs in this process; ``None`` sizes the local pool to the machine.
    ``scheduler`` (an address such as ``tcp://host:8786``) sends the episodes to a Dask cluster
    instead; ``pool`` reuses running local workers (``workers`` is then ignored). Episodes that
    already have a result are skipped (failed ones too, unless ``retry_failed``).
    """
    [report] = run_batches(
        [spec], out, workers, scheduler, progress, retry_failed, on_result, pool=pool
    )
    return report


def run_batches(
    specs: list[BatchSpec],
    out: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    retry_failed: bool = False,
    on_result: Callable[[Episode, Outcome], None] | None = None,
    on_batch: Callable[[BatchReport], None] | None = None,
    pool: WorkerPool | None = None,
) -> list[BatchReport]:
    """Run (or resume) several batches as one stream of episodes, in order (see run_batch).

    A batch's episodes go to the workers as soon as the previous batch's are all handed out,
    so no worker waits for another batch's last episode. Each batch is stored, consolidated and
    reported (``on_batch``) as soon as its last episode is in (in order); its ``wall_s`` runs
    from its first episode's start (the first batch: from the start of the run) to its last
    episode's end, so the batches' times overlap where their episodes did (docs/runner.md).
    """
    if len({s.name for s in specs}) != len(specs):
        raise UserInputError("run_batches: two batches have the same name")
    runs = [_BatchRun(s, out, retry_failed) for s in specs]
    for r in runs[1:]:  # timed from their first episode's start, not from the run's
        r.t0 = math.inf
    todo = long_first([ep for r in runs for ep in r.todo])
    workers = _n_workers(workers, pool, len(todo))
    for r in runs:
        r.start_manifest(workers, scheduler)
    own_pool = (
        WorkerPool(workers, warm_kinds(specs))
        if pool is None and scheduler is None and workers
        else None
    )
    deaths: list[dict[str, Any]] = []
    stream, where = _stream(todo, workers, scheduler, pool or own_pool, deaths)
    for r in runs:
        print(
            f"{r.spec.name}: {len(r.episodes)} episodes, {r.skipped} already done, "
            f"running {len(r.todo)} on {where}",
            file=sys.stderr,
        )
    names = " + ".join(s.name for s in specs)
    bar = _progress_bar(names, len(todo), progress)
    feed = _Feed(runs, deaths, on_result, on_batch, bar)
    state = "interrupted"
    try:
        feed.consume(stream)
        state = "complete"
    finally:
        if own_pool is not None and state == "complete":
            own_pool.close()
        elif own_pool is not None:
            own_pool.restart()
        feed.finish_all(state)
    return [r.report for r in runs if r.report is not None]


class _BatchRun:
    """One batch of a run: its store, its plan, its manifest and what it has stored so far."""

    def __init__(self, spec: BatchSpec, out: str | os.PathLike[str], retry_failed: bool) -> None:
        from sumo_acc.batch.store import ResultStore

        self.t0 = time.perf_counter()
        self.spec = spec
        self.store = ResultStore(os.fspath(out), spec.name)
        self.episodes, self.todo = _plan(spec, self.store, retry_failed)
        self.skipped = len(self.episodes) - len(self.todo)
        self.counts = {"ran": 0, "failed_this_run": 0}
        self.saved: dict[str, dict[str, Any]] = {}  # rows stored by this run, by episode id
        self.history: list[Any] = []
        self.manifest: dict[str, Any] = {}
        self.report: BatchReport | None = None
        self.first_start = math.inf  # when its first episode started (perf_counter) [s]

    def start_manifest(self, workers: int, scheduler: Any) -> None:
        """Write the manifest of the run as it starts (``state = "running"``)."""
        planned = len(self.episodes)
        self.manifest = _start_manifest(self.spec, planned, self.skipped, workers, scheduler)
        self.history = self.store.read_manifest().get("runs", [])
        self.manifest["runs"] = self.history
        self.store.write_manifest(self.manifest)

    def save(self, outcome: Outcome) -> None:
        """Store one outcome (its row also kept for the consolidation)."""
        # the episode started its own wall time before it arrived (a worker's clock is not ours)
        started = time.perf_counter() - float(outcome.record.get("wall_s", 0.0) or 0.0)
        self.first_start = min(self.first_start, started)
        self.store.save(outcome.record, outcome.trajectory, outcome.vehicles)
        self.saved[str(outcome.record["episode_id"])] = outcome.record
        self.counts["ran"] += 1
        if outcome.record.get("status") == "failed":
            self.counts["failed_this_run"] += 1

    @property
    def complete(self) -> bool:
        """Whether every episode still to run has been stored."""
        return self.counts["ran"] >= len(self.todo)

    def finish(self, state: str, deaths: list[dict[str, Any]]) -> BatchReport:
        """Consolidate, write the final manifest, and report (``state``: complete/interrupted)."""
        start = min(self.t0, self.first_start)
        wall = time.perf_counter() - start if math.isfinite(start) else 0.0
        self.store.close()
        table = self.store.consolidate([ep.id for ep in self.episodes], self.saved)
        ids = {ep.id for ep in self.todo}
        mine = [d for d in deaths if d["episode_id"] in ids]
        self.manifest.update({"state": state, **self.counts, "worker_deaths": mine, "wall_s": wall})
        _end_manifest(self.store, self.manifest, self.history, table)
        if state != "complete":
            print(
                f"{self.spec.name}: stopped with {len(table)} of {len(self.episodes)} episodes "
                "stored; run the same command again to resume",
                file=sys.stderr,
            )
        c = self.counts
        self.report = BatchReport(
            self.spec.name,
            len(self.episodes),
            self.skipped,
            c["ran"],
            c["failed_this_run"],
            wall,
            table,
            str(self.store.dir),
        )
        return self.report


class _Feed:
    """Outcomes of a stream routed to their batches; each batch finished when complete."""

    def __init__(
        self,
        runs: list[_BatchRun],
        deaths: list[dict[str, Any]],
        on_result: Callable[[Episode, Outcome], None] | None,
        on_batch: Callable[[BatchReport], None] | None,
        bar: Any,
    ) -> None:
        self.runs = {r.spec.name: r for r in runs}
        self.order = runs
        self.deaths, self.on_result, self.on_batch, self.bar = deaths, on_result, on_batch, bar
        self.done = sum(r.skipped for r in runs)
        self.failed = 0
        self._finish_ready()

    def _finish_ready(self) -> None:
        """Finish, in order, every batch whose episodes are all in; the next one's clock starts."""
        for r in self.order:
            if r.report is not None:
                continue
            if not r.complete:
                return
            self._finish(r, "complete")

    def _finish(self, run: _BatchRun, state: str) -> None:
        report = run.finish(state, self.deaths)
        if self.on_batch is not None and state == "complete":
            self.on_batch(report)

    def consume(self, stream: Iterator[tuple[Episode, Outcome]]) -> None:
        """Store every outcome as it arrives; finish batches as they complete."""
        try:
            for ep, outcome in stream:
                self.runs[ep.batch].save(outcome)
                self.done += 1
                self.failed += outcome.record.get("status") == "failed"
                if self.on_result is not None:
                    self.on_result(ep, outcome)
                if self.bar is not None:
                    self.bar.set_postfix(done=self.done, failed=self.failed, refresh=False)
                    self.bar.update(1)
                self._finish_ready()
        finally:
            if self.bar is not None:
                self.bar.close()
            stream.close()  # type: ignore[attr-defined]

    def finish_all(self, state: str) -> None:
        """Finish the batches not finished yet (after an interruption: as interrupted)."""
        for r in self.order:
            if r.report is None:
                self._finish(r, state if not r.complete else "complete")


def run_in_memory(
    spec: BatchSpec, pool: WorkerPool | None = None, raise_errors: bool = False
) -> list[Outcome]:
    """Every episode of ``spec``, in batch order, with no results folder (the CLI's tables).

    Without ``pool`` the episodes run in this process (no pool start-up: a one-episode command
    costs its episode) and each outcome keeps its whole result (rows without provenance
    columns: see :func:`execute`); ``raise_errors`` then raises an episode's error instead of
    recording it. With ``pool`` they run on its workers.
    """
    episodes = spec.episodes()
    if pool is None:
        return [execute(ep, keep_result=True, raise_errors=raise_errors) for ep in episodes]
    done = {ep.id: out for ep, out in pool.run(episodes)}
    return [done[ep.id] for ep in episodes]


def _plan(
    spec: BatchSpec, store: ResultStore, retry_failed: bool
) -> tuple[list[Episode], list[Episode]]:
    """Every episode of ``spec`` and those still to run (no result yet, or a retried failure)."""
    store.prepare()
    episodes = spec.episodes()
    ids = [ep.id for ep in episodes]
    if len(set(ids)) != len(ids):
        raise UserInputError(f"{spec.source}: two episodes have the same configuration")
    done = store.done()
    if retry_failed and done:
        done -= _failed_ids(store, done & set(ids))
    return episodes, [ep for ep in episodes if ep.id not in done]


def _n_workers(workers: int | None, pool: WorkerPool | None, n_todo: int) -> int:
    """Worker processes to use: ``pool``'s, else ``workers`` or one per core; 0 = serial."""
    if pool is not None:
        workers = pool.workers
    elif workers is None:
        workers = default_workers()
    return max(0, min(int(workers), n_todo))


# Scenario kinds whose episodes run a traffic simulation over a whole scene (a drive cycle):
# the long episodes of a run (docs/runner.md, "Order").
_LONG_KINDS = frozenset({"sumo", "highway"})


def long_first(episodes: list[Episode]) -> list[Episode]:
    """``episodes`` with those of the long scenario kinds first, each part in its order.

    Handed out first, the long episodes run beside the many short ones, which fill the
    workers' time around them, instead of one running alone at the end of the run.
    """
    return sorted(episodes, key=lambda ep: ep.case.kind not in _LONG_KINDS)


def _stream(
    todo: list[Episode],
    workers: int,
    scheduler: Any,
    pool: WorkerPool | None,
    deaths: list[dict[str, Any]],
) -> tuple[Iterator[tuple[Episode, Outcome]], str]:
    """The episodes' outcomes as they come, and where they run (for the log line)."""
    if scheduler is not None:
        return _dask(todo, scheduler), f"Dask scheduler {scheduler}"
    if workers == 0 or pool is None:
        return _serial(todo), "this process"
    return pool.run(todo, deaths), f"{workers} worker" + ("s" if workers > 1 else "")


def _start_manifest(
    spec: BatchSpec, planned: int, skipped: int, workers: int, scheduler: Any
) -> dict[str, Any]:
    """The manifest of a run as it starts (``state = "running"``)."""
    return {
        "batch": spec.name,
        "description": spec.description,
        "quick": spec.is_quick,
        "source": str(spec.source),
        "source_text": spec.source.read_text(encoding="utf-8") if spec.source.is_file() else "",
        "planned": planned,
        "skipped_at_start": skipped,
        "workers": workers,
        "scheduler": str(scheduler) if scheduler is not None else None,
        "command": " ".join(sys.argv),
        "started_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "git_revision": git_revision(),
        "versions": versions(),
        "state": "running",
    }


_RUN_KEYS = (
    "started_utc",
    "ended_utc",
    "state",
    "ran",
    "failed_this_run",
    "wall_s",
    "workers",
    "scheduler",
    "git_revision",
    "worker_deaths",
)


def _end_manifest(
    store: ResultStore, manifest: dict[str, Any], history: list[Any], table: pd.DataFrame
) -> None:
    """Write the manifest of a run that ended (completed or interrupted), with its history."""
    manifest.update(
        {
            "recorded": len(table),
            "failed_total": int((table["status"] == "failed").sum()) if len(table) else 0,
            "ended_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        }
    )
    manifest["runs"] = [*history, {k: manifest[k] for k in _RUN_KEYS}]
    manifest["wall_s_all_runs"] = sum(r["wall_s"] for r in manifest["runs"])
    store.write_manifest(manifest)


def _failed_ids(store: ResultStore, ids: set[str]) -> set[str]:
    table = store.consolidate(ids)
    if not len(table):
        return set()
    return set(table.loc[table["status"] == "failed", "episode_id"])


def _progress_bar(name: str, total: int, enabled: bool) -> Any:
    if not enabled or total == 0:
        return None
    from tqdm import tqdm

    return tqdm(
        total=total, desc=name, unit="ep", file=sys.stderr, dynamic_ncols=True, smoothing=0.1
    )
