"""Building the parser imports nothing heavy; each command loads only what it runs (item 16).

Whole-process wall times are measured by ``benchmarks/cli_startup.py``, not asserted here.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

HEAVY = ("torch", "stable_baselines3", "casadi", "scipy", "libsumo", "pandas", "matplotlib")
# Not heavy as such, but a tenth of a second or more of start-up each (docs/cli.md, "Start-up")
SLOW = ("gymnasium", "scipy.linalg", "numba", "importlib.metadata")
ROOT = Path(__file__).resolve().parents[2]


def _loaded_after(*argv: str, watch: tuple[str, ...] = HEAVY) -> list[str]:
    code = (
        "import json, sys\n"
        "from sumo_acc.cli import main\n"
        "try:\n"
        f"    main({list(argv)!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        f"heavy = {watch!r}\n"
        "print(json.dumps(sorted(m for m in heavy if m in sys.modules)), file=sys.stderr)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT
    )
    return json.loads(proc.stderr.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "argv",
    [
        ("--help",),
        ("episode", "--help"),
        ("train", "--help"),
        ("sumo", "--route", "routes/cutin.rou.xml", "--controller", "mpc", "--check"),
        ("train", "--out", "/tmp/sumo-acc-startup-test", "--check"),
        ("episode", "--controller", "mpc", "--check"),
    ],
)
def test_parser_and_checks_import_nothing_heavy(argv):
    assert _loaded_after(*argv) == []


def test_drl_episode_runs_without_torch_sb3_casadi_scipy_or_pandas():
    assert _loaded_after("episode", "--controller", "drl", "--x0", "5", "5", "0") == []


def test_mpc_episode_loads_no_torch_sumo_or_pandas():
    loaded = _loaded_after("episode", "--controller", "mpc", "--x0", "5", "5", "0")
    assert not {"torch", "stable_baselines3", "libsumo", "pandas", "matplotlib"} & set(loaded)


@pytest.mark.parametrize(
    "argv",
    [
        ("--help",),
        ("episode", "--controller", "mpc", "--x0", "5", "5", "0"),
        ("episode", "--controller", "drl", "--x0", "5", "5", "0"),
        ("episode", "--controller", "mpc", "--plant", "hfm", "--check"),
    ],
)
def test_commands_load_no_gymnasium_scipy_linalg_numba_or_metadata(argv):
    assert _loaded_after(*argv, watch=SLOW) == []


def test_help_imports_no_command_module_and_no_numpy():
    commands = tuple(f"sumo_acc.commands.{m}" for m in ("episode", "train", "batch", "_common"))
    assert _loaded_after("--help", watch=("numpy", *commands)) == []


def test_a_command_imports_only_its_own_module():
    others = ("sumo_acc.commands.train", "sumo_acc.commands.batch", "sumo_acc.commands.sumo")
    assert _loaded_after("episode", "--controller", "mpc", "--check", watch=others) == []
