"""The argument parser of the ``kinematics`` command, built from each command's module.

Each command module adds its own subcommand (its options beside the code that reads them).
Argument errors are one line naming ``--help`` and exit status 2, like every other error of
the command (argparse's usage block would hide the message in a terminal log).
"""

from __future__ import annotations

import argparse
from typing import NoReturn

from arm_kinematics_gate.cli import (
    arms_cmd,
    bench_cmd,
    diff_cmd,
    pose_cmd,
    readers_cmd,
    spec_cmd,
    trajectories_cmd,
    verify_cmd,
)
from arm_kinematics_gate.status import ExitStatus


def one_line(text: str) -> str:
    """``text`` with line breaks and other control characters escaped as Python writes them.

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
    """The argument parser of the ``kinematics`` command."""
    parser = _Parser(
        prog="kinematics",
        description="Kinematics verification for MuJoCo serial arms.",
    )
    subcommands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    # The order of `kinematics --help`.
    spec_cmd.add_parsers(subcommands)
    diff_cmd.add_parsers(subcommands)
    verify_cmd.add_parser(subcommands)
    arms_cmd.add_parser(subcommands)
    pose_cmd.add_parsers(subcommands)
    trajectories_cmd.add_parser(subcommands)
    bench_cmd.add_parser(subcommands)
    readers_cmd.add_parser(subcommands)
    return parser
