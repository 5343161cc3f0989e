"""A child pytest run of a suite this package ships, on one arm, hermetic from the host repository.

``kinematics verify`` runs the shipped checks (:mod:`arm_kinematics_gate.checks`) and ``kinematics
bench`` the benchmarks (:mod:`arm_kinematics_gate.bench.suite`), each in a fresh interpreter, from
an installed wheel as well as from this checkout. The child reads none of the host repository's
pytest settings or conftests: it gets an empty ini file of its own (``-c``), the current folder as
rootdir (so relative paths read as the user wrote them) and a conftest boundary at the suite's
folder. The arm goes on the command line (``--spec`` and, when given, ``--mjcf`` / ``--ee``), each
option as one token.

Started from inside a pytest-xdist worker (as this project's own tests are under ``pytest
-n``), the child would inherit the worker's ``PYTEST_XDIST_*`` variables, and pytest-benchmark
would take itself for an xdist worker and disable timing, with a warning that the suite turns
into an error: those variables are dropped.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from arm_kinematics_gate.config import ArmConfig

XDIST_WORKER_VARIABLES = (
    "PYTEST_XDIST_WORKER",
    "PYTEST_XDIST_WORKER_COUNT",
    "PYTEST_XDIST_TESTRUNUID",
)
INI_NAME = "pytest.ini"
# The child's own settings: none of the host's; nothing but the ini section pytest requires.
INI_TEXT = (
    "[pytest]\n"
    "# Written by the kinematics command for one run of a suite it ships: the host\n"
    "# repository's pytest settings do not apply to it.\n"
)


def child_pytest_command(suite: Path, ini_folder: Path, arm: ArmConfig) -> list[str]:
    """The start of a hermetic child pytest command running ``suite`` on ``arm``.

    Args:
        suite: the folder of the shipped suite to run.
        ini_folder: a (temporary) folder to write the child's own ini file into.
        arm: the arm, whose plugin options go on the command line.

    Returns:
        The command up to the arm's options; callers append their own.
    """
    ini = ini_folder / INI_NAME
    ini.write_text(INI_TEXT, encoding="utf-8")
    return [
        sys.executable,
        "-m",
        "pytest",
        "-c",
        str(ini),
        f"--rootdir={Path.cwd()}",
        f"--confcutdir={suite}",
        # The cache only serves --lf/--ff; without it a run writes nothing into the folder.
        "-p",
        "no:cacheprovider",
        str(suite),
        *arm.pytest_args(),
    ]


def child_pytest_env(**variables: str) -> dict[str, str]:
    """This process's environment for a new, top-level pytest run, with ``variables`` set."""
    env = {k: v for k, v in os.environ.items() if k not in XDIST_WORKER_VARIABLES}
    return {**env, **variables}
