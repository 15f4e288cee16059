"""Every output place a sub-command takes is checked before any work starts (issue 10, item 7).

The sub-commands and their output options are read from ``sumo-acc --help`` itself, so a new
command (or a new output option) is covered as soon as it exists; it only needs its required
arguments in :data:`REQUIRED`.
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

import pytest

from .conftest import call

OUTPUT_OPTIONS = ("--out", "--trajectory")

# The smallest valid argument set of each sub-command (besides its output option).
REQUIRED: dict[str, tuple[str, ...]] = {
    "episode": ("--controller", "mpc"),
    "sumo": ("--route", "routes/cutin.rou.xml", "--controller", "mpc"),
    "batch": ("experiments/sec4_1_single.toml",),
    "reproduce": ("--no-report",),
    "hfm-speeds": (),
    "train": (),
    "table": ("com-single",),
    "replay": ("--fcd", "cutin.fcd.xml", "--route", "routes/cutin.rou.xml"),  # --out checked first
}


def _commands() -> list[str]:
    usage = call("--help").out
    return re.search(r"\{([a-z0-9,-]+)\}", usage).group(1).split(",")


def _outputs() -> list[tuple[str, str]]:
    pairs = []
    for cmd in _commands():
        text = call(cmd, "--help").out
        pairs += [(cmd, opt) for opt in OUTPUT_OPTIONS if re.search(rf"{opt}\b", text)]
    return pairs


def test_every_command_is_known_here():
    assert set(_commands()) == set(REQUIRED)


def _bad_places(option: str, tmp: Path) -> list[Path]:
    afile = tmp / "afile"
    afile.write_text("precious\n")
    name = "x.csv" if option == "--trajectory" else "out"
    places = [Path("/proc") / name, afile / name]  # unwritable even for root
    places.append(tmp if option == "--trajectory" else afile)  # a folder / an existing file
    return places


@pytest.mark.parametrize("check", [True, False], ids=["--check", "run"])
@pytest.mark.parametrize("command, option", _outputs())
def test_unwritable_output_is_one_line_before_work(command, option, check, tmp_path, monkeypatch):
    monkeypatch.chdir(Path(__file__).resolve().parents[2])  # relative paths of REQUIRED
    for place in _bad_places(option, tmp_path):
        args = [command, *REQUIRED[command], option, str(place)] + (["--check"] if check else [])
        res = call(*args)
        assert res.one_line_error, (args, res)
        assert option in res.err and res.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]  # nothing written
    assert (tmp_path / "afile").read_text() == "precious\n"


def test_output_options_exist_where_the_issue_names_them():
    pairs = set(_outputs())
    for pair in [
        ("episode", "--trajectory"),
        ("sumo", "--trajectory"),
        ("batch", "--out"),
        ("train", "--out"),
        ("reproduce", "--out"),
        ("hfm-speeds", "--out"),
    ]:
        assert pair in pairs


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_written_files_follow_the_umask(umask, tmp_path):
    traj = tmp_path / "new" / "traj.csv"
    old = os.umask(umask)
    try:
        res = call(
            "episode", "--controller", "ipo", "--x0", "1", "0", "0", "--trajectory", str(traj)
        )
    finally:
        os.umask(old)
    assert res.code == 0, res.err
    assert stat.S_IMODE(traj.stat().st_mode) == 0o666 & ~umask
