"""Pose assertions of the checks at the FK tolerances of :mod:`arm_kinematics_gate.fk.tolerance`."""

from __future__ import annotations

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.transforms import pose_differences


def assert_poses_agree(a: np.ndarray, b: np.ndarray, label: str) -> tuple[float, float]:
    """Assert two pose sets agree to FK round-off.

    Args:
        a: (..., 4, 4) poses.
        b: (..., 4, 4) poses of the same configurations from another FK.
        label: what is compared, for the failure message.

    Returns:
        The worst position difference [m] and rotation angle between them [rad].
    """
    position, rotation = pose_differences(a, b)
    dp, dr = float(np.max(position)), float(np.max(rotation))
    assert dp <= FK_POSITION_M, f"{label}: positions differ by {dp:.3g} m"
    assert dr <= FK_ROTATION_RAD, f"{label}: orientations differ by {dr:.3g} rad"
    return dp, dr


def assert_three_fks_agree(arm: Arm, q: np.ndarray) -> None:
    """Assert ikpy's and the hand FK's poses at q (n,) equal MuJoCo's to round-off."""
    mj = arm.mujoco.forward(q)
    assert_poses_agree(arm.ikpy.forward(q), mj, f"ikpy vs MuJoCo at q={q!r}")
    assert_poses_agree(arm.hand.forward(q), mj, f"hand FK vs MuJoCo at q={q!r}")
