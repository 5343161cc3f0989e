"""Entry point of the ``kinematics`` command (also ``python -m arm_kinematics_gate``).

Commands: ``spec`` (extract the reviewed spec; ``--check`` an MJCF against it), ``verify``
(run the checks on an arm and write its report), ``fk`` (end-effector pose of a joint vector),
``ik`` (joint vector for a position), ``trajectories`` (the wrist-jump cures side by side),
``bench`` (IK and FK timing).

Every :class:`~arm_kinematics_gate.errors.KinematicsError` becomes one line on stderr and exit
status 2, and so does every argument error; no traceback reaches the user for bad input. ``verify``
exits 1 when a check failed, ``spec --check`` when an MJCF lost its reviewed kinematics, ``ik``
exits 3 when the solver did not converge. Output cut short by its reader (``| head``) ends quietly
with 141, as a process killed by SIGPIPE does.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

from arm_kinematics_gate.cli.parser import build_parser, one_line
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.status import ExitStatus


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
