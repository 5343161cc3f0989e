"""As a user would: the wheel in a fresh venv gates a repository holding only a Menagerie arm.

The repository has nothing of this project: one MJCF and its license. ``kinematics init`` then
``pytest`` passes with every check's id naming the arm; ``kinematics verify`` writes its report;
a kinematic edit of the MJCF fails the gate naming the element. A second repository with an
unrelated test file runs the same with the plugin as without it. The checks run in the dev
profile here (this is about installation and wiring; the checks themselves run at full
strength on the CX4 in this very session).
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.checks.profiles import Profile, profile_settings
from tests.arms import OTHER_ARMS
from tests.network_guard import guarded_env, guarded_processes
from tests.user_repos import Installed, install

UR5E = OTHER_ARMS[0]
DEV = {"HYPOTHESIS_PROFILE": "dev"}

UNRELATED_TESTS = """
import pytest
from hypothesis import given, strategies as st


@pytest.fixture
def arm():
    return "their own arm fixture"


def test_uses_their_arm(arm):
    assert arm == "their own arm fixture"


@given(st.integers())
def test_a_property(n):
    assert n + 0 == n
"""


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Installed:
    """This project's wheel, installed alone into a fresh virtual environment."""
    return install([wheel], tmp_path_factory.mktemp("install") / "venv")


@pytest.fixture(scope="module")
def user_repo(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A repository holding one arm: the UR5e MJCF (as MuJoCo writes it) and its license."""
    repo = tmp_path_factory.mktemp("robot-repo")
    models = repo / "models"
    models.mkdir()
    # Written by MuJoCo, so the later edit (also written by MuJoCo) changes nothing else.
    spec = mujoco.MjSpec.from_file(str(UR5E.mjcf))
    (models / "ur5e.xml").write_text(spec.to_xml(), encoding="utf-8")
    shutil.copy(UR5E.mjcf.parent / "LICENSE", models / "LICENSE")
    return repo


@dataclass(frozen=True)
class UserRuns:
    """What the user's commands did: init, then the rest at once (each its own process).

    Attributes:
        init: ``kinematics init models/ur5e.xml --ee attachment_site``.
        pytest: plain ``pytest`` in the repository, under the network guard.
        junit: its JUnit XML.
        guard: the network guard's log folder of that run.
        verify: ``kinematics verify`` (a selection of the checks).
        edited: ``pytest -k spec_gate`` in a copy with a kinematic edit of the MJCF.
        unrelated: per plugin state ("on", "off"): ``pytest -rA`` and ``pytest --fixtures``
            in a repository with an unrelated test file and no arm configured.
    """

    init: subprocess.CompletedProcess[str]
    pytest: subprocess.CompletedProcess[str]
    junit: Path
    guard: Path
    verify: subprocess.CompletedProcess[str]
    edited: subprocess.CompletedProcess[str]
    unrelated: dict[str, tuple[subprocess.CompletedProcess[str], subprocess.CompletedProcess[str]]]


@pytest.fixture(scope="module")
def runs(
    installed: Installed, user_repo: Path, tmp_path_factory: pytest.TempPathFactory
) -> UserRuns:
    """Every command of the user's path, the independent ones started together.

    They are separate processes, so on this 2-core machine running them side by side halves
    the module's time without changing what any of them sees.
    """
    init = installed.run(
        ["kinematics", "init", "models/ur5e.xml", "--ee", UR5E.end_effector], user_repo
    )
    edited = shutil.copytree(user_repo, tmp_path_factory.mktemp("edited") / "repo")
    mjcf = edited / "models" / "ur5e.xml"
    spec = mujoco.MjSpec.from_file(str(mjcf))
    body = spec.body("wrist_2_link")
    body.pos = np.asarray(body.pos) + np.array([0.0, 0.0, 1e-3])
    mjcf.write_text(spec.to_xml(), encoding="utf-8")
    unrelated = tmp_path_factory.mktemp("unrelated")
    (unrelated / "test_x.py").write_text(UNRELATED_TESTS, encoding="utf-8")
    (unrelated / "pyproject.toml").write_text('[project]\nname = "x"\n', encoding="utf-8")
    guard_dir = tmp_path_factory.mktemp("network-guard")
    guard = guarded_env(guard_dir)
    junit = user_repo.parent / "ur5e-junit.xml"
    pytest_args = ["python", "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    own_db = {"HYPOTHESIS_STORAGE_DIRECTORY": str(tmp_path_factory.mktemp("hypothesis"))}
    jobs: dict[str, Callable[[], subprocess.CompletedProcess[str]]] = {
        "pytest": lambda: installed.run(
            [*pytest_args, f"--junitxml={junit}"],
            user_repo,
            **DEV,
            PYTHONPATH=guard["PYTHONPATH"],
            NETWORK_GUARD_LOG=guard["NETWORK_GUARD_LOG"],
        ),
        # The gate and one figure-recording check: the plain run passes them all as well.
        "verify": lambda: installed.run(
            ["kinematics", "verify", "--profile", "dev", "-k", "spec_gate or hand_fk_batch"],
            user_repo,
            **own_db,
        ),
        "edited": lambda: installed.run([*pytest_args, "-k", "spec_gate"], edited, **DEV),
    }
    for plugin in ("on", "off"):
        args = ["python", "-m", "pytest", "-p", "no:cacheprovider", "-p", "no:randomly"]
        args += ["-p", "no:arm_kinematics_gate"] if plugin == "off" else []
        # -rA lists every test with its outcome.
        jobs[f"{plugin}-run"] = functools.partial(installed.run, [*args, "-q", "-rA"], unrelated)
        jobs[f"{plugin}-fixtures"] = functools.partial(
            installed.run, [*args, "--fixtures"], unrelated
        )
    with ThreadPoolExecutor(max_workers=4) as pool:
        done = {name: pool.submit(job) for name, job in jobs.items()}
        results = {name: future.result() for name, future in done.items()}
    return UserRuns(
        init=init,
        pytest=results["pytest"],
        junit=junit,
        guard=guard_dir,
        verify=results["verify"],
        edited=results["edited"],
        unrelated={p: (results[f"{p}-run"], results[f"{p}-fixtures"]) for p in ("on", "off")},
    )


def test_the_wheel_holds_the_plugin_the_checks_and_the_benchmarks(installed: Installed) -> None:
    """The wheel ships the pytest11 entry point, the checks, the benchmark suite and py.typed."""
    names = subprocess.run(
        ["unzip", "-Z1", str(installed.wheel)], capture_output=True, text=True, check=True
    ).stdout.split()
    for path in (
        "arm_kinematics_gate/checks/plugin.py",
        "arm_kinematics_gate/checks/conftest.py",
        "arm_kinematics_gate/checks/test_spec_gate.py",
        "arm_kinematics_gate/bench/suite/conftest.py",
        "arm_kinematics_gate/py.typed",
    ):
        assert path in names
    # One import package, under its own name: nothing of the wheel is importable as kinematics.
    assert {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")} == {
        "arm_kinematics_gate"
    }
    (entry_points,) = [n for n in names if n.endswith(".dist-info/entry_points.txt")]
    text = subprocess.run(
        ["unzip", "-p", str(installed.wheel), entry_points], capture_output=True, text=True
    ).stdout
    assert "[pytest11]\narm_kinematics_gate = arm_kinematics_gate.checks.plugin" in text
    assert not any(n.startswith("tests/") for n in names)


def test_init_writes_the_spec_beside_the_mjcf_and_configures_pytest(
    runs: UserRuns, user_repo: Path
) -> None:
    """init: models/ur5e.kinematics.toml naming its MJCF, listed in a new pyproject.toml."""
    assert runs.init.returncode == 0, runs.init.stderr
    spec = user_repo / "models" / "ur5e.kinematics.toml"
    doc = tomllib.loads(spec.read_text(encoding="utf-8"))
    assert (doc["mjcf"], doc["end_effector"]) == ("ur5e.xml", UR5E.end_effector)
    config = tomllib.loads((user_repo / "pyproject.toml").read_text(encoding="utf-8"))
    assert config == {"tool": {"kinematics": {"specs": ["models/ur5e.kinematics.toml"]}}}


def test_pytest_in_the_user_repository_passes_every_check_named_by_the_arm(runs: UserRuns) -> None:
    """Plain `pytest` runs the shipped checks on the UR5e: exit 0, ids name it, no network."""
    run = runs.pytest
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr
    # pytest and whatever it starts (importing mujoco probes its GLFW library in a child).
    processes, attempts = guarded_processes(runs.guard)
    assert processes >= 1
    assert attempts == []
    cases = list(ET.parse(runs.junit).getroot().iter("testcase"))
    names = [case.get("name", "") for case in cases]
    assert all(re.search(r"\[ur5e(-|\])", name) for name in names), names
    # Docstrings and example counts reach the JUnit XML; HYPOTHESIS_PROFILE=dev is honoured.
    three_way = next(c for c in cases if c.get("name", "").startswith("test_end_effector_pose"))
    properties = {p.get("name"): p.get("value") for p in three_way.iter("property")}
    assert properties["description"].startswith("ikpy, MuJoCo and the hand FK give the same")
    # dev runs 15 examples (hypothesis may add one it replays), ci 100: dev was honoured.
    examples = int(properties["hypothesis_examples"])
    assert profile_settings(Profile.DEV).max_examples <= examples
    assert examples < profile_settings(Profile.CI).max_examples
    checks = {name.split("[")[0] for name in names}
    assert {
        "test_mjcf_kinematics_match_the_reviewed_spec",
        "test_end_effector_pose_agrees_three_ways_over_full_joint_ranges",
        "test_turning_last_joint_moves_tcp_by_chord_of_its_radius",
        "test_unreachable_targets_are_never_reported_reached",
        "test_fast_solvers_stay_inside_the_limits_for_any_target",
        "test_round_trip_from_one_fixed_seed_always_succeeds_with_ours",
    } <= checks


def test_verify_from_the_wheel_writes_the_report_into_the_repositorys_reports(
    runs: UserRuns, user_repo: Path
) -> None:
    """`kinematics verify` with no argument verifies the configured arm: exit 0, report."""
    assert runs.verify.returncode == 0, runs.verify.stdout + runs.verify.stderr
    report = (user_repo / "reports" / "verify-ur5e.md").read_text(encoding="utf-8")
    assert report.startswith("# Kinematics verification: `ur5e.xml`\n\n**PASSED**")
    assert "| gated against | `models/ur5e.kinematics.toml` (reviewed spec) |" in report
    # The shipped checks only: no test of this project reached the user's report.
    assert "tests/" not in report
    assert "test_spec_gate.py" in report


def test_a_kinematic_edit_of_the_mjcf_fails_the_gate_naming_the_element(runs: UserRuns) -> None:
    """wrist_2_link moved 1 mm (through MjSpec): pytest exits 1 and names body and quantity."""
    run = runs.edited
    assert run.returncode == 1, run.stdout + run.stderr
    assert "body 'wrist_2_link' translation:" in run.stdout
    assert "1 change(s)" in run.stdout


def test_an_unrelated_repository_runs_the_same_with_the_plugin_as_without(runs: UserRuns) -> None:
    """No arm configured: same tests, same outcome, same fixtures, with and without the plugin."""
    seen = {
        plugin: (
            outcome.returncode,
            _lines(outcome.stdout, "PASSED", "FAILED", "ERROR", "SKIPPED"),
            _fixture_names(fixtures.stdout),
        )
        for plugin, (outcome, fixtures) in runs.unrelated.items()
    }
    passed = ["PASSED test_x.py::test_uses_their_arm", "PASSED test_x.py::test_a_property"]
    assert seen["on"][:2] == (0, passed)
    assert seen["on"] == seen["off"]


def _lines(text: str, *starts: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith(starts)]


def _fixture_names(text: str) -> list[str]:
    return sorted(line.split()[0] for line in text.splitlines() if line and not line[0].isspace())
