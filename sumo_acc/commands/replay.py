"""``sumo-acc replay``: watch a stored episode in sumo-gui from its fcd output."""

from __future__ import annotations

import argparse
import subprocess
import tempfile
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sub-command's arguments (its name and help are in :data:`sumo_acc.commands.COMMANDS`)."""
    p.add_argument("--fcd", required=True, type=Path, help="the episode's fcd output (XML)")
    p.add_argument("--route", required=True, type=Path, help="the episode's route file")
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="only write the replay's .sumocfg into DIR and print the sumo-gui command",
    )
    p.add_argument(
        "--delay", type=int, default=100, help="sumo-gui's delay per step [ms] (100: real time)"
    )
    p.set_defaults(run=run, validate=validate)


def validate(args: argparse.Namespace) -> None:
    """Output folder writable, files exist, a display unless only writing (one-line errors)."""
    from sumo_acc.errors import UserInputError
    from sumo_acc.fileio import check_output_dir
    from sumo_acc.traffic.replay import replayed
    from sumo_acc.traffic.session import check_display

    if args.out is not None:
        check_output_dir(args.out, "--out")
    if not args.fcd.is_file():
        raise UserInputError(f"--fcd {args.fcd} does not exist")
    replayed(args.route)
    if args.delay < 0:
        raise UserInputError(f"--delay must be >= 0 ms, got {args.delay}")
    if args.out is None:
        check_display("sumo-acc replay", "write the configuration with --out DIR instead")


def run(args: argparse.Namespace) -> int:
    """Write the replay configuration; open it in sumo-gui unless ``--out``."""
    validate(args)
    from sumo_acc.traffic.replay import write_replay
    from sumo_acc.traffic.session import sumo_binary, sumo_env

    if args.out is not None:
        cfg = write_replay(args.fcd, args.route, args.out)
        print(f"{sumo_binary('sumo-gui')} -c {cfg} --delay {args.delay}")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        cfg = write_replay(args.fcd, args.route, Path(tmp))
        gui = [str(sumo_binary("sumo-gui")), "-c", str(cfg), "--delay", str(args.delay)]
        return subprocess.run([*gui, "--start"], env=sumo_env(), check=False).returncode
