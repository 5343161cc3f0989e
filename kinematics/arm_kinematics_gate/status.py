"""Exit statuses of the ``kinematics`` command, in one place."""

from __future__ import annotations

from enum import IntEnum


class ExitStatus(IntEnum):
    """What a ``kinematics`` command's exit status means."""

    OK = 0  # every check passed / the command did what it was asked
    FAILED = 1  # a check failed, or a benchmark figure regressed
    BAD_INPUT = 2  # a KinematicsError or an argument error; one line on stderr
    NOT_CONVERGED = 3  # `kinematics ik`: the solver did not reach the target
    # The reader of stdout went away (`| head`): the status of a process killed by SIGPIPE.
    OUTPUT_CLOSED = 141
