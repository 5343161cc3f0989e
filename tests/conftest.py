"""Fixtures of this project's own tests: the CX4 and Menagerie arms, one end-to-end verify run.

The arm checks themselves are the package's (:mod:`arm_kinematics_gate.checks`), run by its pytest
plugin on the arms ``pyproject.toml`` configures; the tests here check this program, always on these
arms. ``--slow`` adds the slow end-to-end sweeps.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.child_run import XDIST_WORKER_VARIABLES
from arm_kinematics_gate.model.spec_file import load_spec, save_spec
from arm_kinematics_gate.model.types import KinematicSpec
from tests.arms import CX4_EE, CX4_MJCF, CX4_SPEC, CX4_TASK, OTHER_ARMS, MenagerieArm
from tests.model_edits import shift_body, write_copy
from tests.network_guard import guarded_env, guarded_processes
from tests.user_repos import build_wheel
from tests.verify_runs import E2E_ARGS, CommandRun


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--slow",
        action="store_true",
        help="also run the slow end-to-end sweeps (marker slow): kinematics verify on the "
        "CX4 and every Menagerie arm, and -n 2 against one process",
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--slow"):
        return
    slow = pytest.mark.skip(reason="slow end-to-end sweep: run with --slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(slow)


@pytest.fixture
def nested_pytester(pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> pytest.Pytester:
    """pytester for a nested, top-level pytest run, also from inside an xdist worker."""
    for name in XDIST_WORKER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    return pytester


@pytest.fixture(scope="session")
def arm() -> Arm:
    """The CX4-A601C with its TCP site, loaded once."""
    return Arm.load(CX4_MJCF, CX4_EE)


@pytest.fixture(scope="session")
def reviewed_spec() -> KinematicSpec:
    """The CX4's reviewed, committed spec."""
    return load_spec(CX4_SPEC)


@pytest.fixture(scope="session", params=OTHER_ARMS, ids=lambda case: case.id)
def other_arm(request: pytest.FixtureRequest) -> Arm:
    """Each third-party Menagerie arm, loaded once."""
    case: MenagerieArm = request.param
    return Arm.load(case.mjcf, case.end_effector)


@pytest.fixture(scope="session")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """This project's wheel, built once from a copy of the checkout."""
    return build_wheel(tmp_path_factory.mktemp("wheel"))


@pytest.fixture(scope="session")
def altered_verify(tmp_path_factory: pytest.TempPathFactory) -> CommandRun:
    """`kinematics verify` on a CX4 copy with link3 moved 0.1 mm, run once in a fresh interpreter.

    MuJoCo's XML writer keeps 6 digits, so the reviewed spec is made from an unedited copy
    written the same way. The run's whole process tree logs (and refuses) every network
    connection attempt.
    """
    work = tmp_path_factory.mktemp("altered")
    spec = work / "copy.kinematics.toml"
    save_spec(Arm.load(write_copy(work / "copy.xml"), "end_effector").spec, spec)
    shutil.copy(CX4_TASK, work / "copy.task.toml")
    altered = write_copy(work / "altered.xml", shift_body("link3", (1e-4, 0, 0)))
    guard = tmp_path_factory.mktemp("network-guard")
    out = work / "reports"
    env = guarded_env(guard)
    env["HYPOTHESIS_STORAGE_DIRECTORY"] = str(work / "hypothesis")
    command = [
        sys.executable,
        "-m",
        "arm_kinematics_gate",
        "verify",
        str(altered),
        "--ee",
        "end_effector",
    ]
    command += ["--spec", str(spec), *E2E_ARGS, "--output-dir", str(out)]
    result = subprocess.run(
        command,
        cwd=work,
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
