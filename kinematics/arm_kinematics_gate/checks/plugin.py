"""The pytest plugin (entry point ``pytest11``): the arm checks in the host repository's run.

The plugin is a guest in other people's test runs. It declares its options (``--mjcf``,
``--ee``, ``--spec``) and otherwise does nothing until an arm is configured, by
``[tool.kinematics] specs`` in the ``pyproject.toml`` at pytest's rootdir or by those options.
Until then it has imported pytest, the standard library and :mod:`arm_kinematics_gate.table`
only: a host's run with no arm pays for parsing one TOML file. With an arm it:

- registers the hypothesis profiles ``dev``, ``ci`` and ``thorough`` (loading the one
  ``HYPOTHESIS_PROFILE`` names, when it is set) and the ``arm_kinematics_gate`` marker;
- adds the shipped checks (:mod:`arm_kinematics_gate.checks`) to the run when pytest collects its
  configured test paths or the current folder (a plain ``pytest``, with or without arm
  options); ``pytest tests/x.py`` runs only that file, and ``pytest --pyargs
  arm_kinematics_gate.checks`` only the checks.

The checks' own fixtures and hooks live in the checks package's ``conftest.py``, so they are
visible to the checks alone.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from arm_kinematics_gate.table import PYPROJECT, has_arm_table

if TYPE_CHECKING:
    from arm_kinematics_gate.config import ArmConfig

PACKAGE = "arm_kinematics_gate"
CHECKS_DIR = Path(__file__).resolve().parent
# The marker of the shipped checks (`-m "not arm_kinematics_gate"` deselects them).
MARKER = PACKAGE
ARM_OPTIONS = ("--spec", "--mjcf", "--ee")
ARMS = pytest.StashKey[tuple["ArmConfig", ...]]()


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--mjcf``, ``--ee`` and ``--spec``: check one arm instead of the configured ones."""
    group = parser.getgroup(PACKAGE, "arm kinematics checks (arm-kinematics-gate)")
    group.addoption(
        "--spec",
        type=Path,
        default=None,
        help="reviewed kinematic spec of the arm to check (it names its MJCF and end effector); "
        "replaces the arms of [tool.kinematics] specs",
    )
    group.addoption(
        "--mjcf",
        type=Path,
        default=None,
        help="MJCF file of the arm to check (default: the one the spec names)",
    )
    group.addoption(
        "--ee",
        default=None,
        help="end-effector site or body name (default: the spec's; site:NAME / body:NAME)",
    )


def run_arms(config: pytest.Config) -> tuple[ArmConfig, ...]:
    """The arms of this run: the one the options name, else those of ``[tool.kinematics]``."""
    return config.stash.get(ARMS, ())


def _find_arms(config: pytest.Config) -> tuple[ArmConfig, ...]:
    """The arm the options name, else those of ``[tool.kinematics]`` (none when neither).

    Raises:
        pytest.UsageError: the options name no whole arm, or the table is malformed.
    """
    spec, mjcf, ee = (config.getoption(name) for name in ARM_OPTIONS)
    pyproject = config.rootpath / PYPROJECT
    # Relative to the current folder when inside it: the arms' spec and MJCF paths, and every
    # message naming them, then read as the user wrote them in [tool.kinematics].
    if pyproject.is_relative_to(Path.cwd()):
        pyproject = pyproject.relative_to(Path.cwd())
    if spec is mjcf is ee is None and not has_arm_table(pyproject):
        return ()
    # Imported only now: a host with no arm configured must not pay for the library.
    from arm_kinematics_gate.config import ArmConfig, read_pyproject
    from arm_kinematics_gate.errors import KinematicsError

    try:
        named = ArmConfig.from_options(spec, mjcf, ee)
        return read_pyproject(pyproject) if named is None else (named,)
    except KinematicsError as exc:
        raise pytest.UsageError(str(exc)) from None


def pytest_configure(config: pytest.Config) -> None:
    """Find the arms; with any, register profiles and marker and add the checks to the run."""
    arms = _find_arms(config)
    config.stash[ARMS] = arms
    if not arms:
        return
    from hypothesis import settings

    from arm_kinematics_gate.checks.profiles import (
        PROFILE_VARIABLE,
        active_profile,
        register_profiles,
    )

    register_profiles()
    if PROFILE_VARIABLE in os.environ:
        settings.load_profile(active_profile().value)
    config.addinivalue_line(
        "markers", f"{MARKER}: an arm kinematics check shipped by arm-kinematics-gate"
    )
    # A plain `pytest` (its testpaths, or the current folder) runs the checks too; explicit
    # paths run just those (`kinematics bench` passes its benchmark suite, `verify` the checks).
    explicit = config.args_source is pytest.Config.ArgsSource.ARGS
    if not explicit and not _names_checks(config.args):
        config.args.append(str(CHECKS_DIR))


def _names_checks(args: list[str]) -> bool:
    """Whether the run's arguments already collect the checks (a path or ``--pyargs``)."""
    for arg in args:
        if arg.split("::")[0] in (f"{PACKAGE}.checks", PACKAGE):
            return True
        path = Path(arg.split("::")[0])
        try:
            resolved = path.resolve()
        except OSError:
            continue
        # The checks folder, a module in it, or a folder that holds it (as this checkout does).
        if CHECKS_DIR in (resolved, *resolved.parents) or resolved in CHECKS_DIR.parents:
            return True
    return False
