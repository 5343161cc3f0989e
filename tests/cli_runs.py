"""Runs of ``kinematics`` in this process, for the CLI's tests, and the CX4's arguments.

The command's output is read with pytest's ``capsys``; stderr must stay empty on success.
"""

from __future__ import annotations

import contextlib
import io
import json
from typing import Any

import pytest

from arm_kinematics_gate.cli.main import main
from tests.arms import CX4_EE, CX4_MJCF

# The CX4's MJCF and end effector, as the command takes them.
CX4 = (str(CX4_MJCF), "--ee", CX4_EE)


def run_cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    """Exit status and standard output of ``kinematics ARGS``, with stderr required empty."""
    status = main(list(args))
    out, err = capsys.readouterr()
    assert err == ""
    return status, out


def run_json(capsys: pytest.CaptureFixture[str], command: str, *args: str) -> tuple[int, Any]:
    """Exit status and the parsed ``--json`` output of ``kinematics COMMAND --json ARGS``."""
    status, out = run_cli(capsys, command, "--json", *args)
    return status, json.loads(out)


def run_captured(args: list[str]) -> tuple[int, str]:
    """Exit status and standard output of ``kinematics ARGS``, captured without ``capsys``.

    For hypothesis tests, where a function-scoped ``capsys`` would be shared by every example.
    """
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(args)
    return status, out.getvalue()
