"""The independent readers on the real arms: no error on a valid file, and SO101's twin.

Every real arm's MJCF readers either read it (agreeing, or misreading only by a proven known
limitation) or cannot read it by a proven known limitation: never an error. Files with an
``<include>`` (the bimanual ALOHA scene, the SO-ARM100 scene) are read as MuJoCo writes them;
pinocchio reads the first top-level ``<default>`` only (SO101) and the first ``<body>`` of the
worldbody only (ALOHA). SO101's URDF, exported to 6 significant digits, agrees with its MJCF to
the declared ``urdf_tolerance`` and no closer, and a joint origin moved by 10 times it is named.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.readers.chain import ReaderName
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.limits import Fix
from arm_kinematics_gate.readers.measure import ReaderReport
from arm_kinematics_gate.readers.pinocchio_reader import MISSING, pinocchio_available
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.run import NotRun, Unreadable, reading
from tests.arms import (
    ALOHA_LEFT,
    ALOHA_RIGHT,
    REAL_ARMS,
    SO101,
    SO_ARM100_SCENE,
    MenagerieArm,
)
from tests.cli_runs import run_cli
from tests.urdf_twins import edited_urdf, set_child

needs_pinocchio = pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
MJCF_READERS = [
    ReaderName.IKPY_MJCF,
    pytest.param(ReaderName.PINOCCHIO_MJCF, marks=needs_pinocchio),
]
URDF_READERS = [
    ReaderName.IKPY_URDF,
    pytest.param(ReaderName.PINOCCHIO_URDF, marks=needs_pinocchio),
]
SO101_URDF = SO101.mjcf.parent / "so101_new_calib.urdf"
# The URDF's tip link is turned a quarter turn about y from the MJCF's gripperframe site; its
# 6 digits leave 3.8e-6 m and 1.6e-5 rad at the tip: declared with a margin.
SO101_TWIN = UrdfTwin(
    SO101_URDF,
    "gripper_frame_link",
    tool=(0.0, 0.0, 0.0, 0.0, math.pi / 2, 0.0),
    tolerance=(1e-5, 5e-5),
)


@pytest.mark.parametrize("name", MJCF_READERS, ids=str)
@pytest.mark.parametrize("real", REAL_ARMS, ids=[a.id for a in REAL_ARMS])
def test_an_mjcf_reader_reads_every_real_arm_or_says_why_not(
    real: MenagerieArm, name: ReaderName
) -> None:
    """No error: agreement, a proven misreading, or a proven cannot-read (the check's xfail)."""
    arm = Arm.load(real.mjcf, real.end_effector)
    built = reading(name, arm, None)
    assert not isinstance(built, NotRun)
    if isinstance(built, Unreadable):
        assert built.why.after.agrees or built.why.rest is not None, built.text()
        return
    q = uniform_configs(arm.spec, np.random.default_rng(2), 24)
    report = compare(built, MujocoReference(arm), q)
    assert report.agrees or report.note is not None, report.text()


@pytest.mark.parametrize("name", MJCF_READERS, ids=str)
def test_a_scene_that_includes_its_arm_is_read_as_mujoco_writes_it(name: ReaderName) -> None:
    """The SO-ARM100 scene includes the arm: each reader reads MuJoCo's writing, and says so."""
    arm = Arm.load(SO_ARM100_SCENE.mjcf, SO_ARM100_SCENE.end_effector)
    built = reading(name, arm, None)
    assert not isinstance(built, NotRun | Unreadable)
    assert built.source.startswith(f"MuJoCo's writing of {arm.mjcf} with its <include>s")
    assert f"{name} does not follow <include>: on the file itself" in built.source


@needs_pinocchio
def test_pinocchio_reads_only_the_first_top_level_default_a_proven_limitation() -> None:
    """SO101 declares its joints' class in a second <default>: pinocchio's IndexError, explained."""
    arm = Arm.load(SO101.mjcf, SO101.end_effector)
    built = reading(ReaderName.PINOCCHIO_MJCF, arm, None)
    assert isinstance(built, Unreadable)
    assert built.problem == "pinocchio cannot build a model (IndexError: unordered_map::at)"
    found = {(f.element, f.fix) for f in built.why.limitations}
    assert found == {("class 'sts3215'", Fix.ONE_DEFAULT), ("class 'backlash'", Fix.ONE_DEFAULT)}
    assert built.why.after.agrees


@needs_pinocchio
@pytest.mark.parametrize("real", [ALOHA_LEFT, ALOHA_RIGHT], ids=["left", "right"])
def test_pinocchio_reads_only_the_first_body_of_the_worldbody(real: MenagerieArm) -> None:
    """Each ALOHA arm comes after the table: moved first, pinocchio reads it (root pose aside)."""
    arm = Arm.load(real.mjcf, real.end_effector)
    built = reading(ReaderName.PINOCCHIO_MJCF, arm, None)
    assert isinstance(built, Unreadable)
    root = arm.spec.frames[0].name
    assert {(f.element, f.fix) for f in built.why.limitations} == {
        (f"body {root!r}", Fix.FIRST_BODY)
    }
    assert built.source is not None
    assert "with its <include>s resolved" in built.text()


def test_the_readers_command_explains_a_reader_that_cannot_read_and_never_crashes(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """SO101 and the ALOHA scene: exit 1 with each reason; no traceback, nothing on stderr."""
    status, out = run_cli(capsys, "readers", str(SO101.mjcf), "--ee", SO101.end_effector)
    assert status == 1
    if pinocchio_available():
        assert "pinocchio-mjcf: cannot read this valid MJCF (pinocchio cannot build" in out
    args = (str(ALOHA_LEFT.mjcf), "--ee", ALOHA_LEFT.end_effector, "--samples", "20")
    status, out = run_cli(capsys, "readers", *args)
    assert status == 1
    assert f"ikpy-mjcf (MuJoCo's writing of {ALOHA_LEFT.mjcf} with its <include>s" in out


def twin_report(name: ReaderName, twin: UrdfTwin) -> ReaderReport:
    """The SO101 twin compared with MuJoCo on a fixed sample."""
    arm = Arm.load(SO101.mjcf, SO101.end_effector)
    built = reading(name, arm, twin)
    assert not isinstance(built, NotRun | Unreadable)
    q = uniform_configs(arm.spec, np.random.default_rng(1), 100)
    return compare(built, MujocoReference(arm), q)


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_so101s_exported_twin_agrees_to_its_declared_tolerance_and_no_closer(
    name: ReaderName,
) -> None:
    """With urdf_tolerance [1e-5 m, 5e-5 rad] the pair agrees; at round-off it does not."""
    report = twin_report(name, SO101_TWIN)
    assert report.agrees, report.text()
    assert (report.tolerance.position, report.tolerance.rotation) == (1e-5, 5e-5)
    assert "(tolerance 1e-05 m, 5e-05 rad, ranges 5e-05)" in report.text()
    assert 1e-6 < report.worst_position < 1e-5
    assert 1e-5 < report.worst_rotation < 5e-5
    assert not twin_report(name, replace(SO101_TWIN, tolerance=None)).agrees


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_a_twin_joint_moved_by_ten_times_its_tolerance_is_named(
    name: ReaderName, tmp_path: Path
) -> None:
    """wrist_flex's origin 1e-4 m off across its axis: where the readings part, by 1e-4 m."""
    edit = set_child("origin", "xyz", "-0.1348 0.0052 3.62355e-17")  # x was -0.1349
    urdf = edited_urdf(tmp_path / "so101.urdf", "wrist_flex", edit, source=SO101_URDF)
    report = twin_report(name, replace(SO101_TWIN, urdf=urdf))
    first = report.first
    assert first is not None, report.text()
    assert first.where == "joint 'wrist_flex' (body 'wrist')"
    assert first.size == pytest.approx(1e-4, rel=0.05)
