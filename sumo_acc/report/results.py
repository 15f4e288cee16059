"""Stored results as the report reads them: the paper's batches and method identities.

A method is identified by columns of the result rows (the controller's kind, for MPC its
horizon, for DRL its agent), never by a display label, so renaming a label cannot change what a
table selects. DRL rows are named by :mod:`sumo_acc.rl.agents` (recipe and training budget).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, NamedTuple

import pandas as pd

from sumo_acc.batch.store import EPISODES, MANIFEST, TRAJECTORIES, load_episodes
from sumo_acc.rl import agents

# The paper's sections and the batch (experiments/<name>.toml) that runs each.
BATCHES = {
    "4.1": "sec4_1_single",
    "4.2": "sec4_2_grids",
    "4.3": "sec4_3_delay",
    "4.4": "sec4_4_hfm_speeds",
    "4.5": "sec4_5_hfm_cycles",
}
# Beyond the paper (report section "agents", docs/experiments.md "The agents compared"): the
# shipped agents other than the default on the paper's sections, by the section each extends.
AGENT_BATCHES = {
    "4.2": "beyond_agents_grids",
    "4.3": "beyond_agents_delay",
    "4.4": "beyond_agents_hfm",
    "4.5": "beyond_agents_cycles",
}
AGENTS_KEY = "agents"  # reproduce --only key and report section
HORIZON_VARIANTS = "horizon_variants.json"  # written by sumo_acc.studies.horizon
_NAMES = {"drl": "DRL", "ipo": "IPO", "mpc": "MPC", "sumo-acc": "SUMO ACC"}


class Method(NamedTuple):
    """A controller as the tables group it: its kind, its horizon or its agent where it has one."""

    kind: str
    horizon: float | None = None
    agent: str | None = None  # a DRL agent's name (agents/<name>.zip)

    @property
    def label(self) -> str:
        """How tables and figures name it, e.g. ``MPC h=5 s``, ``DRL ddpg_com (recipe, ...)``."""
        if self.agent is not None:
            return agents.describe(self.agent)
        name = _NAMES.get(self.kind, self.kind)
        return f"{name} h={self.horizon:g} s" if self.horizon is not None else name

    @property
    def paper_key(self) -> tuple[str, float | None]:
        """The key of the paper's figures (``sumo_acc/paper.py``): kind and horizon."""
        return (self.kind, self.horizon)

    @classmethod
    def from_paper(cls, key: tuple[str, float | None]) -> Method:
        """Our method for a key of the paper's figures: its DRL is the default agent's row."""
        kind, horizon = key
        return cls(kind, horizon, agents.DEFAULT_AGENT if kind == "drl" else None)


DRL = Method.from_paper(("drl", None))  # the default agent: the one the claims are tested on
IPO = Method("ipo")
MPC5 = Method("mpc", 5.0)


def method_of(row: Any) -> Method:
    """The method of one result row (a namedtuple from ``itertuples`` or a Series).

    Read from the columns ``controller_kind``, ``horizon`` and ``agent`` (the config fields of
    the controllers that have them; null in the other rows, docs/batch.md "Columns"; a DRL row
    without an agent ran the default one).
    """
    h = getattr(row, "horizon", None)
    horizon = None if h is None or pd.isna(h) else float(h)
    kind = str(row.controller_kind)
    agent = agents.name_of(getattr(row, "agent", None)) if kind == "drl" else None
    return Method(kind, horizon, agent)


def with_methods(df: pd.DataFrame) -> pd.DataFrame:
    """``df`` with a ``method`` column of :class:`Method` values."""
    if df.empty:
        return df.assign(method=pd.Series(dtype=object))
    # the identifying columns only: a row of ~100 columns as a tuple costs most of the time
    ids = df[[c for c in ("controller_kind", "horizon", "agent") if c in df]]
    return df.assign(method=[method_of(r) for r in ids.itertuples()])


def pick(df: pd.DataFrame, method: Method) -> pd.DataFrame:
    """The rows of ``df`` (with a ``method`` column) that belong to ``method``."""
    return df[df["method"] == method] if len(df) else df


def agents_section(sec: str) -> str:
    """The key of :class:`Results`' table of the agents batch extending paper section ``sec``."""
    return f"{AGENTS_KEY} {sec}"


# every batch the report reads as a table, by its key in Results.tables
_TABLES = BATCHES | {agents_section(sec): name for sec, name in AGENT_BATCHES.items()}


class Results:
    """The stored batches of the paper's sections (and the agents compared) under one folder."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.tables: dict[str, pd.DataFrame] = {}
        self.manifests: dict[str, dict[str, Any]] = {}
        for sec, name in _TABLES.items():
            if (root / name / EPISODES).is_file():
                df = load_episodes(root / name)
                if len(df):
                    self.tables[sec] = with_methods(df)
                    self.manifests[sec] = json.loads((root / name / MANIFEST).read_text())
        meta = root / "reproduce.json"
        self.meta: dict[str, Any] = json.loads(meta.read_text()) if meta.is_file() else {}
        study = root / HORIZON_VARIANTS
        self.horizon_variants: dict[str, Any] | None = (
            json.loads(study.read_text()) if study.is_file() else None
        )

    @property
    def quick(self) -> bool:
        """Whether any section holds reduced (``[quick]``) results: a smoke test."""
        return bool(self.meta.get("quick")) or any(m.get("quick") for m in self.manifests.values())

    def ok(self, sec: str) -> pd.DataFrame:
        """Episodes of a section that ran (no failure)."""
        df = self.tables.get(sec)
        if df is None:
            return with_methods(pd.DataFrame())
        return df[df["status"] != "failed"]

    def trajectory(self, sec: str, episode_id: str) -> pd.DataFrame | None:
        """One episode's per-step log, if stored (the frame ``pandas.read_parquet`` reads)."""
        path = self.root / _TABLES[sec] / TRAJECTORIES / f"{episode_id}.parquet"
        if not path.is_file():
            return None
        return _read_log(path, None).to_pandas()

    def log_columns(self, sec: str, episode_id: str, names: tuple[str, ...]) -> list[Any] | None:
        """Some columns of one episode's per-step log as numpy arrays, if stored.

        Reads only those columns, without a DataFrame: the report's tables that read every
        episode's log (section 4.3's steady state) spend most of their time here.
        """
        path = self.root / _TABLES[sec] / TRAJECTORIES / f"{episode_id}.parquet"
        if not path.is_file():
            return None
        return [c.to_numpy() for c in _read_log(path, list(names)).columns]

    def logged(self, sec: str, episodes: pd.DataFrame) -> pd.DataFrame:
        """The first episode of each method in ``episodes`` with a stored per-step log."""
        root = self.root / _TABLES[sec] / TRAJECTORIES
        seen: set[Method] = set()
        keep = []
        for i, r in enumerate(episodes.itertuples()):
            if r.method not in seen and (root / f"{r.episode_id}.parquet").is_file():
                seen.add(r.method)
                keep.append(i)
        return episodes.iloc[keep]

    def trajectories(self, sec: str, episodes: pd.DataFrame) -> dict[Method, pd.DataFrame]:
        """The stored per-step logs of ``episodes``, keyed by method (first episode of each)."""
        out = {}
        for r in self.logged(sec, episodes).itertuples():
            t = self.trajectory(sec, r.episode_id)
            if t is not None:  # removed since :meth:`logged` looked
                out[r.method] = t
        return out


def _read_log(path: Path, columns: list[str] | None) -> Any:
    """A stored log (one small Parquet file) as an Arrow table, of ``columns`` or all.

    Read through the file itself in this thread: ``pyarrow.parquet.read_table`` (and so
    ``pandas.read_parquet``) goes through the datasets layer and a thread pool, about three
    times the CPU for a log of a few hundred rows (docs/experiments.md "Building the report").
    """
    import pyarrow.parquet as pq

    with pq.ParquetFile(path, pre_buffer=False) as f:
        return f.read(columns=columns, use_threads=False, use_pandas_metadata=True)


def pct(a: float, ref: float) -> float:
    """Relative difference of ``a`` from ``ref`` [%]."""
    return 100.0 * (a - ref) / ref if ref else math.nan
