"""The ``sumo-acc`` command: JSON output and one-line errors with exit code 2."""

import json
import subprocess
import sys

import pytest

from sumo_acc.cli import main

EPISODE_KEYS = {"cost", "e_min", "e_mean", "e_max", "jerk_min", "jerk_mean", "jerk_max", "wall_s"}


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "sumo_acc.cli", *args], capture_output=True, text=True, timeout=300
    )


def test_episode_json(tmp_path):
    traj = tmp_path / "traj.csv"
    proc = run_cli(
        "episode",
        "--controller",
        "mpc",
        "--horizon",
        "5",
        "--x0",
        "5",
        "5",
        "0",
        "--json",
        "--trajectory",
        str(traj),
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert EPISODE_KEYS <= set(out)
    assert out["config"]["x0"] == [5.0, 5.0, 0.0]
    assert out["git_revision"] and out["versions"]["casadi"]
    assert traj.read_text().startswith("t,")


def test_episode_table_output(capsys):
    assert main(["episode", "--controller", "ipo", "--x0", "0", "0", "0"]) == 0
    assert "cost" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--controller", "mpc", "--x0", "5", "5"], "--x0 must have 3 values"),
        (["--controller", "mpc", "--x0", "5", "nan", "0"], "finite"),
        (["--controller", "mpc", "--horizon", "2.55"], "multiple of dt"),
        (["--controller", "mpc", "--horizon", "0"], "positive"),
        (["--controller", "pid"], "invalid choice: 'pid'"),
        (["--controller", "mpc", "--delay", "-0.1"], "--delay"),
        (["--controller", "mpc", "--plant", "hover"], "invalid choice"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, needle, capsys):
    try:
        code = main(["episode", *args])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err
    assert len(err.strip().splitlines()) == 1, err


def test_bad_input_from_the_console_has_no_traceback():
    proc = run_cli("episode", "--controller", "mpc", "--horizon", "2.55")
    assert proc.returncode == 2
    assert proc.stderr.startswith("sumo-acc episode: error: MPC horizon (2.55 s)")
    assert "Traceback" not in proc.stderr


def test_params_file_and_its_errors(tmp_path, capsys):
    good = tmp_path / "acc.toml"
    good.write_text("[acc]\nt_g = 1.5\n")
    assert (
        main(["episode", "--controller", "mpc", "--horizon", "1", "--params", str(good), "--json"])
        == 0
    )
    assert json.loads(capsys.readouterr().out)["config"]["params"]["t_g"] == 1.5
    for text, needle in [
        ("[acc]\nu_min = 2.0\n", "u_min"),
        ("[acc]\ntime_gap = 1.0\n", "unknown key(s) time_gap"),
        ("[acc\n", "not valid TOML"),
        ("[mpc]\nh = 5\n", "unknown table(s) mpc"),
    ]:
        bad = tmp_path / "bad.toml"
        bad.write_text(text)
        assert main(["episode", "--controller", "mpc", "--params", str(bad)]) == 2
        err = capsys.readouterr().err
        assert needle in err and str(bad) in err and len(err.strip().splitlines()) == 1


def test_existing_trajectory_survives_bad_input(tmp_path):
    traj = tmp_path / "traj.csv"
    traj.write_text("precious\n")
    proc = run_cli("episode", "--controller", "mpc", "--x0", "1", "--trajectory", str(traj))
    assert proc.returncode == 2 and traj.read_text() == "precious\n"


def test_table_com_single_json():
    proc = run_cli("table", "com-single", "--json")
    assert proc.returncode == 0, proc.stderr
    rows = {r["method"]: r for r in json.loads(proc.stdout)["rows"]}
    assert rows["IPO"]["vs_ipo_pct"] == 0.0
    assert rows["MPC h=2.5 s"]["vs_ipo_pct"] > 900 and rows["MPC h=2.7 s"]["vs_ipo_pct"] > 900
    assert 0 <= rows["MPC h=5 s"]["vs_ipo_pct"] < 0.3
    assert rows["MPC h=5 s"]["paper_vs_ipo_pct"] == -0.02
    collapse = json.loads(proc.stdout)["collapse"]
    assert 2.5 <= collapse["collapsed_s"] < collapse["recovered_s"] <= 5.0
    assert collapse["recovered_s"] - collapse["collapsed_s"] == pytest.approx(0.1)


def test_the_parser_of_one_command_is_that_command_of_the_whole_parser():
    from sumo_acc.cli import build_parser
    from sumo_acc.commands import COMMANDS

    def options(parser, name):
        sub = next(a for a in parser._actions if a.dest == "command").choices[name]
        return [(a.dest, tuple(a.option_strings), a.default, a.help) for a in sub._actions]

    whole = build_parser()
    for command in COMMANDS:
        assert options(build_parser(command.name), command.name) == options(whole, command.name)
        assert "--check" in [s for a in options(whole, command.name) for s in a[1]]
    # Without a command only the names and help lines are built.
    listed = next(a for a in build_parser("")._actions if a.dest == "command").choices
    assert sorted(listed) == sorted(c.name for c in COMMANDS)
    assert all(len(p._actions) == 1 for p in listed.values())  # -h alone
