"""The last joint moves the end effector only through the fixed tool link after it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import check_settings
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.fk.ikpy_fk import IkpyArm
from arm_kinematics_gate.fk.tolerance import CHORD_M
from arm_kinematics_gate.model.types import JointType


@pytest.fixture(scope="session")
def ikpy_without_tool(arm: Arm) -> IkpyArm:
    """The ikpy chain with the fixed tool link left out (the chapter's trap)."""
    return IkpyArm(arm.spec, tool_link=False)


@pytest.fixture(scope="session")
def last_hinge(arm: Arm) -> int:
    """Index of the last joint, which must be a hinge for the chord law to apply."""
    if arm.spec.joints[-1].type is not JointType.HINGE:
        pytest.skip("the last joint is not a hinge")
    return arm.spec.n_joints - 1


def radius_about_last_axis(arm: Arm, q: np.ndarray, point: np.ndarray) -> float:
    """Distance of ``point`` from the last joint's axis, with the axis taken from MuJoCo."""
    anchors, axes = arm.mujoco.joint_axes(q)
    offset = point - anchors[-1]
    return float(np.linalg.norm(offset - (offset @ axes[-1]) * axes[-1]))


def turned(q: np.ndarray, index: int, theta: float) -> np.ndarray:
    """q (n,) with joint ``index`` turned by theta [rad]."""
    out = q.copy()
    out[index] += theta
    return out


@check_settings()
@given(data=st.data(), theta=st.floats(-math.pi, math.pi))
def test_turning_last_joint_moves_tcp_by_chord_of_its_radius(
    arm: Arm, last_hinge: int, data: st.DataObject, theta: float
) -> None:
    """Turning the last joint by theta moves the TCP by 2 r sin(theta/2), in every FK."""
    q = data.draw(joint_configs(arm.spec), label="q")
    q2 = turned(q, last_hinge, theta)
    r = radius_about_last_axis(arm, q, arm.mujoco.position(q))
    expected = 2 * r * abs(math.sin(theta / 2))
    for name, fk in [
        ("ikpy", arm.ikpy.forward),
        ("MuJoCo", arm.mujoco.forward),
        ("hand", arm.hand.forward),
    ]:
        chord = float(np.linalg.norm(fk(q2)[:3, 3] - fk(q)[:3, 3]))
        assert abs(chord - expected) <= CHORD_M, f"{name}: chord {chord!r}, expected {expected!r}"


@check_settings()
@given(data=st.data(), theta=st.floats(-math.pi, math.pi))
def test_without_the_tool_link_the_last_joint_moves_nothing(
    ikpy_without_tool: IkpyArm, last_hinge: int, data: st.DataObject, theta: float
) -> None:
    """Without the fixed tool link, ikpy's end point does not move at all when J_n turns."""
    q = data.draw(joint_configs(ikpy_without_tool.spec), label="q")
    before = ikpy_without_tool.forward(q)[:3, 3]
    after = ikpy_without_tool.forward(turned(q, last_hinge, theta))[:3, 3]
    assert np.array_equal(before, after)
