"""The MuJoCo adapter: FK and Jacobian at the end effector, without touching caller state."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import JointVectorError, SpecMismatchError
from arm_kinematics_gate.fk.mujoco_fk import MujocoArm
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.types import JointType

# Central differences with step h: truncation ~h^2/6 |p'''| ~ 2e-13, round-off ~eps |p| / h
# ~ 2e-10 for |p| ~ 1 m and h = 1e-6. 1e-8 bounds both with margin.
FD_STEP = 1e-6
FD_TOL = 1e-8


def test_caller_mjdata_and_the_model_are_left_untouched(arm: Arm) -> None:
    """FK and Jacobian calls change neither a caller's MjData nor the shared MjModel."""
    data = mujoco.MjData(arm.model)
    data.qpos[:] = 0.3
    mujoco.mj_forward(arm.model, data)
    model_before = (arm.model.qpos0.copy(), arm.model.body_pos.copy(), arm.model.jnt_range.copy())
    before = (data.qpos.copy(), data.site_xpos.copy(), data.xpos.copy())
    q = uniform_configs(arm.spec, np.random.default_rng(1), 1)[0]
    arm.mujoco.forward(q)
    arm.mujoco.jacobian(q)
    for was, now in zip(before, (data.qpos, data.site_xpos, data.xpos), strict=True):
        np.testing.assert_array_equal(was, now)
    now = (arm.model.qpos0, arm.model.body_pos, arm.model.jnt_range)
    for was, after in zip(model_before, now, strict=True):
        np.testing.assert_array_equal(was, after)


def test_two_adapters_on_one_model_do_not_share_state(arm: Arm) -> None:
    """An adapter's answer does not depend on what another adapter of the model computed last."""
    other = MujocoArm(arm.model, arm.spec)
    q_a, q_b = uniform_configs(arm.spec, np.random.default_rng(12), 2)
    alone = arm.mujoco.forward(q_a)
    other.forward(q_b)
    np.testing.assert_array_equal(arm.mujoco.position(q_a), alone[:3, 3])
    _, jac = arm.mujoco.jacobian(q_a)
    other.jacobian(q_b)
    np.testing.assert_array_equal(arm.mujoco.jacobian(q_a)[1], jac)


def test_jacobian_matches_central_differences_of_the_hand_fk(arm: Arm) -> None:
    """MuJoCo's linear Jacobian equals finite differences of the independent hand FK."""
    for q in uniform_configs(arm.spec, np.random.default_rng(2), 10):
        pose, jac = arm.mujoco.jacobian(q)
        np.testing.assert_allclose(pose, arm.hand.forward(q), rtol=0, atol=FK_POSITION_M)
        steps = np.eye(arm.spec.n_joints) * FD_STEP
        fd = (arm.hand.forward(q + steps)[:, :3, 3] - arm.hand.forward(q - steps)[:, :3, 3]).T / (
            2 * FD_STEP
        )
        np.testing.assert_allclose(jac[:3], fd, rtol=0, atol=FD_TOL)


def test_angular_jacobian_columns_are_the_hinge_axes(arm: Arm) -> None:
    """For hinge joints the angular Jacobian columns are the joint axes in the world frame."""
    q = uniform_configs(arm.spec, np.random.default_rng(4), 1)[0]
    _, jac = arm.mujoco.jacobian(q)
    _, axes = arm.mujoco.joint_axes(q)
    hinges = [i for i, j in enumerate(arm.spec.joints) if j.type is JointType.HINGE]
    # MuJoCo's angular Jacobian column of a hinge is that joint's xaxis: the same numbers, so
    # only a last-bit difference (1e-15, a few ulp of a unit vector) is allowed.
    np.testing.assert_allclose(jac[3:, hinges], axes[hinges].T, rtol=0, atol=1e-15)


def test_spec_of_another_arm_is_refused(arm: Arm, other_arm: Arm) -> None:
    """Pairing a model with another arm's spec fails, naming the missing joint."""
    model_joints = {arm.model.joint(i).name for i in range(arm.model.njnt)}
    if set(other_arm.spec.joint_names) <= model_joints:
        # Under --mjcf of a Menagerie arm: that arm itself, or a sibling file of the same arm.
        pytest.skip(f"every joint of {other_arm.mjcf.name} is also in the model under test")
    with pytest.raises(SpecMismatchError, match="is not in the model"):
        MujocoArm(arm.model, other_arm.spec)


def test_joint_type_mismatch_is_refused(arm: Arm) -> None:
    """A spec that calls a hinge a slide does not fit the model."""
    index = next(i for i, f in enumerate(arm.spec.frames) if f.joints)
    frame = arm.spec.frames[index]
    slide = dataclasses.replace(frame.joints[0], type=JointType.SLIDE)
    frames = list(arm.spec.frames)
    frames[index] = dataclasses.replace(frame, joints=(slide, *frame.joints[1:]))
    wrong = dataclasses.replace(arm.spec, frames=tuple(frames))
    with pytest.raises(SpecMismatchError, match="is a slide in the spec"):
        MujocoArm(arm.model, wrong)


BAD_VECTORS = {
    "too short": lambda n: np.zeros(n - 1),
    "ikpy full length": lambda n: np.zeros(n + 2),
    "NaN": lambda n: np.full(n, np.nan),
    "inf": lambda n: np.r_[np.zeros(n - 1), np.inf],
    "3-d batch": lambda n: np.zeros((1, 1, n)),
}


@pytest.mark.parametrize("case", list(BAD_VECTORS))
def test_bad_joint_vectors_raise_a_typed_error(arm: Arm, case: str) -> None:
    """Wrong shape or non-finite q raises JointVectorError listing the joints."""
    with pytest.raises(JointVectorError, match=arm.spec.joint_names[-1]):
        arm.mujoco.forward(BAD_VECTORS[case](arm.spec.n_joints))
