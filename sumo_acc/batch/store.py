"""Results of a batch on disk: one Parquet row per episode, per-step logs beside them.

Layout of ``OUT/<batch name>/``::

    episodes.parquet            the batch's table, one row per planned episode (consolidated)
    parts/<episode id>.parquet  one row per finished episode, written as soon as it finishes
    vehicles.parquet            platoon batches: one row per (episode, vehicle), consolidated
    vehicle_parts/<id>.parquet  a platoon episode's vehicle rows, written before its part
    trajectories/<id>.parquet   the episode's per-step log (when the batch keeps them; a
                                platoon's has one row per (vehicle, step), ``vehicle`` first)
    batch.json                  the batch file's text, provenance, counts, and the timings of
                                every run of it (a resumed batch keeps the earlier runs')
    schema.json                 the version of the result layout the folder holds

The layout (the columns of a row and of a trajectory) has a version, :data:`SCHEMA_VERSION`;
resuming into or reporting on a folder of another version stops with a one-line error saying
what to do, so old and new columns are never mixed. Folders written before the version was
recorded are version 1.

Every file is written to a temporary name in the same folder and moved into place with
:func:`os.replace`, so a file either exists whole or not at all: a batch killed at any moment
(Ctrl-C or ``kill -9``) leaves only whole parts, and a rerun skips exactly the episodes that have
one. ``episodes.parquet`` is rebuilt from the parts, so it never holds a duplicate.

The per-episode files are not fsynced (that cost as much as writing them): a killed process
loses nothing the kernel has, and after an operating-system crash a part whose data never
reached the disk has no Parquet footer, so :meth:`ResultStore.done` does not count it and the
rerun runs that episode again. Rows and logs go to Arrow straight from Python values, without
a DataFrame (docs/runner.md, "Results").
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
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
SCHEMA_VERSION = 4
SCHEMA = "schema.json"
EPISODES = "episodes.parquet"
PARTS = "parts"
VEHICLES = "vehicles.parquet"
VEHICLE_PARTS = "vehicle_parts"
TRAJECTORIES = "trajectories"
MANIFEST = "batch.json"
_TMP_PREFIX = TMP_PREFIX


_FOOTER = b"PAR1"  # a Parquet file ends with its footer and these four bytes


def write_parquet(df: pd.DataFrame, path: Path) -> None:
    """Write ``df`` to ``path`` atomically (and durably: the consolidated table)."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    atomic_write(path, lambda tmp: pq.write_table(table, tmp))


# A per-episode file holds a few hundred values: Parquet's dictionary pages, statistics and
# compression cost more CPU than they save there (the data read back is the same).
_PART_OPTIONS = {"use_dictionary": False, "write_statistics": False, "compression": "none"}
_part_names = itertools.count()


def _write_part(table: pa.Table, path: Path) -> None:
    """Write a per-episode file atomically, without fsync (see the module docstring).

    Encoded in memory, then written by one system call to a temporary file created with the
    mode the umask allows (as :func:`sumo_acc.fileio.atomic_write`'s), and moved into place:
    pyarrow's own file handling (a file system look-up, a second open) cost as much as the
    encoding (docs/runner.md, "Where reproduce's time goes").
    """
    buf = pa.BufferOutputStream()
    pq.write_table(table, buf, **_PART_OPTIONS)
    tmp = path.parent / f"{_TMP_PREFIX}{os.getpid()}-{next(_part_names)}{path.suffix}"
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        try:
            with memoryview(buf.getvalue()) as data:
                written = 0
                while written < len(data):
                    written += os.write(fd, data[written:])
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


def _whole(path: Path) -> bool:
    """Whether ``path`` ends with a Parquet footer (a part written in full)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(-len(_FOOTER), os.SEEK_END)
            return fh.read() == _FOOTER
    except OSError:
        return False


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
    has_results = (batch_dir / EPISODES).is_file() or any((batch_dir / PARTS).glob("*.parquet"))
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
    """The results folder of one batch."""

    def __init__(self, root: str | Path, batch: str) -> None:
        self.dir = Path(root) / batch
        self.parts = self.dir / PARTS
        self.vehicle_parts = self.dir / VEHICLE_PARTS
        self.trajectories = self.dir / TRAJECTORIES

    def prepare(self) -> None:
        """Check the layout version, create the folders, drop a killed run's temporary files."""
        check_schema(self.dir)
        for d in (self.dir, self.parts, self.vehicle_parts, self.trajectories):
            d.mkdir(parents=True, exist_ok=True)
            for tmp in d.glob(f"{_TMP_PREFIX}*"):
                with contextlib.suppress(OSError):
                    tmp.unlink()
        if not (self.dir / SCHEMA).is_file():
            write_json({"schema_version": SCHEMA_VERSION}, self.dir / SCHEMA)

    def done(self) -> set[str]:
        """Ids of the episodes that already have a result row."""
        if not self.parts.is_dir():
            return set()
        return {
            p.stem
            for p in self.parts.glob("*.parquet")
            if not p.name.startswith(_TMP_PREFIX) and _whole(p)
        }

    def save(
        self,
        record: Mapping[str, Any],
        trajectory: pa.Table | pd.DataFrame | None,
        vehicles: Sequence[Mapping[str, Any]] | None = None,
    ) -> None:
        """Store one finished episode: its log and vehicle rows first, then its row.

        The episode's row marks it done, so a run killed in between leaves no half episode.
        """
        eid = str(record["episode_id"])
        if vehicles:
            _write_part(pa.Table.from_pylist([dict(v) for v in vehicles]), self._vpart(eid))
        if trajectory is not None and len(trajectory):
            if not isinstance(trajectory, pa.Table):
                trajectory = pa.Table.from_pandas(trajectory, preserve_index=False)
            ids = pa.array([eid] * len(trajectory), pa.string())
            traj = trajectory.add_column(0, "episode_id", ids)
            _write_part(traj, self.trajectories / f"{eid}.parquet")
        _write_part(pa.Table.from_pylist([dict(record)]), self.parts / f"{eid}.parquet")

    def consolidate(
        self, ids: Iterable[str], known: Mapping[str, Mapping[str, Any]] | None = None
    ) -> pd.DataFrame:
        """Rebuild ``episodes.parquet`` from the parts of ``ids`` (sorted by batch index).

        ``known``: rows already in memory by episode id (those saved by this run), which are
        then not read back from their parts.
        """
        # One dict per part and one DataFrame at the end: a DataFrame per part and a concat
        # of thousands of them cost ~6x the memory and time (benchmarks/batch_soak.py).
        known = known or {}
        rows: list[dict[str, Any]] = []
        for eid in sorted(set(ids)):
            path = self.parts / f"{eid}.parquet"
            if eid in known:
                rows.append(dict(known[eid]))
            elif path.exists():
                rows.extend(pq.ParquetFile(path).read().to_pylist())
        df = _frame(rows, ["index"])
        write_parquet(df, self.dir / EPISODES)
        self._consolidate_vehicles(sorted(set(ids)))
        return df

    def _vpart(self, eid: str) -> Path:
        return self.vehicle_parts / f"{eid}.parquet"

    def _consolidate_vehicles(self, ids: list[str]) -> None:
        """Rebuild ``vehicles.parquet`` from the vehicle parts of ``ids`` (if any has one)."""
        paths = [self._vpart(eid) for eid in ids if self._vpart(eid).is_file()]
        if not paths and not (self.dir / VEHICLES).is_file():
            return  # a single-ego batch has no vehicle table
        rows = [r for path in paths for r in pq.ParquetFile(path).read().to_pylist()]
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
