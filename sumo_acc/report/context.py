"""What every section of the report shares: the results, where to write, and what it found."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import pandas as pd

from sumo_acc.report.results import Method, Results

QUICK_NOTE = "quick smoke test, not the paper's experiment"


@dataclass
class Facts:
    """Our numbers the claims are re-tested on (filled by the sections; empty = not run)."""

    single_vs_ipo: dict[Method, float] = field(default_factory=dict)  # 4.1 [%]
    step_s_median: dict[Method, float] = field(default_factory=dict)  # 4.1 compute per step [s]
    grid_vs_ipo: dict[tuple[str, Method], float] = field(default_factory=dict)  # 4.2 [%]
    delay_vs_none: dict[tuple[Method, float], float] = field(default_factory=dict)  # 4.3 [%]
    # 4.3 against the delayed optimum (IPO planned for the delay) [%]
    delay_vs_delayed_ipo: dict[tuple[Method, float], float] = field(default_factory=dict)
    hfm_mpc_vs_drl: dict[float, float] = field(default_factory=dict)  # 4.4, by v0 [%]
    cycle_mpc_vs_drl: dict[str, float] = field(default_factory=dict)  # 4.5, by cycle [%]
    # safety section (sec_safety): cost vs the delayed IPO by (delay-table method, delay) [%]
    safety_delay: dict[tuple[str, float], float] = field(default_factory=dict)
    c4: tuple[str, str] | None = None  # safety section: claim c4's verdict and evidence


class FigureJob(NamedTuple):
    """A figure a section lets its own job draw (docs/experiments.md "Building the report").

    ``title``: its link's text in the section; ``rows``: the stored log rows it draws (how the
    jobs are ordered, longest first); ``draw``: draws and saves it, returning its path.
    """

    title: str
    rows: int
    draw: Callable[[], str]


@dataclass
class Context:
    """The results, the report folder and the facts found so far.

    ``elsewhere``: the names of the figures drawn by their own jobs (set by
    :mod:`sumo_acc.report.render`); a section only links those.
    """

    res: Results
    out: Path
    facts: Facts = field(default_factory=Facts)
    elsewhere: frozenset[str] = frozenset()

    @property
    def quick(self) -> bool:
        """Reduced results: numbers are shown, never compared with the paper."""
        return self.res.quick

    def title(self, text: str) -> str:
        """A figure title, marked as a smoke test for quick results."""
        return f"{text}\n({QUICK_NOTE})" if self.quick else text

    def figure(self, name: str, job: FigureJob) -> tuple[str, str]:
        """Figure ``name``'s link (title, path): drawn now, unless its own job draws it."""
        return job.title, f"figures/{name}.png" if name in self.elsewhere else job.draw()

    def write_table(self, rows: list[dict[str, Any]], name: str) -> None:
        """Write ``tables/<name>.csv``."""
        d = self.out / "tables"
        d.mkdir(parents=True, exist_ok=True)
        pd.DataFrame(rows).to_csv(d / f"{name}.csv", index=False)

    def paper_columns(self, row: dict[str, Any], ours: float | None, paper: float | None) -> None:
        """Add the paper's figure and the difference to ``row``, except for quick results."""
        if self.quick:
            return
        row["paper vs IPO [%]"] = paper
        row["diff [pp]"] = ours - paper if ours is not None and paper is not None else None
