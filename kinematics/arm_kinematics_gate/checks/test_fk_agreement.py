"""Three independent forward kinematics - ikpy, MuJoCo, hand-written numpy - agree."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import check_settings
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.checks.tolerances import assert_poses_agree, assert_three_fks_agree
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.verify.junit import RecordFigure

BATCH = 10_000


@check_settings()
@given(data=st.data())
def test_end_effector_pose_agrees_three_ways_over_full_joint_ranges(
    arm: Arm, data: st.DataObject
) -> None:
    """ikpy, MuJoCo and the hand FK give the same end-effector pose anywhere in the ranges."""
    assert_three_fks_agree(arm, data.draw(joint_configs(arm.spec), label="q"))


def test_hand_fk_batch_agrees_with_mujoco_on_ten_thousand_configurations(
    arm: Arm, record_figure: RecordFigure
) -> None:
    """The vectorised hand FK matches MuJoCo on 10,000 uniform configurations at once."""
    q = uniform_configs(arm.spec, np.random.default_rng(20261213), BATCH)
    hand = arm.hand.forward(q)
    assert hand.shape == (BATCH, 4, 4)
    dp, dr = assert_poses_agree(hand, arm.mujoco.forward(q), "hand FK batch vs MuJoCo")
    record_figure("fk_batch_configurations", BATCH)
    record_figure("fk_worst_position_m", dp)
    record_figure("fk_worst_rotation_rad", dr)


def test_ikpy_agrees_with_mujoco_on_a_thousand_configurations(
    arm: Arm, record_figure: RecordFigure
) -> None:
    """Ikpy's chain matches MuJoCo on 1,000 uniform configurations (ikpy is not vectorised)."""
    q = uniform_configs(arm.spec, np.random.default_rng(7), 1000)
    dp, dr = assert_poses_agree(arm.ikpy.forward(q), arm.mujoco.forward(q), "ikpy vs MuJoCo")
    record_figure("ikpy_worst_position_m", dp)
    record_figure("ikpy_worst_rotation_rad", dr)


def test_hand_fk_batch_equals_hand_fk_one_by_one(arm: Arm) -> None:
    """Batching does not change the hand FK: (N, n) rows equal N single calls bit for bit."""
    q = uniform_configs(arm.spec, np.random.default_rng(3), 5)
    np.testing.assert_array_equal(
        arm.hand.forward(q), np.array([arm.hand.forward(row) for row in q])
    )
