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
from dataclasses import dataclass
from pathlib import Path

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


@dataclass(frozen=True)
class ArmOptions:
    """The arm of a child run, as pytest options of the plugin.

    Attributes:
        spec: the spec file (it names the MJCF and the end effector), or None for an MJCF and
            end effector alone (a run that gates nothing: the benchmarks).
        mjcf: the MJCF file, when it is not the one the spec names.
        end_effector: the end effector, when it is not the spec's.
    """

    spec: Path | None
    mjcf: Path | None = None
    end_effector: str | None = None

    def __post_init__(self) -> None:
        if self.spec is None and (self.mjcf is None or self.end_effector is None):
            raise ValueError("an arm without a spec needs both its MJCF and its end effector")

    def pytest_args(self) -> list[str]:
        """``--spec=...`` (absolute) when set, and ``--mjcf=...`` / ``--ee=...`` when set.

        One token each: a separate value would look like a test path to pytest's first pass
        over the arguments, before the plugin has declared these options.
        """
        args = [] if self.spec is None else [f"--spec={self.spec.resolve()}"]
        if self.mjcf is not None:
            args.append(f"--mjcf={self.mjcf.resolve()}")
        if self.end_effector is not None:
            args.append(f"--ee={self.end_effector}")
        return args


def child_pytest_command(suite: Path, ini_folder: Path, arm: ArmOptions) -> list[str]:
    """The start of a hermetic child pytest command running ``suite`` on ``arm``.

    Args:
        suite: the folder of the shipped suite to run.
        ini_folder: a folder to write the child's own ini file into (a temporary one).
        arm: the arm's options.

    Returns:
        ``python -m pytest -c INI --rootdir CWD --confcutdir SUITE -p no:cacheprovider SUITE
        ARM_OPTIONS``; callers append their own options.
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
