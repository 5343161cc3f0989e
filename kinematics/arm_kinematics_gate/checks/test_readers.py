"""Every other reader of the arm's files reads the same kinematics as MuJoCo.

The three-way FK agreement proves the extraction and the FK arithmetic, but its hand FK and ikpy
chain are built from MuJoCo's reading of the file. These checks read the arm again with independent
parsers (:mod:`arm_kinematics_gate.readers`): ikpy's own MJCF reader, pinocchio's MJCF reader (the
``[readers]`` extra; skipped with the reason when it is not installed), and the arm's URDF twin
through ikpy's and pinocchio's URDF readers (when the spec names one: ``urdf`` and ``urdf_tip``), to
the spec's ``urdf_tolerance`` (default: round-off), recorded with the figures. An MJCF reader given
a file with an ``<include>`` it cannot follow reads MuJoCo's writing of it (includes resolved; the
figures record it). A failure names the first joint or body where the readings part, what differs
and by how much, and the constant base or tool transform that would explain it. A disagreement that
a known limitation of the reader explains (ikpy's default classes, pinocchio's root body, first
body and first ``<default>``, either's ``<frame>`` or ``eulerseq``:
:mod:`arm_kinematics_gate.readers.limits`) is an xfail that carries the same explanation, proven by
reading an equivalent rewrite of the file: the reader's fault, not the arm's. So is a valid MJCF a
reader cannot read at all. A URDF twin's differences always fail: they are the two files'.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget, check_settings
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.readers.chain import ReaderName, Reading
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.measure import ReaderReport
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.run import NotRun, Unreadable, reading
from arm_kinematics_gate.verify.junit import RecordFigure

# Configurations added to a failing example, so the explanation can fit constant transforms.
EXPLAIN_SAMPLES = 16


def judge(report: ReaderReport) -> None:
    """Fail on a disagreement; xfail, with the whole explanation, on a known reader limitation.

    A reader that misreads the file in a way it is known to (the report's note says how) is
    the reader's fault, not the arm's: the gate stays green and the summary shows it.
    """
    if report.note is not None:
        pytest.xfail(f"known limitation of {report.reader}: {report.text()}")
    pytest.fail(report.text(), pytrace=False)


@pytest.fixture(scope="session")
def mujoco_reference(arm: Arm) -> MujocoReference:
    """MuJoCo's poses of the arm, the reference of every reader."""
    return MujocoReference(arm)


@pytest.fixture(scope="session", params=list(ReaderName), ids=str)
def reader_reading(request: pytest.FixtureRequest, arm: Arm) -> Reading:
    """The arm as one independent reader reads it (skips, with the reason, a reader not run)."""
    twin = None if arm.reviewed is None else arm.reviewed.urdf
    failure = None
    try:
        built = reading(request.param, arm, twin)
    except KinematicsError as exc:
        failure = f"arm {arm.name!r}: {exc}"
    if failure is not None:
        # Outside the except: the failure is this line alone, not chained to the error.
        pytest.fail(failure, pytrace=False)
    if isinstance(built, NotRun):
        pytest.skip(f"{built.reader} not run: {built.reason}")
    if isinstance(built, Unreadable):
        pytest.xfail(f"known limitation of {built.reader}: {built.text()}")
    return built


@check_settings(max_examples=budget(dev=10, ci=25, thorough=500))
@given(data=st.data())
def test_reader_reads_the_arm_as_mujoco_does_anywhere_in_the_joint_ranges(
    arm: Arm, reader_reading: Reading, mujoco_reference: MujocoReference, data: st.DataObject
) -> None:
    """Each reader's joint lines, frames and tip equal MuJoCo's at any q in range."""
    q = data.draw(joint_configs(arm.spec), label="q")
    report = compare(reader_reading, mujoco_reference, q[None, :])
    if not report.agrees:
        extra = uniform_configs(arm.spec, np.random.default_rng(5), EXPLAIN_SAMPLES)
        judge(compare(reader_reading, mujoco_reference, np.vstack([q, extra])))


def test_reader_reads_the_arm_as_mujoco_does_on_a_uniform_sample(
    arm: Arm,
    reader_reading: Reading,
    mujoco_reference: MujocoReference,
    record_figure: RecordFigure,
) -> None:
    """Each reader agrees with MuJoCo on a uniform sample of the ranges; the worst is recorded."""
    count = budget(dev=50, ci=200, thorough=5000)
    q = uniform_configs(arm.spec, np.random.default_rng(20260101), count)
    report = compare(reader_reading, mujoco_reference, q)
    name = str(reader_reading.reader).replace("-", "_")
    record_figure(f"{name}_configurations", count)
    record_figure(f"{name}_worst_position_m", report.worst_position)
    record_figure(f"{name}_worst_rotation_rad", report.worst_rotation)
    if reader_reading.reader in (ReaderName.IKPY_URDF, ReaderName.PINOCCHIO_URDF):
        tolerance = reader_reading.tolerance
        record_figure(f"{name}_tolerance", f"{tolerance.position:g} m, {tolerance.rotation:g} rad")
    elif reader_reading.source != str(arm.mjcf):
        record_figure(f"{name}_read", reader_reading.source)  # MuJoCo's writing of the file
    if not report.agrees:
        judge(report)
