"""Command-line interface: argument parsing only; each command calls the library.

Bad input (:class:`~sumo_acc.errors.UserInputError`) prints one line to stderr and exits with 2,
before any work starts. ``--check`` on any sub-command validates the arguments and every file
they name, then exits 0 without running anything. Building the parser imports nothing heavy
(no torch, SB3, CasADi, SciPy, libsumo, pandas): each command imports its machinery when it runs.
The rules are in ``docs/cli.md``.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from sumo_acc.commands import COMMANDS
from sumo_acc.errors import UserInputError

SIGPIPE_EXIT = 128 + 13  # the exit status of a Unix tool killed by SIGPIPE (``... | head``)

# One BLAS thread per process, as sumo_acc.threads explains. threadpoolctl limits only the pools
# already loaded; the libraries loaded later (numpy while the parser is built, SciPy and torch
# when a command runs) read these at load, and OpenBLAS then starts no thread pool at all
# (a large part of numpy's import: docs/cli.md, "Start-up").
_THREAD_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


# Every character str.splitlines breaks at (\x85 and the Unicode separators too).
_LINE_BREAKS: dict[str, str | int | None] = {
    c: repr(c)[1:-1] for c in "\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"
}


def _one_line(message: str) -> str:
    # A value quoted in a message may hold a line break (a file name, say): keep it one line.
    return message.translate(str.maketrans(_LINE_BREAKS))


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse's own errors: one line, exit 2
        self.exit(2, f"{self.prog}: error: {_one_line(message)}\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The ``sumo-acc`` parser with one sub-command per entry of :data:`COMMANDS`.

    ``only`` names the one command whose arguments are built (the others are listed with their
    help line but take no arguments): what :func:`main` parses with, so that a command imports
    no other command's modules (docs/cli.md, "Start-up"); ``""`` builds none (``sumo-acc
    --help``), ``None`` every command.
    """
    parser = _Parser(prog="sumo-acc", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in COMMANDS:
        p = sub.add_parser(command.name, help=command.help)
        if only is None or command.name == only:
            command.add_arguments(p)
            p.add_argument(
                "--check",
                action="store_true",
                help="validate the arguments and the files they name, then exit (run nothing)",
            )
    return parser


def _command_named(argv: Sequence[str]) -> str:
    # The top-level parser has no options but --help, so a command, if any, is the first word.
    return argv[0] if argv and not argv[0].startswith("-") else ""


def _quiet_stdout() -> None:
    # The reader went away: send what is still buffered to /dev/null so that the interpreter's
    # final flush does not raise again.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def _run(args: argparse.Namespace) -> int:
    if args.check:
        from sumo_acc.commands._common import check_passed

        args.validate(args)
        return check_passed(args)
    from sumo_acc.threads import single_threaded_blas

    with single_threaded_blas():
        return int(args.run(args) or 0)


def _exit_now(code: int) -> NoReturn:
    """End the process with ``code`` after the exit handlers, skipping the interpreter's teardown.

    The handlers (multiprocessing's, logging's, temporary folders') run as at a normal exit;
    what is skipped is unloading the modules a command imported (pandas, matplotlib and the
    report's, about half a second: docs/runner.md, "The main process").
    """
    import atexit

    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _quiet_stdout()
        code = SIGPIPE_EXIT
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sumo-acc`` console script.

    Run as the program (``argv`` None), a command that sets ``fast_exit`` (``reproduce``) ends
    the process itself once it has succeeded (:func:`_exit_now`); called with ``argv`` it
    returns.
    """
    for name in _THREAD_ENV:  # before anything imports numpy
        os.environ[name] = "1"
    words = sys.argv[1:] if argv is None else argv
    args = build_parser(_command_named(words)).parse_args(words)
    try:
        code = _run(args)
        sys.stdout.flush()
        if argv is None and code == 0 and getattr(args, "fast_exit", False):
            _exit_now(code)
        return code
    except UserInputError as exc:
        print(f"sumo-acc {args.command}: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        _quiet_stdout()
        return SIGPIPE_EXIT
    except KeyboardInterrupt:
        print(f"sumo-acc {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
