"""Small batch files for the batch tests: cheap episodes (short MPC horizons, 1-2 s episodes)."""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

import pandas as pd
import pytest

SMALL = """
[batch]
name = "small"
seeds = [0]

[params]
episode_s = 1.0

[[scenarios]]
name = "pair"
kind = "com"
x0 = [[5.0, 5.0, 0.0], [-2.5, 0.0, 2.0]]

[[controllers]]
kind = "mpc"
horizon = [0.5, 1.0]

[[plants]]
kind = "com"
delay = [0.0, 0.2]
"""

# 12 COM episodes of 2 s (MPC h = 1 s), long enough to interrupt a batch mid-way.
KILL_BATCH = """
[batch]
name = "killme"

[params]
episode_s = 2.0

[[scenarios]]
name = "grid"
kind = "com"
grid = "normal"

[quick]
max_states = 12

[[controllers]]
kind = "mpc"
horizon = 1.0
"""


def n_parts(journal: Path) -> int:
    """Episodes with a whole line in a batch's resume journal (``OUT/<batch>/journal``)."""
    from sumo_acc.batch.store import read_journal

    return len(read_journal(journal)) if journal.is_dir() else 0


# ``sumo-acc`` as a terminal starts it: SIGINT raises KeyboardInterrupt. A shell without job
# control starts background jobs (``cmd &``) with SIGINT ignored, and Python keeps an inherited
# SIG_IGN, so the Ctrl-C tests would otherwise depend on how the test run itself was started.
TERMINAL_CLI = [
    sys.executable,
    "-c",
    "import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
    "from sumo_acc.cli import main; sys.exit(main())",
]


def batch_cmd(path: Path, out: Path) -> list[str]:
    """A ``sumo-acc batch`` command line (the file's [quick] version on 2 workers)."""
    return [
        *TERMINAL_CLI,
        "batch",
        str(path),
        "--quick",
        "--workers",
        "2",
        "--out",
        str(out),
        "--no-progress",
    ]


# Columns that differ between two runs of the same episode (timings, process, clock).
VOLATILE = {
    "wall_s",
    "episode_wall_s",
    "build_s",
    "started_utc",
    "pid",
    "host",
    "solve_s_median",
    "solve_s_p99",
    "solve_s_max",
    "solve_s_total",
    "sumo_step_us_median",
    "highway_step_us_median",
}


def _stable(df: pd.DataFrame) -> pd.DataFrame:
    return df[[c for c in df.columns if c not in VOLATILE]].reset_index(drop=True)


@pytest.fixture
def stable():
    """stable(df) -> the episode table without its run-dependent columns."""
    return _stable


def _write(tmp_path: Path, text: str, name: str = "batch.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


@pytest.fixture
def write(tmp_path: Path):
    """write(text, name="batch.toml") -> path of a batch file in tmp_path."""
    return lambda text, name="batch.toml": _write(tmp_path, text, name)


@pytest.fixture
def small_text() -> str:
    return SMALL


@pytest.fixture
def small_batch(tmp_path: Path) -> Path:
    return _write(tmp_path, SMALL)
