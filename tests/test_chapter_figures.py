"""The CX4-A601C model reproduces the figures of the book chapter (reference digest)."""

from __future__ import annotations

import math

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.fk.ikpy_fk import IkpyArm
from arm_kinematics_gate.fk.tolerance import CHORD_M, FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.transforms import quat_angle, vector_angle
from tests.chapter_figures import (
    CHAPTER_TABLE,
    FIRST_POSE_DEG,
    FIRST_POSE_TCP,
    TCP_IN_MOUNT,
    TCP_RADIUS_ABOUT_J6,
    TOOL_MOUNT,
    ZERO_POSE_FLANGE,
    ZERO_POSE_TCP,
)


def test_spec_reproduces_the_chapter_kinematic_table(arm: Arm) -> None:
    """Joint offsets, axes and ranges, tool mount and TCP are those of the chapter's table."""
    # Compared by meaning, to round-off (FK_POSITION_M, FK_ROTATION_RAD): an equivalent rewrite
    # of the MJCF (ranges in degrees, a rotation as euler, an axis scaled) compiles with a few
    # ulps of its own, and a rotation is the same as a quaternion q or -q.
    by_joint = {j.name: (f, j) for f in arm.spec.frames for j in f.joints}
    assert list(by_joint) == list(CHAPTER_TABLE)
    for name, (offset, axis, limits) in CHAPTER_TABLE.items():
        frame, joint = by_joint[name]
        np.testing.assert_allclose(frame.translation, offset, atol=FK_POSITION_M, err_msg=name)
        assert quat_angle(frame.rotation, (1, 0, 0, 0)) <= FK_ROTATION_RAD, name
        assert vector_angle(joint.axis, axis) <= FK_ROTATION_RAD, name
        np.testing.assert_allclose(joint.range, limits, rtol=0, atol=FK_POSITION_M, err_msg=name)
    mount, site = arm.spec.frames[-2:]
    assert (mount.name, site.name) == ("gripper_mount", "end_effector")
    np.testing.assert_allclose(mount.translation, TOOL_MOUNT, atol=FK_POSITION_M)
    np.testing.assert_allclose(site.translation, TCP_IN_MOUNT, atol=FK_POSITION_M)
    for frame in (mount, site):
        assert quat_angle(frame.rotation, (1, 0, 0, 0)) <= FK_ROTATION_RAD, frame.name


def test_zero_pose_puts_the_tcp_at_the_chapter_point(arm: Arm) -> None:
    """At q = 0 every FK puts the gripper TCP at (-0.4605, 0, 0.612535)."""
    q = np.zeros(arm.spec.n_joints)
    for fk in (arm.ikpy.forward, arm.mujoco.forward, arm.hand.forward):
        np.testing.assert_allclose(fk(q)[:3, 3], ZERO_POSE_TCP, rtol=0, atol=FK_POSITION_M)


def test_zero_pose_without_tool_puts_the_flange_at_the_chapter_point(arm: Arm) -> None:
    """Without the tool link, ikpy's end point at q = 0 is the flange, (-0.34, 0, 0.61)."""
    flange = IkpyArm(arm.spec, tool_link=False).forward(np.zeros(arm.spec.n_joints))[:3, 3]
    np.testing.assert_allclose(flange, ZERO_POSE_FLANGE, rtol=0, atol=FK_POSITION_M)


def test_first_chapter_fk_row_is_reproduced(arm: Arm) -> None:
    """The chapter's first random pose (seed 42) lands on its printed TCP in all three FKs."""
    q = np.random.default_rng(42).uniform(-0.5, 0.5, 6)
    np.testing.assert_array_equal(np.round(np.degrees(q), 1), FIRST_POSE_DEG)
    for fk in (arm.ikpy.forward, arm.mujoco.forward, arm.hand.forward):
        # The chapter prints five decimals: agreement to half a unit of the last one.
        np.testing.assert_allclose(fk(q)[:3, 3], FIRST_POSE_TCP, rtol=0, atol=5e-6)


def test_chapter_five_poses_agree_to_round_off(arm: Arm) -> None:
    """The chapter's five poses: ikpy, MuJoCo and hand FK agree (it saw 2.52e-16 m)."""
    q = np.random.default_rng(42).uniform(-0.5, 0.5, (5, 6))
    mj = arm.mujoco.forward(q)[:, :3, 3]
    for other in (arm.ikpy.forward(q)[:, :3, 3], arm.hand.forward(q)[:, :3, 3]):
        assert np.max(np.linalg.norm(other - mj, axis=1)) <= FK_POSITION_M


def test_tcp_sits_2_535_mm_off_the_j6_axis(arm: Arm) -> None:
    """Only the 0.002535 m radial part of the tool offset turns with J6, at any pose."""
    rng = np.random.default_rng(5)
    for q in rng.uniform(arm.spec.lower, arm.spec.upper, (20, 6)):
        anchors, axes = arm.mujoco.joint_axes(q)
        offset = arm.mujoco.position(q) - anchors[-1]
        radius = np.linalg.norm(offset - (offset @ axes[-1]) * axes[-1])
        assert abs(radius - TCP_RADIUS_ABOUT_J6) <= FK_POSITION_M


def test_turning_j6_by_one_radian_moves_the_tcp_2_4_mm(arm: Arm) -> None:
    """J6 from 0 to 1 rad moves the TCP by 2 * 0.002535 * sin(0.5) = 0.0024 m."""
    q = np.zeros(6)
    q1 = q.copy()
    q1[5] = 1.0
    chord = float(np.linalg.norm(arm.mujoco.position(q1) - arm.mujoco.position(q)))
    assert round(chord, 4) == 0.0024
    assert abs(chord - 2 * TCP_RADIUS_ABOUT_J6 * math.sin(0.5)) <= CHORD_M
