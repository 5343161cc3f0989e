"""The Menagerie arms, extracted untouched, pass the same three-way FK agreement as the CX4."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.checks.tolerances import assert_poses_agree, assert_three_fks_agree
from arm_kinematics_gate.model.sampling import uniform_configs

BATCH = 10_000


@given(data=st.data())
def test_third_party_arms_agree_three_ways(other_arm: Arm, data: st.DataObject) -> None:
    """Every Menagerie arm, extracted untouched, passes the same three-way agreement."""
    assert_three_fks_agree(other_arm, data.draw(joint_configs(other_arm.spec), label="q"))


def test_third_party_arm_batch_agrees_with_mujoco(other_arm: Arm) -> None:
    """Every Menagerie arm's hand FK matches MuJoCo on 10,000 configurations."""
    q = uniform_configs(other_arm.spec, np.random.default_rng(11), BATCH)
    assert_poses_agree(other_arm.hand.forward(q), other_arm.mujoco.forward(q), other_arm.mjcf.name)
