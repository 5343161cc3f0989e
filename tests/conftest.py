"""Fixtures of the tests of this program itself: one end-to-end verify run, shared."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import CX4_MJCF, CX4_SPEC, ROOT
from tests.network_guard import guarded_env, guarded_processes

# The end-to-end verify runs of the default suite check the command's mechanics, so they run
# a part of the suite in the dev profile: the gate, checks that record figures, property
# tests (example counts) and CX4-only checks (skipped on other files). The suite's checks
# themselves run at full strength in this very session; `pytest --slow` runs verify on the
# whole suite for every arm. Each full run costs 12-35 s here, over the 60 s budget.
E2E_ARGS = ("--profile", "dev", "-k", "gate or batch or chapter")


@dataclass(frozen=True)
class CommandRun:
    """A finished ``kinematics`` command.

    Attributes:
        status: exit status.
        stdout: its standard output.
        stderr: its standard error.
        output_dir: the folder it wrote into.
        processes: Python processes of the run that loaded the network guard.
        attempts: network connection attempts they logged.
    """

    status: int
    stdout: str
    stderr: str
    output_dir: Path
    processes: int
    attempts: tuple[str, ...]


@pytest.fixture(scope="session")
def cx4_verify(tmp_path_factory: pytest.TempPathFactory) -> CommandRun:
    """`kinematics verify` on the CX4 with its committed spec, run once in a fresh interpreter.

    Its whole process tree logs (and refuses) every network connection attempt.
    """
    guard = tmp_path_factory.mktemp("network-guard")
    out = tmp_path_factory.mktemp("reports")
    env = guarded_env(guard)
    env["HYPOTHESIS_STORAGE_DIRECTORY"] = str(tmp_path_factory.mktemp("hypothesis"))
    command = [sys.executable, "-m", "kinematics", "verify", str(CX4_MJCF), "--ee", "end_effector"]
    command += ["--spec", str(CX4_SPEC), *E2E_ARGS, "--output-dir", str(out)]
    result = subprocess.run(
        command,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    processes, attempts = guarded_processes(guard)
    return CommandRun(
        result.returncode, result.stdout, result.stderr, out, processes, tuple(attempts)
    )
