"""Run the shipped checks on one arm in a fresh interpreter and read their results.

``kinematics verify`` is a front end to the very checks a plain ``pytest`` runs in the arm's
repository, never a second copy of them: it starts ``python -m pytest`` on the checks package
(:mod:`arm_kinematics_gate.checks`) with the arm's ``--spec`` (hermetic from the host repository's
own tests and settings, see :mod:`arm_kinematics_gate.child_run`), the hypothesis profile in
``HYPOTHESIS_PROFILE`` and, on request, pytest-xdist's ``-n``; the checks' JUnit XML carries every
outcome, failure text, figure, docstring and example count back.
"""

from __future__ import annotations

import importlib.util
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest

from arm_kinematics_gate.checks.plugin import CHECKS_DIR
from arm_kinematics_gate.checks.profiles import PROFILE_VARIABLE, Profile
from arm_kinematics_gate.child_run import child_pytest_command, child_pytest_env
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import SuiteRunError
from arm_kinematics_gate.progress import Progress, run_watched
from arm_kinematics_gate.verify.junit import SuiteResult, parse_junit


@dataclass(frozen=True)
class SuiteOptions:
    """How to run the checks.

    Attributes:
        profile: hypothesis profile.
        workers: pytest-xdist's ``-n`` value (``auto``, ``logical`` or a count), or None to
            run in one process.
        select: a pytest ``-k`` expression to run only the matching checks, or None for all.
    """

    profile: Profile = Profile.CI
    workers: str | None = None
    select: str | None = None


@dataclass(frozen=True)
class SuiteRun:
    """A finished pytest run.

    Attributes:
        command: the command line that ran the checks.
        status: pytest's exit status (0 or 1).
        summary: pytest's closing line, e.g. ``120 passed, 4 skipped in 9.1s``.
        result: the checks read from its JUnit XML.
    """

    command: tuple[str, ...]
    status: int
    summary: str
    result: SuiteResult


def pytest_command(
    *, arm: ArmConfig, junit: Path, options: SuiteOptions, ini_folder: Path
) -> tuple[str, ...]:
    """The command line that runs the checks on one arm.

    Args:
        arm: the arm's spec (and MJCF / end effector when they are not the spec's).
        junit: where pytest writes its JUnit XML.
        options: workers and selection (the profile goes in the environment).
        ini_folder: a temporary folder for the child's own ini file.
    """
    command = [*child_pytest_command(CHECKS_DIR, ini_folder, arm), "-q", f"--junitxml={junit}"]
    if options.workers is not None:
        command += ["-n", options.workers]
    if options.select is not None:
        command += ["-k", options.select]
    return tuple(command)


def run_suite(
    *, arm: ArmConfig, options: SuiteOptions, progress: Progress | None = None
) -> SuiteRun:
    """Run the checks on one arm and read their results.

    Args:
        arm: the arm's spec (and MJCF / end effector when they are not the spec's).
        options: profile, workers, selection.
        progress: where to show the run's progress, or None.

    Raises:
        SuiteRunError: pytest-xdist missing for ``-n``, or pytest ended without a verdict
            (usage error, internal error, interrupted, no check selected).
    """
    if options.workers is not None and importlib.util.find_spec("xdist") is None:
        raise SuiteRunError(f"-n {options.workers} needs pytest-xdist: pip install pytest-xdist")
    env = child_pytest_env(**{PROFILE_VARIABLE: options.profile.value})
    with tempfile.TemporaryDirectory(prefix="kinematics-verify-") as tmp:
        junit = Path(tmp) / "junit.xml"
        command = pytest_command(arm=arm, junit=junit, options=options, ini_folder=Path(tmp))
        proc = run_watched(command, env, progress, capture=True)
        lines = [line for line in (proc.stdout + proc.stderr).splitlines() if line.strip()]
        verdict = proc.returncode in (pytest.ExitCode.OK, pytest.ExitCode.TESTS_FAILED)
        if not verdict or not junit.is_file():
            tail = " | ".join(lines[-3:]) or "no output"
            raise SuiteRunError(f"pytest exited with status {proc.returncode}: {tail}")
        result = parse_junit(junit)
    # With -q pytest's last line is its tally, e.g. "120 passed, 4 skipped in 9.12s".
    summary = next((line.strip("= ") for line in reversed(proc.stdout.splitlines()) if line), "")
    return SuiteRun(command=command, status=proc.returncode, summary=summary, result=result)
