"""Entry point of the ``kinematics`` command (also ``python -m arm_kinematics_gate``).

Each command module adds its own subcommands, their options beside the code that reads them:
``spec_cmd`` (init, spec), ``diff_cmd`` (diff, log), ``verify_cmd``, ``arms`` (the arm arguments,
and the arms command), ``pose_cmd`` (fk, ik), ``trajectories_cmd``, ``bench_cmd`` (bench, bench
compare, bench joints) and ``readers_cmd``. Every
:class:`~arm_kinematics_gate.errors.KinematicsError` becomes one line on stderr and exit status 2,
and so does every argument error, naming ``--help`` (argparse's usage block would hide the message
in a terminal log); no traceback reaches the user for bad input. ``verify`` exits 1 when a check
failed, ``spec --check`` when an MJCF lost its reviewed kinematics, ``diff`` when something
kinematic changed, ``readers`` when a reader disagrees, ``bench`` when a benchmark's own check
failed and ``bench compare`` on a regression; ``ik`` exits 3 when the solver did not converge.
Output cut short by its reader (``| head``) ends quietly with 141, as a process killed by SIGPIPE
does.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from arm_kinematics_gate.cli import (
    arms,
    bench_cmd,
    diff_cmd,
    pose_cmd,
    readers_cmd,
    spec_cmd,
    trajectories_cmd,
    verify_cmd,
)
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.status import ExitStatus


def one_line(text: str) -> str:
    """``text`` with control characters escaped as Python writes them.

    Error messages quote the user's input; a carriage return in an argument must not split
    the one error line in two.
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode() for c in text)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, like every other error of the command."""

    def error(self, message: str) -> NoReturn:
        """Print ``PROG: error: MESSAGE (see PROG --help)`` and exit with status 2."""
        line = one_line(f"{self.prog}: error: {message} (see {self.prog} --help)")
        self.exit(ExitStatus.BAD_INPUT, line + "\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``kinematics`` command.

    Each command's ``args.parser`` is its own parser, for the usage errors argparse cannot
    express (which arguments go together).
    """
    parser = _Parser(
        prog="kinematics", description="Kinematics verification for MuJoCo serial arms."
    )
    subcommands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    # The order of `kinematics --help`.
    for module in (
        spec_cmd,
        diff_cmd,
        verify_cmd,
        arms,
        pose_cmd,
        trajectories_cmd,
        bench_cmd,
        readers_cmd,
    ):
        module.add_parsers(subcommands)
    for command in subcommands.choices.values():
        command.set_defaults(parser=command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (argparse exits on its own errors)."""
    args = build_parser().parse_args(argv)
    try:
        status: int = args.handler(args)
    except KinematicsError as exc:
        print(one_line(f"kinematics: error: {exc}"), file=sys.stderr)
        return ExitStatus.BAD_INPUT
    except BrokenPipeError:
        # Not an error of ours; stdout goes to devnull so that the interpreter's final flush
        # of the closed pipe does not raise (and print) again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return ExitStatus.OUTPUT_CLOSED
    return status
