"""``reproduce``: a section that reads others' results runs them with it; how the program ends."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from sumo_acc.cli import main
from sumo_acc.commands.reproduce import EXPERIMENTS, _chosen
from sumo_acc.report.results import AGENT_BATCHES, AGENTS_KEY


def test_the_agents_key_runs_the_paper_sections_it_reads() -> None:
    sections = [e.section for e in _chosen([AGENTS_KEY])]
    assert sections == [*AGENT_BATCHES, AGENTS_KEY]  # in EXPERIMENTS' order, nothing twice


@pytest.mark.parametrize("only", [None, ["4.1"], ["4.2", "safety"]])
def test_sections_without_needs_run_as_chosen(only) -> None:
    expected = [e.section for e in EXPERIMENTS if only is None or e.section in only]
    assert [e.section for e in _chosen(only)] == expected


def test_every_needed_section_is_a_section() -> None:
    known = {e.section for e in EXPERIMENTS}
    assert all(set(e.needs) <= known - {e.section} for e in EXPERIMENTS)


# ``sumo-acc reproduce`` as the program: an exit handler registered before it and everything it
# printed must come out, and the results must be on disk, although the process skips the
# interpreter's teardown (sumo_acc.cli._exit_now).
_AS_PROGRAM = """
import atexit, sys
atexit.register(lambda: print("exit handler ran", flush=True))
from sumo_acc.cli import main
sys.argv = ["sumo-acc", "reproduce", "--out", sys.argv[1], "--only", "4.4", "--quick",
            "--workers", "0", "--no-report", "--no-progress"]
sys.exit(main())
"""


def test_reproduce_as_the_program_ends_after_its_exit_handlers(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-c", _AS_PROGRAM, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[-1] == "exit handler ran"
    assert any(line.startswith("total wall time:") for line in lines)
    assert len(pd.read_parquet(tmp_path / "quick" / "sec4_4_hfm_speeds" / "episodes.parquet"))
    assert json.loads((tmp_path / "quick" / "reproduce.json").read_text())["experiments"]


def test_reproduce_called_with_arguments_returns(tmp_path: Path, capsys) -> None:
    argv = ["reproduce", "--out", str(tmp_path), "--only", "4.4", "--quick", "--workers", "0"]
    assert main([*argv, "--no-report", "--no-progress"]) == 0  # a caller's process goes on
    assert "total wall time:" in capsys.readouterr().out
