"""Sub-commands of ``sumo-acc``: a name, a help line and the module that implements it.

Each module has ``add_arguments(parser)``, which adds the command's arguments and sets ``run``
and ``validate`` on the parser's defaults. The module is imported only to build the parser of
the command being run (or of every command, for ``build_parser()`` without a name), so
``sumo-acc --help`` imports none of them (docs/cli.md, "Start-up").

Adding a command: one module here and one entry in :data:`COMMANDS`.
"""

from __future__ import annotations

import argparse
import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """One sub-command: what ``sumo-acc --help`` lists, and where its arguments come from."""

    name: str
    help: str
    module: str  # imported by add_arguments only

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        """Import the command's module and add its arguments to ``parser``."""
        importlib.import_module(self.module).add_arguments(parser)


COMMANDS: tuple[Command, ...] = (
    Command(
        "episode", "run one episode without SUMO (COM or HFM plant)", "sumo_acc.commands.episode"
    ),
    Command(
        "table",
        "rebuild a COM table of the paper (computed in this command)",
        "sumo_acc.commands.table",
    ),
    Command(
        "hfm-speeds",
        "docs/experiments.md section 4.4: MPC and DRL on the Prius HFM, v0 = 0..25 m/s",
        "sumo_acc.commands.hfm",
    ),
    Command("sumo", "run one episode in a SUMO scenario (route file)", "sumo_acc.commands.sumo"),
    Command(
        "replay",
        "replay an episode's fcd output (sumo --sumo-option fcd-output=...)",
        "sumo_acc.commands.replay",
    ),
    Command(
        "batch",
        "run a batch file (scenarios x controllers x plants x seeds)",
        "sumo_acc.commands.batch",
    ),
    Command(
        "reproduce",
        "run the paper's experiments and write the report",
        "sumo_acc.commands.reproduce",
    ),
    Command(
        "train",
        "train a DRL agent on the COM (stable-baselines3, or JAX with --backend jax)",
        "sumo_acc.commands.train",
    ),
)
