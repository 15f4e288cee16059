"""Results of a batch on disk: one table row per episode, per-step logs beside them.

Layout of ``OUT/<batch name>/``::

    episodes.parquet            the batch's table, one row per planned episode (consolidated)
    vehicles.parquet            platoon batches: one row per (episode, vehicle), consolidated
    trajectories/<id>.parquet   the episode's per-step log (when the batch keeps them; a
                                platoon's has one row per (vehicle, step), ``vehicle`` first)
    journal/<run>.jsonl         the resume journal: one line per episode finished by run
                                ``<run>`` (its row and a platoon's vehicle rows), appended as
                                soon as the episode finishes
    batch.json                  the batch file's text, provenance, counts, and the timings of
                                every run of it (a resumed batch keeps the earlier runs')
    schema.json                 the version of the result layout the folder holds

The layout (the columns of a row and of a trajectory, and the journal) has a version,
:data:`SCHEMA_VERSION`; resuming into or reporting on a folder of another version stops with a
one-line error saying what to do, so old and new layouts are never mixed. Folders written before
the version was recorded are version 1.

A trajectory is written to a temporary name in the same folder and moved into place with
:func:`os.replace`, so it either exists whole or not at all. An episode's journal line is
appended after its trajectory, with one system call, and carries a CRC-32 of its text: a line
that a kill (Ctrl-C or ``kill -9``) or an operating-system crash cut short, or whose bytes never
reached the disk, fails its check and does not count, so a rerun skips exactly the episodes with
a whole line and runs the others again. Each run appends to a journal file of its own (a torn
tail of an earlier run is never written after); a later run's line for an episode (a retried
failure) replaces an earlier one's. ``episodes.parquet`` and ``vehicles.parquet`` are rebuilt
from the journal's rows, so they never hold a duplicate.

The journal and the trajectories are not fsynced (that cost as much as writing them): a killed
process loses nothing the kernel has. Rows are JSON (exact for the row's Python values: floats
by their shortest repr, NaN included) and logs go to Arrow straight from Python values, without
a DataFrame (docs/runner.md, "Results").
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import zlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from sumo_acc.errors import UserInputError
from sumo_acc.fileio import TMP_PREFIX, atomic_write, atomic_write_text

# Bump whenever the columns of a result row or of a trajectory change meaning or name.
# 4: the vehicle table of platoon batches and their trajectories keyed by vehicle
# 5: the resume journal (journal/<run>.jsonl) instead of one Parquet part file per episode
SCHEMA_VERSION = 5
SCHEMA = "schema.json"
EPISODES = "episodes.parquet"
JOURNAL = "journal"
VEHICLES = "vehicles.parquet"
TRAJECTORIES = "trajectories"
MANIFEST = "batch.json"
_OLD_PARTS = "parts"  # versions 1-4: parts/<episode id>.parquet, one per episode
_TMP_PREFIX = TMP_PREFIX


def write_parquet(df: pd.DataFrame, path: Path) -> None:
    """Write ``df`` to ``path`` atomically (and durably: the consolidated table)."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    atomic_write(path, lambda tmp: pq.write_table(table, tmp))


# A per-episode log holds a few thousand values: Parquet's dictionary pages, statistics and
# compression cost more CPU than they save there (the data read back is the same).
_LOG_OPTIONS = {"use_dictionary": False, "write_statistics": False, "compression": "none"}
_file_names = itertools.count()


def encode_trajectory(trajectory: pa.Table | pd.DataFrame, episode_id: str) -> bytes:
    """The bytes of ``trajectories/<episode_id>.parquet``: the log with ``episode_id`` first.

    A pool worker encodes its episode's log itself and sends these bytes (a few kB of pickle,
    not an Arrow table's); the file is the same (docs/runner.md, "Results").
    """
    if not isinstance(trajectory, pa.Table):
        trajectory = pa.Table.from_pandas(trajectory, preserve_index=False)
    ids = pa.array([episode_id] * len(trajectory), pa.string())
    buf = pa.BufferOutputStream()
    pq.write_table(trajectory.add_column(0, "episode_id", ids), buf, **_LOG_OPTIONS)
    return bytes(buf.getvalue())


def _write_all(fd: int, data: bytes) -> None:
    with memoryview(data) as view:
        written = 0
        while written < len(view):
            written += os.write(fd, view[written:])


def _write_file(data: bytes, path: Path) -> None:
    """Write a per-episode file atomically, without fsync (see the module docstring).

    Written by one system call to a temporary file created with the mode the umask allows (as
    :func:`sumo_acc.fileio.atomic_write`'s), and moved into place: pyarrow's own file handling
    (a file system look-up, a second open) cost as much as the encoding (docs/runner.md,
    "Where reproduce's time goes").
    """
    tmp = path.parent / f"{_TMP_PREFIX}{os.getpid()}-{next(_file_names)}{path.suffix}"
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        try:
            _write_all(fd, data)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def trajectory_table(rows: Sequence[Mapping[str, Any]]) -> pa.Table:
    """An episode's per-step log (one mapping per step) as an Arrow table.

    Columns in order of first appearance; a column a step lacks is null there, as in a
    DataFrame of the rows.
    """
    columns = dict.fromkeys(k for row in rows for k in row)
    return columns_table({k: [row.get(k) for row in rows] for k in columns})


def columns_table(columns: Mapping[str, Any]) -> pa.Table:
    """A per-step log kept by column (name -> a list or a float array per step) as Arrow.

    A float array goes to Arrow as it is (no Python float per value); the table equals
    :func:`trajectory_table` of the same log as rows.
    """
    return pa.table({k: pa.array(v) for k, v in columns.items()})


def _plain(value: Any) -> Any:
    """A numpy scalar as its Python value (JSON's fallback for a row's cells)."""
    if hasattr(value, "item") and callable(value.item):
        return value.item()
    raise TypeError(f"a result cell of type {type(value).__name__} is not a plain value")


def journal_line(row: Mapping[str, Any], vehicles: Sequence[Mapping[str, Any]] | None) -> bytes:
    """An episode's journal line: the CRC-32 of its JSON text (8 hex digits), a space, the text.

    The JSON object holds ``row`` and, for a platoon, ``vehicles`` (docs/runner.md, "Results").
    """
    entry: dict[str, Any] = {"row": row}
    if vehicles:
        entry["vehicles"] = list(vehicles)
    text = json.dumps(entry, separators=(",", ":"), default=_plain).encode()
    return b"%08x %s\n" % (zlib.crc32(text), text)


Entry = tuple[dict[str, Any], list[dict[str, Any]] | None]  # a row and its vehicle rows


def _parse_line(line: bytes) -> Entry | None:
    """The row and vehicle rows of a whole journal line; None for a torn or damaged one."""
    if len(line) < 10 or line[8:9] != b" ":
        return None
    text = line[9:]
    try:
        if int(line[:8], 16) != zlib.crc32(text):
            return None
        entry = json.loads(text)
        row = entry["row"]
        str(row["episode_id"])
    except (ValueError, KeyError, TypeError):
        return None
    return row, entry.get("vehicles")


def _journal_runs(journal: Path) -> list[tuple[int, Path]]:
    """The journal files of a folder with their run numbers, in run order."""
    runs = []
    for path in journal.glob("*.jsonl"):
        with contextlib.suppress(ValueError):
            runs.append((int(path.stem), path))
    return sorted(runs)


def read_journal(journal: Path) -> dict[str, Entry]:
    """Every episode with a whole journal line, by id (a later run's line replaces an earlier).

    The text after a file's last newline (a line cut short) and any line failing its check are
    skipped: their episodes run again.
    """
    entries: dict[str, Entry] = {}
    for _, path in _journal_runs(journal):
        with contextlib.suppress(OSError):
            for line in path.read_bytes().split(b"\n")[:-1]:
                if (entry := _parse_line(line)) is not None:
                    entries[str(entry[0]["episode_id"])] = entry
    return entries


def write_json(obj: Mapping[str, Any], path: Path) -> None:
    """Write ``obj`` as JSON to ``path`` atomically."""
    atomic_write_text(path, json.dumps(obj, indent=2, default=str))


def schema_version(batch_dir: Path) -> int | None:
    """The result-layout version of a batch folder; None for a folder holding no results."""
    path = batch_dir / SCHEMA
    if path.is_file():
        try:
            return int(json.loads(path.read_text(encoding="utf-8"))["schema_version"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise UserInputError(f"{path}: unreadable result schema file ({exc})") from None
    old_parts = any((batch_dir / _OLD_PARTS).glob("*.parquet"))
    has_results = (batch_dir / EPISODES).is_file() or old_parts
    return 1 if has_results else None


def check_schema(batch_dir: Path) -> None:
    """Refuse a folder of results written with another layout, saying what to do."""
    found = schema_version(batch_dir)
    if found is not None and found != SCHEMA_VERSION:
        raise UserInputError(
            f"{batch_dir}: results of layout version {found}, this sumo-acc writes version "
            f"{SCHEMA_VERSION}; rerun the batch into a new --out folder (or delete {batch_dir})"
        )


class ResultStore:
    """The results folder of one batch.

    One run's saves go to a journal file of their own, opened at the first save and closed
    by :meth:`close` (or the next :meth:`prepare`).
    """

    def __init__(self, root: str | Path, batch: str) -> None:
        self.dir = Path(root) / batch
        self.journal = self.dir / JOURNAL
        self.trajectories = self.dir / TRAJECTORIES
        self._entries: dict[str, Entry] | None = None  # the journal's, read once, then kept
        self._fd: int | None = None

    def prepare(self) -> None:
        """Check the layout version, create the folders, drop a killed run's temporary files."""
        check_schema(self.dir)
        self.close()
        self._entries = None
        for d in (self.dir, self.journal, self.trajectories):
            d.mkdir(parents=True, exist_ok=True)
            for tmp in d.glob(f"{_TMP_PREFIX}*"):
                with contextlib.suppress(OSError):
                    tmp.unlink()
        if not (self.dir / SCHEMA).is_file():
            write_json({"schema_version": SCHEMA_VERSION}, self.dir / SCHEMA)

    def _read(self) -> dict[str, Entry]:
        if self._entries is None:
            self._entries = read_journal(self.journal) if self.journal.is_dir() else {}
        return self._entries

    def done(self) -> set[str]:
        """Ids of the episodes that already have a result row."""
        return set(self._read())

    def _append(self, line: bytes) -> None:
        """Append one line to this run's journal file (created with the next run number)."""
        if self._fd is None:
            runs = _journal_runs(self.journal)
            path = self.journal / f"{(runs[-1][0] + 1) if runs else 1:04d}.jsonl"
            flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_APPEND
            self._fd = os.open(path, flags, 0o666)
        _write_all(self._fd, line)

    def close(self) -> None:
        """Close this run's journal file (the next save starts a new one)."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def save(
        self,
        record: Mapping[str, Any],
        trajectory: pa.Table | pd.DataFrame | bytes | None,
        vehicles: Sequence[Mapping[str, Any]] | None = None,
    ) -> None:
        """Store one finished episode: its log first, then its journal line.

        ``trajectory``: the log, or its file's bytes (:func:`encode_trajectory`). The journal
        line marks the episode done, so a run killed in between leaves no half episode.
        """
        eid = str(record["episode_id"])
        if isinstance(trajectory, bytes):
            _write_file(trajectory, self.trajectories / f"{eid}.parquet")
        elif trajectory is not None and len(trajectory):
            data = encode_trajectory(trajectory, eid)
            _write_file(data, self.trajectories / f"{eid}.parquet")
        rows = [dict(v) for v in vehicles] if vehicles else None
        self._append(journal_line(record, rows))
        self._read()[eid] = (dict(record), rows)

    def consolidate(
        self, ids: Iterable[str], known: Mapping[str, Mapping[str, Any]] | None = None
    ) -> pd.DataFrame:
        """Rebuild ``episodes.parquet`` from the journal's rows of ``ids`` (sorted by index).

        ``known``: rows already in memory by episode id (those saved by this run), taken as
        they are.
        """
        # One dict per row and one DataFrame at the end: a DataFrame per row and a concat
        # of thousands of them cost ~6x the memory and time (benchmarks/batch_soak.py).
        known = known or {}
        entries = self._read()
        rows: list[dict[str, Any]] = []
        for eid in sorted(set(ids)):
            if eid in known:
                rows.append(dict(known[eid]))
            elif eid in entries:
                rows.append(dict(entries[eid][0]))
        df = _frame(rows, ["index"])
        write_parquet(df, self.dir / EPISODES)
        self._consolidate_vehicles(sorted(set(ids)), entries)
        return df

    def _consolidate_vehicles(self, ids: list[str], entries: Mapping[str, Entry]) -> None:
        """Rebuild ``vehicles.parquet`` from the vehicle rows of ``ids`` (if any has some)."""
        found = [entries[eid][1] for eid in ids if eid in entries]
        rows = [dict(r) for vehicles in found if vehicles for r in vehicles]
        if not rows and not (self.dir / VEHICLES).is_file():
            return  # a single-ego batch has no vehicle table
        write_parquet(_frame(rows, ["index", "vehicle_index"]), self.dir / VEHICLES)

    def read_manifest(self) -> dict[str, Any]:
        """``batch.json`` of an earlier run, or an empty mapping."""
        path = self.dir / MANIFEST
        try:
            return json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return {}

    def write_manifest(self, manifest: Mapping[str, Any]) -> None:
        """Write ``batch.json``."""
        write_json(manifest, self.dir / MANIFEST)


def _frame(rows: list[dict[str, Any]], order: list[str]) -> pd.DataFrame:
    """Rows as a DataFrame sorted by ``order``; an all-missing column is float NaN.

    (A column no part has a value in is NaN, as concatenating the parts gave.)
    """
    df = pd.DataFrame(rows)
    if len(df):
        for column in df.columns[df.isna().all()]:
            df[column] = df[column].astype("float64")
        df = df.sort_values(order, kind="stable").reset_index(drop=True)
    return df


def load_vehicles(results_dir: str | Path) -> pd.DataFrame:
    """The vehicle table of a platoon batch folder (empty for a single-ego batch)."""
    check_schema(Path(results_dir))
    path = Path(results_dir) / VEHICLES
    return pd.read_parquet(path) if path.is_file() else pd.DataFrame()


def load_episodes(results_dir: str | Path) -> pd.DataFrame:
    """The consolidated table of a batch folder (``OUT/<batch>``), after its layout check."""
    check_schema(Path(results_dir))
    return pd.read_parquet(Path(results_dir) / EPISODES)


def load_trajectory(results_dir: str | Path, episode_id: str) -> pd.DataFrame:
    """The per-step log of one episode of a batch folder."""
    return pd.read_parquet(Path(results_dir) / TRAJECTORIES / f"{episode_id}.parquet")
