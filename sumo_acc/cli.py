"""Command-line interface: argument parsing only; each command calls the library.

Bad input (:class:`~sumo_acc.errors.UserInputError`) prints one line to stderr and exits with 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from sumo_acc.commands import COMMANDS
from sumo_acc.errors import UserInputError
from sumo_acc.threads import single_threaded_blas


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own errors: one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``sumo-acc`` parser with one sub-command per entry of :data:`COMMANDS`."""
    parser = _Parser(prog="sumo-acc", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sumo-acc`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with single_threaded_blas():
            return int(args.run(args) or 0)
    except UserInputError as exc:
        print(f"sumo-acc {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"sumo-acc {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
