"""The independent readers on the real arms: no error on a valid file.

Every real arm's MJCF readers either read it (agreeing, or misreading only by a proven known
limitation) or cannot read it by a proven known limitation: never an error. Files with an
``<include>`` (the bimanual ALOHA scene, the SO-ARM100 scene) are read as MuJoCo writes them;
pinocchio reads the first top-level ``<default>`` only (SO101) and the first ``<body>`` of the
worldbody only (ALOHA).
"""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.readers.chain import ReaderName
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.limits import Fix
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

needs_pinocchio = pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
MJCF_READERS = [
    ReaderName.IKPY_MJCF,
    pytest.param(ReaderName.PINOCCHIO_MJCF, marks=needs_pinocchio),
]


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
